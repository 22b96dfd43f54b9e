// Bad input to the lever command line. Every case must end with exit code 2 and one error message
// ("lever: error: ..."; indented detail lines may follow) that points at the file and line of the
// mistake (and its column where it has one) and names the component, port or variable involved;
// no result file may be left behind. The expected positions are found in the text the test wrote,
// never taken from lever's output.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include "lever_paths.hpp"

namespace fs = std::filesystem;

namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Where `needle` first occurs in `text`: 1-based line and the columns of its first and last character.
struct Span {
  int line = 0;
  int first_column = 0;
  int last_column = 0;
};

Span span_of(const std::string& text, const std::string& needle) {
  const std::size_t pos = text.find(needle);
  if (pos == std::string::npos) {
    ADD_FAILURE() << "test setup: '" << needle << "' is not in the text it was meant to locate";
    return {};
  }
  const std::size_t newline_before = pos == 0 ? std::string::npos : text.rfind('\n', pos - 1);
  const std::size_t line_start = newline_before == std::string::npos ? 0 : newline_before + 1;
  Span s;
  s.line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
  s.first_column = static_cast<int>(pos - line_start) + 1;
  s.last_column = s.first_column + static_cast<int>(needle.size()) - 1;
  return s;
}

// "file:line" not followed by another digit (so line 1 does not match line 12).
bool mentions_location(const std::string& message, const std::string& file, int line) {
  const std::string at = file + ":" + std::to_string(line);
  for (std::size_t pos = message.find(at); pos != std::string::npos; pos = message.find(at, pos + 1)) {
    const std::size_t after = pos + at.size();
    if (after == message.size() || !std::isdigit(static_cast<unsigned char>(message[after]))) return true;
  }
  return false;
}

constexpr const char* kPrefix = "lever: error: ";

// The message must begin "lever: error: file:line:" or "lever: error: file:line:column:" with the
// column inside the span when `column_required`; otherwise a column, if printed, is not checked.
void expect_leading_location(const std::string& message, const std::string& file, const Span& span,
                             bool column_required) {
  const std::string head = kPrefix + file + ":" + std::to_string(span.line) + ":";
  ASSERT_EQ(message.compare(0, head.size(), head), 0)
      << "the message should start with \"" << head << "\"\n  message: " << message;
  if (!column_required) return;
  std::size_t digits = 0;
  const int column = std::atoi(message.c_str() + head.size());
  while (std::isdigit(static_cast<unsigned char>(message[head.size() + digits]))) ++digits;
  ASSERT_TRUE(digits > 0 && message[head.size() + digits] == ':')
      << "the message should give a column after \"" << head << "\"\n  message: " << message;
  EXPECT_GE(column, span.first_column) << message;
  EXPECT_LE(column, span.last_column) << message;
}

std::string quoted(const std::string& word) {
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fresh directory per test; inputs are written there, lever runs on them, and afterwards the
// directory must hold nothing but those inputs and the captured output. Its name is made of digits
// so that it cannot supply a name the message is expected to contain.
class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    static int count = 0;
    dir_ = fs::temp_directory_path() /
           ("lever_bad_input_" + std::to_string(::getpid()) + "_" + std::to_string(++count));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    inputs_.insert(name);
    return (dir_ / name).string();
  }

  // Runs `lever simulate NETLIST -o result.csv EXTRA...`, checks the contract every bad input shares
  // (exit code 2, one error message, nothing written) and returns the message.
  std::string simulate_expecting_error(const std::string& netlist, const std::vector<std::string>& extra = {}) {
    const fs::path result = dir_ / "result.csv", out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    std::string command = quoted(LEVER_BINARY) + " simulate " + quoted(netlist) + " -o " + quoted(result.string());
    for (const std::string& arg : extra) command += " " + quoted(arg);
    command += " >" + quoted(out.string()) + " 2>" + quoted(err.string());
    const int status = std::system(command.c_str());
    const std::string message = read_text(err);
    EXPECT_TRUE(WIFEXITED(status)) << "lever did not exit normally (wait status " << status << ")\n  stderr: " << message;
    if (WIFEXITED(status)) {
      EXPECT_EQ(WEXITSTATUS(status), 2) << "bad input should exit with code 2\n  stderr: " << message;
    }
    EXPECT_EQ(read_text(out), "") << "nothing should go to standard output";
    expect_one_message(message);
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      EXPECT_TRUE(inputs_.count(name) || entry.path() == out || entry.path() == err)
          << "lever left '" << name << "' behind after an error";
    }
    return message;
  }

  static void expect_one_message(const std::string& message) {
    std::istringstream lines(message);
    std::string line;
    int count = 0;
    while (std::getline(lines, line)) {
      if (count++ == 0) {
        EXPECT_EQ(line.compare(0, std::string(kPrefix).size(), kPrefix), 0) << "first line: " << line;
      } else {
        EXPECT_TRUE(!line.empty() && line[0] == ' ') << "a second message (or stray output): " << line;
      }
    }
    EXPECT_GE(count, 1) << "no error message on standard error";
  }

  fs::path dir_;
  std::set<std::string> inputs_;
};

