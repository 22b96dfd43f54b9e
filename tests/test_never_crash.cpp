// Issue 24, "never crash, never lie": each input below once crashed lever, was accepted with exit 0
// although it was nonsense, gave the wrong exit code, or left a file behind. Every case runs the
// lever command and checks the exit code (0, 1 or 2, never a signal), the message's file, line and
// names where there is one, and the directory afterwards. Expected positions come from the text the
// test wrote, expected values from closed forms.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "support/run_lever.hpp"

namespace lever::test {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// "file:line:" of the first line of `text` holding `needle`.
std::string where(const std::string& file, const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << needle << "' is not in the text";
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return file + ":" + std::to_string(line) + ":";
}

// The last row's value of column `name` in a CSV file lever wrote.
double last_value(const std::string& csv, const std::string& name) {
  const std::string text = read_file(csv);
  const std::string header = text.substr(0, text.find('\n'));
  int column = 0;
  bool found = false;
  for (std::size_t start = 0;;) {
    const std::size_t end = header.find(',', start);
    if (header.substr(start, end - start) == name) {
      found = true;
      break;
    }
    if (end == std::string::npos) break;
    ++column;
    start = end + 1;
  }
  EXPECT_TRUE(found) << name << " is not a column of " << csv;
  std::string last = text.substr(0, text.size() - 1);
  last = last.substr(last.rfind('\n') + 1);
  std::size_t start = 0;
  for (int c = 0; c < column; ++c) start = last.find(',', start) + 1;
  return std::strtod(last.c_str() + start, nullptr);
}

const std::string kRc = test_model("rc_discharge.toml");

// A one-component netlist of type T from a library written beside it.
struct OneComponent {
  std::string netlist, library, library_text;
};
OneComponent one_component(const ScratchDirectory& dir, const std::string& variables,
                           const std::vector<std::string>& equations, const std::string& settings = "stop_time = 2.0") {
  OneComponent c;
  c.library = dir.file("lib.toml");
  c.netlist = dir.file("net.toml");
  c.library_text = "[T]\nvariables = { " + variables + " }\nequations = [\n";
  for (const std::string& e : equations) c.library_text += "  \"" + e + "\",\n";
  c.library_text += "]\n";
  write_text(c.library, c.library_text);
  write_text(c.netlist, "[model]\nlibrary = [\"lib.toml\"]\n[settings]\n" + settings + "\n[components.a]\ntype = \"T\"\n");
  return c;
}

// ---- crashes ----

TEST(NeverCrash, InfiniteStopTimeIsAnOptionError) {
  const ScratchDirectory dir;
  const CliRun run = run_lever({"simulate", kRc, "--stop-time", "inf", "-o", dir.file("r.csv")});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_PRED2(contains, run.err, "--stop-time");
  EXPECT_TRUE(dir.entries().empty());
}

TEST(NeverCrash, OutputGridTooLargeIsRefusedBeforeTheRun) {
  const ScratchDirectory dir;
  for (const std::string interval : {"1e-300", "1e-9"}) {
    const CliRun run = run_lever({"simulate", kRc, "--interval", interval, "-o", dir.file("r.csv")});
    EXPECT_EQ(run.exit_code, 2) << interval << ": " << run.err;
    EXPECT_PRED2(contains, run.err, "output rows");
  }
  // The same through [settings]
  std::string text = read_file(kRc);
  text.replace(text.find("interval = 0.01"), 15, "interval = 1e-300");
  write_text(dir.file("net.toml"), text);
  const CliRun run = run_lever({"simulate", dir.file("net.toml"), "-o", dir.file("r.csv")});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(dir.entries().size(), 1u);
}

TEST(NeverCrash, DeeplyNestedParenthesesAreAnErrorAtTheEquation) {
  const ScratchDirectory dir;
  const std::string nested = std::string(2500, '(') + "time" + std::string(2500, ')');
  const OneComponent c = one_component(dir, "y = {}", {"y = " + nested});
  const CliRun run = run_lever({"check", c.netlist});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_PRED2(contains, run.err, where(c.library, c.library_text, "y = ((("));
  EXPECT_PRED2(contains, run.err, "nests more than");
}

TEST(NeverCrash, NestingBelowTheLimitStillParses) {
  const ScratchDirectory dir;
  const std::string nested = std::string(200, '(') + "time" + std::string(200, ')');
  const OneComponent c = one_component(dir, "y = {}", {"y = -" + nested});
  const CliRun run = run_lever({"simulate", c.netlist, "-o", dir.file("r.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_DOUBLE_EQ(last_value(dir.file("r.csv"), "a.y"), -2.0);
}

// 16,000 terms: parsing was quadratic (every link of the chain copied the tree to its left); this
// finishes in well under a second now and took minutes before. The value is the closed form
// sum_{k=1}^{n} k * t = n(n+1)/2 * t at t = 2.
TEST(NeverCrash, LongSumParsesInLinearTime) {
  const ScratchDirectory dir;
  constexpr int kTerms = 16000;
  std::string sum;
  for (int k = 1; k <= kTerms; ++k) sum += (k > 1 ? " + " : "") + std::to_string(k) + "*time";
  const OneComponent c = one_component(dir, "y = {}", {"y = " + sum});
  const CliRun run = run_lever({"simulate", c.netlist, "-o", dir.file("r.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NEAR(last_value(dir.file("r.csv"), "a.y"), kTerms * (kTerms + 1.0) / 2.0 * 2.0, 1e-6);
}

// der(der(x)) of an algebraic x threw std::invalid_argument from the tape (an abort). x = sin(t):
// y = der(der(x)) = -sin(t).
TEST(NeverCrash, SecondDerivativeOfAKnownFunction) {
  const ScratchDirectory dir;
  const OneComponent c = one_component(dir, "x = {}, y = {}", {"x = sin(time)", "y = der(der(x))"});
  const CliRun run = run_lever({"simulate", c.netlist, "-o", dir.file("r.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NEAR(last_value(dir.file("r.csv"), "a.y"), -std::sin(2.0), 1e-4);
}

// der(der(x)) = -1 from rest at 0: x = -t^2/2.
TEST(NeverCrash, SecondDerivativeAsTheEquation) {
  const ScratchDirectory dir;
  const OneComponent c = one_component(dir, "x = {}", {"der(der(x)) = -1"}, "stop_time = 1.0");
  const CliRun run = run_lever({"simulate", c.netlist, "-o", dir.file("r.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NEAR(last_value(dir.file("r.csv"), "a.x"), -0.5, 1e-6);
}

TEST(NeverCrash, DevZeroAndDirectoriesAreNotNetlists) {
  const ScratchDirectory dir;
  for (const std::string& path : {std::string("/dev/zero"), dir.file("")}) {
    const CliRun run = run_lever({"check", path});
    EXPECT_EQ(run.exit_code, 2) << path << ": " << run.err;
    EXPECT_PRED2(contains, run.err, "lever: error: ");
    EXPECT_EQ(run.out, "");
  }
}

TEST(NeverCrash, RecordingWhoseTimeJumpsTo1e300) {
  const ScratchDirectory dir;
  const std::string text = "time,capacitor.v\n0,10\n1,3.7\n1e300,1\n";
  write_text(dir.file("rec.csv"), text);
  const CliRun run = run_lever({"diagnose", kRc, "--recording", dir.file("rec.csv")});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_PRED2(contains, run.err, dir.file("rec.csv") + ":4:");
}

// ---- nonsense accepted with exit 0 ----

TEST(NeverLie, EmptyNetlistIsRefused) {
  const ScratchDirectory dir;
  write_text(dir.file("empty.toml"), "");
  const CliRun run = run_lever({"check", dir.file("empty.toml")});
  EXPECT_EQ(run.exit_code, 2) << run.out;
  EXPECT_PRED2(contains, run.err, "no components");
}

TEST(NeverLie, NonFiniteParametersAreRefusedAtTheirLine) {
  const ScratchDirectory dir;
  const std::string original = read_file(kRc);
  for (const std::string value : {"inf", "-inf", "nan", "\"1/0\"", "\"1e200*1e200\""}) {
    std::string text = original;
    text.replace(text.find("C = 1e-3"), 8, "C = " + value);
    write_text(dir.file("net.toml"), text);
    const CliRun run = run_lever({"simulate", dir.file("net.toml"), "-o", dir.file("r.csv")});
    EXPECT_EQ(run.exit_code, 2) << value << ": " << run.err;
    EXPECT_PRED2(contains, run.err, where(dir.file("net.toml"), text, "C = " + value));
    EXPECT_PRED2(contains, run.err, "capacitor");
    EXPECT_PRED2(contains, run.err, "finite");
  }
  const CliRun set = run_lever({"simulate", kRc, "--set", "capacitor.C=inf", "-o", dir.file("r.csv")});
  EXPECT_EQ(set.exit_code, 2) << set.err;
  EXPECT_PRED2(contains, set.err, "--set capacitor.C=inf");
  EXPECT_EQ(dir.entries().size(), 1u);  // net.toml only
}

TEST(NeverLie, NanIntervalAndZeroIntervalAreOptionErrors) {
  for (const std::string value : {"nan", "0", "-1", "1e-400", "abc"}) {
    const CliRun run = run_lever({"simulate", kRc, "--interval", value, "-o", "/dev/null"});
    EXPECT_EQ(run.exit_code, 2) << value << ": " << run.err;
    EXPECT_PRED2(contains, run.err, "--interval");
  }
}

TEST(NeverLie, AllNanRecordingColumnIsRefused) {
  const ScratchDirectory dir;
  write_text(dir.file("rec.csv"), "time,capacitor.v\n0,nan\n1,\n2,NaN\n");
  const CliRun run = run_lever({"diagnose", kRc, "--recording", dir.file("rec.csv")});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_PRED2(contains, run.err, dir.file("rec.csv") + ":1:");
  EXPECT_PRED2(contains, run.err, "capacitor.v");
}

TEST(NeverLie, MapWithNanScaleIsRefused) {
  const ScratchDirectory dir;
  const std::string map = "[log]\ntime = \"t\"\n[columns]\n\"capacitor.v\" = { column = \"u\", scale = nan }\n";
  write_text(dir.file("map.toml"), map);
  write_text(dir.file("log.csv"), "t,u\n0,1\n1,2\n");
  const CliRun run = run_lever({"check-log", "--map", dir.file("map.toml"), dir.file("log.csv")});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_PRED2(contains, run.err, where(dir.file("map.toml"), map, "scale = nan"));
}

TEST(NeverLie, ModesLockingAMissingClutchFailCheck) {
  const ScratchDirectory dir;
  const std::string text = "[model]\nbase = \"" + source_path("models/volt_er.toml") +
                           "\"\n\n[modes]\nEV1 = { value = 1, locked = [\"c9\"] }\n";
  write_text(dir.file("net.toml"), text);
  const CliRun run = run_lever({"check", dir.file("net.toml")});
  EXPECT_EQ(run.exit_code, 2) << run.out;
  EXPECT_PRED2(contains, run.err, where(dir.file("net.toml"), text, "EV1 ="));
  EXPECT_PRED2(contains, run.err, "c9");
}

TEST(NeverLie, PortJoinedToItself) {
  const ScratchDirectory dir;
  const std::string text = "[components.g]\ntype = \"Ground\"\n[components.r]\ntype = \"Resistor\"\nR = 1\n"
                           "[connections]\na = [\"r.p\", \"r.p\"]\nb = [\"r.n\", \"g.p\"]\n";
  write_text(dir.file("net.toml"), text);
  const CliRun run = run_lever({"check", dir.file("net.toml")});
  EXPECT_EQ(run.exit_code, 2) << run.out;
  EXPECT_PRED2(contains, run.err, where(dir.file("net.toml"), text, "a = ["));
  EXPECT_PRED2(contains, run.err, "r.p");
}

// log(1 - t) is -infinity at t = 1 and NaN after: the run stops there, naming the variable and its equation.
TEST(NeverLie, ResultTurningNonFiniteStopsTheRun) {
  const ScratchDirectory dir;
  const OneComponent c = one_component(dir, "y = {}", {"y = log(1 - time)"});
  const CliRun run = run_lever({"simulate", c.netlist, "-o", dir.file("r.csv")});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_PRED2(contains, run.err, "a.y");
  EXPECT_PRED2(contains, run.err, "log(1 - time)");
  EXPECT_PRED2(contains, run.err, "t = 1 s");
  EXPECT_EQ(dir.entries().size(), 2u);  // lib.toml, net.toml: no result
}

TEST(NeverLie, EmptyCellInsideACycleIsAnError) {
  const ScratchDirectory dir;
  const std::string csv = "cycSecs,cycMps\n0,0\n1,\n2,3\n3,4\n";
  write_text(dir.file("cycle.csv"), csv);
  const CliRun run = run_lever({"simulate", source_path("models/volt_ev.toml"), "--cycle", dir.file("cycle.csv"),
                                "-o", dir.file("r.csv")});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_PRED2(contains, run.err, dir.file("cycle.csv") + ":3");
  EXPECT_PRED2(contains, run.err, "empty cell");
}

// ---- exit codes and messages ----

TEST(ExitCodes, NanStartValueIsBadInputAtItsLine) {
  const ScratchDirectory dir;
  std::string text = read_file(kRc);
  text.replace(text.find("start = 10.0"), 12, "start = nan");
  write_text(dir.file("net.toml"), text);
  const CliRun run = run_lever({"simulate", dir.file("net.toml"), "-o", dir.file("r.csv")});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_PRED2(contains, run.err, where(dir.file("net.toml"), text, "start = nan"));
  EXPECT_PRED2(contains, run.err, "capacitor");
}

TEST(ExitCodes, NegativeRtolIsExit2OnTheCommandLineAndInSettings) {
  const ScratchDirectory dir;
  const CliRun cli = run_lever({"simulate", kRc, "--rtol", "-1", "-o", dir.file("r.csv")});
  EXPECT_EQ(cli.exit_code, 2) << cli.err;
  EXPECT_PRED2(contains, cli.err, "--rtol");
  std::string text = read_file(kRc);
  text.replace(text.find("rtol = 1e-9"), 11, "rtol = -1");
  write_text(dir.file("net.toml"), text);
  const CliRun settings = run_lever({"simulate", dir.file("net.toml"), "-o", dir.file("r.csv")});
  EXPECT_EQ(settings.exit_code, 2) << settings.err;
  EXPECT_PRED2(contains, settings.err, where(dir.file("net.toml"), text, "rtol = -1") + "8: rtol = -1 must be > 0");
}

TEST(ExitCodes, Version) {
  const CliRun run = run_lever({"--version"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out.rfind("lever ", 0), 0u) << run.out;
}

// ---- outputs ----

TEST(Outputs, AFailingSummaryPathLeavesNoResultFile) {
  const ScratchDirectory dir;
  const CliRun run = run_lever(
      {"simulate", kRc, "-o", dir.file("first.csv"), "--summary-json", dir.file("nodir/s.json")});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_PRED2(contains, run.err, "--summary-json");
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Outputs, DevNullAndStandardOutput) {
  const CliRun to_null = run_lever({"simulate", kRc, "-o", "/dev/null"});
  EXPECT_EQ(to_null.exit_code, 0) << to_null.err;
  struct stat info {};
  ASSERT_EQ(::stat("/dev/null", &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode)) << "/dev/null must still be the device";
  const CliRun to_stdout = run_lever({"simulate", kRc, "-o", "-", "--signals", "capacitor.v"});
  EXPECT_EQ(to_stdout.exit_code, 0) << to_stdout.err;
  EXPECT_EQ(to_stdout.out.rfind("time,capacitor.v\n0,10\n", 0), 0u) << to_stdout.out.substr(0, 80);
  // v(3) = 10 exp(-3): the closed form of the RC discharge (R C = 1 s)
  const std::string last = to_stdout.out.substr(to_stdout.out.rfind('\n', to_stdout.out.size() - 2) + 1);
  EXPECT_NEAR(std::strtod(last.substr(last.find(',') + 1).c_str(), nullptr), 10 * std::exp(-3.0), 1e-6);
}

// A run killed while its outputs are written leaves neither the files nor their temporaries. The
// summary goes to a FIFO nobody reads, so the run blocks after the CSV's temporary is complete;
// SIGTERM then arrives at a known point. Before, the CSV was already renamed into place.
TEST(Outputs, SigtermLeavesNoFileAndNoTemporary) {
  const ScratchDirectory dir;
  const std::string fifo = dir.file("summary.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string csv = dir.file("r.csv");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::execl(LEVER_BINARY, LEVER_BINARY, "simulate", kRc.c_str(), "-o", csv.c_str(), "--summary-json", fifo.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait (up to a minute: a shared machine) for the CSV to be waiting in its temporary.
  bool waiting = false;
  for (int i = 0; i < 600 && !waiting; ++i) {
    for (const std::string& name : dir.entries()) waiting = waiting || name.rfind("r.csv.tmp.", 0) == 0;
    if (!waiting) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(waiting) << "the run never reached its outputs";
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "wait status " << status;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"summary.fifo"});
}

}  // namespace
}  // namespace lever::test

namespace lever::test {
namespace {

// ---- bounds and asserts ----

// A capacitor discharging through a resistor: v = 10 exp(-t/(RC)), RC = 1 s. A declared min of
// 5 V is crossed at t = ln 2 s, so the run stops between the output times around it.
TEST(Bounds, AVariableLeavingItsMinStopsTheRunAtThatTime) {
  const ScratchDirectory dir;
  const std::string library = "[Cap]\nparameters = { C = { unit = \"F\" } }\nports = { p = \"electrical\", n = \"electrical\" }\n"
                              "variables = { v = { unit = \"V\", min = 5.0, start = 10.0, fixed = true } }\n"
                              "equations = [\"v = p.v - n.v\", \"0 = p.i + n.i\", \"C*der(v) = p.i\"]\n";
  write_text(dir.file("lib.toml"), library);
  write_text(dir.file("net.toml"),
             "[model]\nlibrary = [\"lib.toml\"]\n[settings]\nstop_time = 3.0\ninterval = 0.01\n"
             "[components.c]\ntype = \"Cap\"\nC = 1.0\n[components.r]\ntype = \"Resistor\"\nR = 1.0\n"
             "[components.g]\ntype = \"Ground\"\n[connections]\ntop = [\"c.p\", \"r.p\"]\nbottom = [\"c.n\", \"r.n\", \"g.p\"]\n");
  const CliRun run = run_lever({"simulate", dir.file("net.toml"), "-o", dir.file("r.csv")});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_PRED2(contains, run.err, "c.v");
  EXPECT_PRED2(contains, run.err, "below its min 5");
  const std::string declared = where(dir.file("lib.toml"), library, "min = 5.0");
  EXPECT_PRED2(contains, run.err, "(" + declared.substr(0, declared.size() - 1) + ")");
  const double t = std::strtod(run.err.substr(run.err.find("t = ") + 4).c_str(), nullptr);
  EXPECT_GT(t, std::log(2.0));
  EXPECT_LE(t, std::log(2.0) + 0.01 + 1e-9);
  EXPECT_FALSE(std::ifstream(dir.file("r.csv")).good());
}

TEST(Bounds, AParameterOutsideItsRangeIsBadInput) {
  const ScratchDirectory dir;
  const std::string text = "[components.w]\ntype = \"Inertia\"\nJ = -2.0\n";
  write_text(dir.file("net.toml"), text);
  const CliRun run = run_lever({"check", dir.file("net.toml")});
  EXPECT_EQ(run.exit_code, 2) << run.out;
  EXPECT_PRED2(contains, run.err, where(dir.file("net.toml"), text, "J = -2.0"));
  EXPECT_PRED2(contains, run.err, "below its min 0");
}

// The Volt on US06 from an SOC of 2 %: the pack empties within the cycle. Before, the run went on
// to an SOC of about -3.8; now it stops when the SOC leaves [0, 1].
TEST(Bounds, TheVoltStopsWhenItsPackIsEmpty) {
  const CliRun run = run_lever({"simulate", source_path("models/volt_ev.toml"), "--cycle", "us06", "--set",
                                "battery.SOC_start=0.02", "-o", "/dev/null"});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_PRED2(contains, run.err, "battery.SOC");
  EXPECT_PRED2(contains, run.err, "below its min 0");
}

TEST(Asserts, AnErrorStopsTheRunAndAWarningDoesNot) {
  const ScratchDirectory dir;
  // x = t: the error assert fails once t > 1.5, the warning one once t > 0.5.
  const OneComponent stop = one_component(dir, "x = {}", {"x = time"});
  // TOML: the assert is written in single quotes so that its message can be in double quotes.
  const std::string text = "[T]\nvariables = { x = {} }\nequations = [\"x = time\", 'assert(x < 1.5, \"x ran away\")']\n";
  write_text(stop.library, text);
  const CliRun run = run_lever({"simulate", stop.netlist, "-o", dir.file("r.csv")});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_PRED2(contains, run.err, "x ran away");
  EXPECT_PRED2(contains, run.err, "t = 1.5");
  const std::string at = where(stop.library, text, "assert(");
  EXPECT_PRED2(contains, run.err, "(" + at.substr(0, at.size() - 1) + ")");

  write_text(stop.library, "[T]\nvariables = { x = {} }\nequations = [\"x = time\", 'assert(x < 0.5, \"x past half\", warning)']\n");
  const CliRun warned = run_lever({"simulate", stop.netlist, "-o", dir.file("r.csv")});
  EXPECT_EQ(warned.exit_code, 0) << warned.err;
  EXPECT_PRED2(contains, warned.err, "lever: warning: ");
  EXPECT_PRED2(contains, warned.err, "x past half");
  EXPECT_EQ(warned.err.find("lever: warning: "), warned.err.rfind("lever: warning: ")) << "a warning is printed once";
}

// ---- self-describing outputs, did you mean ----

TEST(Provenance, SummaryJsonNamesVersionNetlistOverridesAndCycle) {
  const ScratchDirectory dir;
  const std::string netlist = source_path("models/volt_ev.toml");
  const CliRun run = run_lever({"simulate", netlist, "--cycle", "udds", "--stop-time", "20", "--set",
                                "battery.SOC_start=0.8", "-o", "/dev/null", "--summary-json", dir.file("s.json")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string json = read_file(dir.file("s.json"));
  EXPECT_PRED2(contains, json, "\"schema\": \"lever.summary/1\"");
  EXPECT_PRED2(contains, json, "\"lever_version\": \"");
  EXPECT_PRED2(contains, json, "\"path\": \"" + netlist + "\"");
  EXPECT_PRED2(contains, json, "\"overrides\": [\"battery.SOC_start=0.8\"]");
  EXPECT_PRED2(contains, json, "{\"cycle\": \"udds\"}");
  EXPECT_PRED2(contains, json, "\"created\": \"20");
  // FNV-1a 64 of the netlist's bytes, computed here independently
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char c : read_file(netlist)) hash = (hash ^ c) * 0x100000001b3ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  EXPECT_PRED2(contains, json, std::string("\"fnv1a64\": \"") + hex + "\"");
}

TEST(DidYouMean, TypesParametersPortsSignalsSetAndUnits) {
  const ScratchDirectory dir;
  const auto message = [&](const std::string& text, const std::vector<std::string>& extra = {}) {
    write_text(dir.file("net.toml"), text);
    std::vector<std::string> args{"simulate", dir.file("net.toml"), "-o", "/dev/null"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun run = run_lever(args);
    EXPECT_EQ(run.exit_code, 2) << run.err;
    return run.err;
  };
  const std::string ok = "[components.g]\ntype = \"Ground\"\n[components.r]\ntype = \"Resistor\"\nR = 1\n"
                         "[connections]\na = [\"r.p\", \"g.p\"]\nb = [\"r.n\", \"g.p\"]\n";
  EXPECT_PRED2(contains, message("[components.g]\ntype = \"Grund\"\n"), "did you mean 'Ground'");
  std::string text = ok;
  EXPECT_PRED2(contains, message(text.replace(text.find("R = 1"), 5, "Rr = 1")), "did you mean 'R'");
  text = ok;
  EXPECT_PRED2(contains, message(text.replace(text.find("r.n"), 3, "r.m")), "did you mean 'p' or 'n'");
  text = ok;
  EXPECT_PRED2(contains, message(text.replace(text.find("R = 1"), 5, "R = \"1 Ohmm\"")), "did you mean 'Ohm'");
  EXPECT_PRED2(contains, message(ok, {"--signals", "r.vv"}), "did you mean 'r.v'");
  EXPECT_PRED2(contains, message(ok, {"--set", "rr.R=2"}), "did you mean 'r'");
}

}  // namespace
}  // namespace lever::test