// A grounded resistor, the base that several cases change in one place.
constexpr const char* kGroundedLoad = R"(
[components.ground]
type = "Ground"

[components.load]
type = "Resistor"
R = "10 Ohm"
)";

TEST_F(BadInput, TomlSyntaxErrorGivesLineAndColumn) {
  const std::string text = std::string(kGroundedLoad) + "C = = 3\n";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  const Span second_equals = span_of(text, "= 3");
  expect_leading_location(message, net, {second_equals.line, second_equals.first_column, second_equals.first_column},
                          true);
  EXPECT_PRED2(contains, message, "syntax");
}

TEST_F(BadInput, UnknownComponentTypePointsAtTheType) {
  const std::string text = R"(
[components.ground]
type = "Ground"

[components.load]
type = "Resistorr"
)";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  expect_leading_location(message, net, span_of(text, "\"Resistorr\""), true);
  EXPECT_PRED2(contains, message, "Resistorr");
  EXPECT_PRED2(contains, message, "load");
}

TEST_F(BadInput, UnknownParameterNamesItAndTheComponent) {
  const std::string text = std::string(kGroundedLoad) + "Rx = 3\n";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  expect_leading_location(message, net, span_of(text, "Rx = 3"), true);
  EXPECT_PRED2(contains, message, "Rx");
  EXPECT_PRED2(contains, message, "load");
  EXPECT_PRED2(contains, message, "Resistor");
}

TEST_F(BadInput, WrongUnitNamesParameterComponentAndExpectedUnit) {
  const std::string text = R"(
[components.flywheel]
type = "Inertia"
J = "3 kg"
)";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  expect_leading_location(message, net, span_of(text, "\"3 kg\""), true);
  EXPECT_PRED2(contains, message, "flywheel");
  EXPECT_PRED2(contains, message, "J");
  EXPECT_PRED2(contains, message, "kg*m^2");
}

TEST_F(BadInput, UnknownPortInConnection) {
  const std::string text = std::string(kGroundedLoad) + R"(
[connections]
gnd = ["load.n", "ground.p"]
top = ["load.positive", "ground.p"]
)";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  expect_leading_location(message, net, span_of(text, "\"load.positive\""), true);
  EXPECT_PRED2(contains, message, "load");
  EXPECT_PRED2(contains, message, "positive");
}

TEST_F(BadInput, UnknownComponentInConnection) {
  const std::string text = std::string(kGroundedLoad) + R"(
[connections]
gnd = ["load.n", "ground.p"]
top = ["nosuch_part.p", "load.p"]
)";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  expect_leading_location(message, net, span_of(text, "\"nosuch_part.p\""), true);
  EXPECT_PRED2(contains, message, "nosuch_part");
}

TEST_F(BadInput, ConnectionAcrossDomainsNamesBothPorts) {
  const std::string text = std::string(kGroundedLoad) + R"(
[components.flywheel]
type = "Inertia"

[connections]
gnd = ["load.n", "ground.p"]
mixed = ["load.p", "flywheel.a"]
)";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  expect_leading_location(message, net, span_of(text, "[\"load.p\", \"flywheel.a\"]"), true);
  EXPECT_PRED2(contains, message, "load.p");
  EXPECT_PRED2(contains, message, "flywheel.a");
  EXPECT_PRED2(contains, message, "electrical");
  EXPECT_PRED2(contains, message, "rotational");
}

TEST_F(BadInput, DuplicateInstanceInNetlist) {
  const std::string text = std::string(kGroundedLoad) + R"(
[components.load]
type = "Capacitor"
)";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  expect_leading_location(message, net, span_of(text, "[components.load]\ntype = \"Capacitor\""), false);
  EXPECT_PRED2(contains, message, "load");
}

TEST_F(BadInput, DuplicateInstanceInCompositeType) {
  const std::string library = R"(
[Pair]
ports = { p = "electrical", n = "electrical" }
components = { r1 = { type = "Resistor" }, r1 = { type = "Capacitor" } }
connections = [["p", "r1.p"], ["r1.n", "n"]]
)";
  const std::string lib = write("pair.toml", library);
  const std::string net = write("net.toml", R"(
[model]
library = ["pair.toml"]

[components.ground]
type = "Ground"

[components.pair]
type = "Pair"

[connections]
gnd = ["pair.p", "pair.n", "ground.p"]
)");
  const std::string message = simulate_expecting_error(net);
  expect_leading_location(message, lib, span_of(library, "r1 = { type = \"Capacitor\" }"), true);
  EXPECT_PRED2(contains, message, "r1");
}

// A quoted dotted key names the same instance path as a composite's child.
TEST_F(BadInput, DuplicateInstanceReachedThroughComposite) {
  write("pair.toml", R"(
[Pair]
ports = { p = "electrical", n = "electrical" }
components = { r1 = { type = "Resistor" } }
connections = [["p", "r1.p"], ["r1.n", "n"]]
)");
  const std::string text = R"(
[model]
library = ["pair.toml"]

[components.ground]
type = "Ground"

[components.pair]
type = "Pair"

[components."pair.r1"]
type = "Resistor"

[connections]
gnd = ["pair.p", "pair.n", "ground.p"]
)";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  expect_leading_location(message, net, span_of(text, "[components.\"pair.r1\"]"), false);
  EXPECT_PRED2(contains, message, "pair.r1");
}

// The equation sits on its own line, indented, as the second element: the column must be that of the
// offending character in the file, not in the equation string.
TEST_F(BadInput, EquationParseErrorPointsAtTheCharacterInTheLibraryFile) {
  const std::string library = R"(# A part with a typo in its second equation.
[BadPart]
ports = { p = "electrical", n = "electrical" }
equations = [
  "0 = p.i + n.i",
      "p.v - n.v = 2 * * p.i",
]
)";
  const std::string lib = write("parts.toml", library);
  const std::string net = write("net.toml", R"(
[model]
library = ["parts.toml"]

[components.ground]
type = "Ground"

[components.bad_part]
type = "BadPart"

[connections]
gnd = ["bad_part.n", "ground.p"]
)");
  const std::string message = simulate_expecting_error(net);
  const Span second_star = span_of(library, "* p.i");
  expect_leading_location(message, lib, {second_star.line, second_star.first_column, second_star.first_column}, true);
  EXPECT_PRED2(contains, message, "bad_part");
}

TEST_F(BadInput, UnknownNameInEquationPointsAtTheName) {
  const std::string library = R"(
[LeakyPart]
ports = { p = "electrical", n = "electrical" }
equations = ["0 = p.i + n.i", "p.v - n.v = 2*p.i + leakage"]
)";
  const std::string lib = write("parts.toml", library);
  const std::string net = write("net.toml", R"(
[model]
library = ["parts.toml"]

[components.ground]
type = "Ground"

[components.leaky]
type = "LeakyPart"

[connections]
gnd = ["leaky.n", "ground.p"]
)");
  const std::string message = simulate_expecting_error(net);
  const Span name = span_of(library, "leakage");
  expect_leading_location(message, lib, {name.line, name.first_column, name.first_column}, true);
  EXPECT_PRED2(contains, message, "leakage");
  EXPECT_PRED2(contains, message, "leaky");
}

// Three equations for the two unknowns speed and height.
TEST_F(BadInput, TooManyEquationsNamesComponentVariablesAndEquations) {
  const std::string library = R"lib(
[Overdone]
variables = { speed = {}, height = {} }
equations = ["speed = sin(time)", "height = speed^2", "height = cos(time)"]
)lib";
  const std::string lib = write("parts.toml", library);
  const std::string net = write("net.toml", R"(
[model]
library = ["parts.toml"]

[components.overdone]
type = "Overdone"
)");
  const std::string message = simulate_expecting_error(net);
  EXPECT_PRED2(contains, message, "too many");
  EXPECT_PRED2(contains, message, "overdone");
  EXPECT_PRED2(contains, message, "speed");
  EXPECT_PRED2(contains, message, "height");
  EXPECT_TRUE(mentions_location(message, lib, span_of(library, "equations").line)) << message;
}

// One equation for the two unknowns left and right.
TEST_F(BadInput, TooFewEquationsNamesComponentAndVariables) {
  const std::string library = R"lib(
[Loose]
variables = { left = {}, right = {} }
equations = ["left + right = sin(time)"]
)lib";
  const std::string lib = write("parts.toml", library);
  const std::string text = R"(
[model]
library = ["parts.toml"]

[components.loose]
type = "Loose"
)";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  EXPECT_PRED2(contains, message, "too few");
  EXPECT_PRED2(contains, message, "loose");
  EXPECT_TRUE(contains(message, "loose.left") || contains(message, "loose.right")) << message;
  EXPECT_TRUE(mentions_location(message, net, span_of(text, "[components.loose]").line) ||
              mentions_location(message, lib, span_of(library, "[Loose]").line) ||
              mentions_location(message, lib, span_of(library, "equations").line))
      << "the message should point at the instance or its type\n  message: " << message;
}

// Both sources force the same shaft speed: balanced in count, but the speed is over-determined.
TEST_F(BadInput, StructurallySingularTwoSpeedSourcesOnOneShaft) {
  const std::string text = R"(
[components.speed_command]
type = "Constant"
k = 1.0

[components.left_drive]
type = "SpeedSource"

[components.right_drive]
type = "SpeedSource"

[connections]
command = ["speed_command.y", "left_drive.w_ref", "right_drive.w_ref"]
shaft = ["left_drive.flange", "right_drive.flange"]
)";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  EXPECT_PRED2(contains, message, "left_drive");
  EXPECT_PRED2(contains, message, "right_drive");
  const std::string rotational = std::string(LEVER_SOURCE_DIR) + "/components/rotational.toml";
  EXPECT_TRUE(mentions_location(message, net, span_of(text, "[components.left_drive]").line) ||
              mentions_location(message, net, span_of(text, "[components.right_drive]").line) ||
              mentions_location(message, net, span_of(text, "shaft =").line) ||
              contains(message, rotational + ":"))
      << "the message should point at the sources or their equations\n  message: " << message;
}

// Two ideal voltage sources in parallel: the loop voltage is fixed twice.
TEST_F(BadInput, StructurallySingularParallelVoltageSources) {
  const std::string net = write("net.toml", R"(
[components.ground]
type = "Ground"

[components.battery_a]
type = "ConstantVoltage"

[components.battery_b]
type = "ConstantVoltage"

[connections]
top = ["battery_a.p", "battery_b.p"]
bottom = ["battery_a.n", "battery_b.n", "ground.p"]
)");
  const std::string message = simulate_expecting_error(net);
  EXPECT_PRED2(contains, message, "battery_a");
  EXPECT_PRED2(contains, message, "battery_b");
  EXPECT_PRED2(contains, message, std::string(LEVER_SOURCE_DIR) + "/components/electrical.toml:");
}

// The same equation twice: the matching is perfect, but the system is singular for every value.
TEST_F(BadInput, RepeatedEquationIsBadInputNotASolverFailure) {
  const std::string library = R"(
[Twin]
variables = { alpha = {}, beta = {} }
equations = ["alpha + beta = 1", "alpha + beta = 1"]
)";
  const std::string lib = write("parts.toml", library);
  const std::string net = write("net.toml", R"(
[model]
library = ["parts.toml"]

[components.twin]
type = "Twin"
)");
  const std::string message = simulate_expecting_error(net);
  EXPECT_PRED2(contains, message, "twin");
  EXPECT_PRED2(contains, message, "alpha");
  EXPECT_PRED2(contains, message, "beta");
  EXPECT_TRUE(mentions_location(message, lib, span_of(library, "equations").line)) << message;
}

TEST_F(BadInput, MissingGroundNamesTheFloatingCircuit) {
  const std::string text = R"(
[components.battery]
type = "ConstantVoltage"

[components.load]
type = "Resistor"

[connections]
top = ["battery.p", "load.p"]
bottom = ["battery.n", "load.n"]
)";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  EXPECT_PRED2(contains, message, "ground");
  EXPECT_PRED2(contains, message, "battery");
  EXPECT_PRED2(contains, message, "load");
  const std::string head = kPrefix + net + ":";
  EXPECT_TRUE(contains(message, head + std::to_string(span_of(text, "[components.battery]").line) + ":") ||
              contains(message, head + std::to_string(span_of(text, "[components.load]").line) + ":"))
      << "the message should start at one of the floating components in the netlist\n  message: " << message;
}

TEST_F(BadInput, UnknownSignalName) {
  const std::string net = write("net.toml", std::string(kGroundedLoad) + R"(
[connections]
circuit = ["load.p", "load.n", "ground.p"]
)");
  const std::string message = simulate_expecting_error(net, {"--signals", "load.v,load.charge"});
  EXPECT_PRED2(contains, message, "load.charge");
  EXPECT_PRED2(contains, message, "--signals");
}

TEST_F(BadInput, SetUnknownComponent) {
  const std::string net = write("net.toml", std::string(kGroundedLoad) + R"(
[connections]
circuit = ["load.p", "load.n", "ground.p"]
)");
  const std::string message = simulate_expecting_error(net, {"--set", "nothere.R=3"});
  EXPECT_PRED2(contains, message, "--set");
  EXPECT_PRED2(contains, message, "nothere");
  EXPECT_PRED2(contains, message, net);
}

TEST_F(BadInput, SetUnknownParameter) {
  const std::string net = write("net.toml", std::string(kGroundedLoad) + R"(
[connections]
circuit = ["load.p", "load.n", "ground.p"]
)");
  const std::string message = simulate_expecting_error(net, {"--set", "load.Rx=3"});
  EXPECT_PRED2(contains, message, "--set");
  EXPECT_PRED2(contains, message, "load");
  EXPECT_PRED2(contains, message, "Rx");
}

TEST_F(BadInput, SetWithWrongUnit) {
  const std::string net = write("net.toml", R"(
[components.flywheel]
type = "Inertia"
)");
  const std::string message = simulate_expecting_error(net, {"--set", "flywheel.J=3 kg"});
  EXPECT_PRED2(contains, message, "--set");
  EXPECT_PRED2(contains, message, "flywheel");
  EXPECT_PRED2(contains, message, "kg*m^2");
}

// The mistake is in the netlist (nothing drives motor_torque.tau), so that is where to point.
TEST_F(BadInput, UnconnectedSignalInputPointsAtTheInstance) {
  const std::string text = R"(
[components.motor_torque]
type = "TorqueSource"

[components.flywheel]
type = "Inertia"

[connections]
drive = ["motor_torque.flange", "flywheel.a"]
)";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  expect_leading_location(message, net, span_of(text, "[components.motor_torque]"), false);
  EXPECT_PRED2(contains, message, "motor_torque.tau");
}

TEST_F(BadInput, TwoSignalOutputsJoined) {
  const std::string text = R"(
[components.one]
type = "Constant"

[components.two]
type = "Constant"

[components.motor_torque]
type = "TorqueSource"

[components.flywheel]
type = "Inertia"

[connections]
command = ["one.y", "two.y", "motor_torque.tau"]
drive = ["motor_torque.flange", "flywheel.a"]
)";
  const std::string net = write("net.toml", text);
  const std::string message = simulate_expecting_error(net);
  expect_leading_location(message, net, span_of(text, "command ="), false);
  EXPECT_PRED2(contains, message, "one.y");
  EXPECT_PRED2(contains, message, "two.y");
}

}  // namespace
