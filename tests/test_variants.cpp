// Variant netlists ([model] base = "..."): overrides, replacements, removals and chains checked
// against closed forms (RC time constants, a constant-current discharge), `lever check`'s counts,
// the bad-input messages, path resolution, and the two shipped Volt variants.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/netlist.hpp"
#include "core/netlist_variant.hpp"
#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace lever {
namespace {

using test::run_lever;
using test::ScratchDirectory;
using test::source_path;
using test::test_model;

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// capacitor.v against 10*exp(-t/tau) over the whole run.
void expect_rc_decay(const std::string& netlist, double tau, double stop_time) {
  const test::SignalTable sim = test::to_signal_table(test::simulate_netlist(netlist));
  const auto& t = sim.time();
  const auto& v = sim.column("capacitor.v");
  EXPECT_NEAR(t.back(), stop_time, 1e-12);
  for (std::size_t k = 0; k < t.size(); ++k) ASSERT_NEAR(v[k], 10.0 * std::exp(-t[k] / tau), 1e-5) << "t = " << t[k];
}

// The number after `label` in `lever check` output.
int check_count(const std::string& out, const std::string& label) {
  const std::size_t at = out.find(label);
  return at == std::string::npos ? -1 : std::atoi(out.c_str() + at + label.size());
}

TEST(Variants, OverrideChangesOneParameterAndKeepsTheRest) {
  // R 1 kOhm -> 2 kOhm: tau 1 s -> 2 s; stop_time from the variant, rtol 1e-9 from the base.
  const Netlist net = read_netlist(test_model("variant_rc_slower.toml"));
  EXPECT_EQ(net.settings.stop_time, 4.0);
  EXPECT_EQ(net.settings.rtol, 1e-9);
  EXPECT_EQ(net.components.size(), 3u);
  expect_rc_decay(test_model("variant_rc_slower.toml"), 2.0, 4.0);
}

TEST(Variants, ReplaceGivesTheInstanceANewType) {
  // A 2 mA sink on 1 mF: v = 10 - 2*t.
  const test::SignalTable sim = test::to_signal_table(test::simulate_netlist(test_model("variant_rc_current_sink.toml")));
  const auto& t = sim.time();
  const auto& v = sim.column("capacitor.v");
  const auto& i = sim.column("resistor.i");  // a resistor's would fall with v
  for (std::size_t k = 0; k < t.size(); ++k) {
    ASSERT_NEAR(v[k], 10.0 - 2.0 * t[k], 1e-6) << "t = " << t[k];
    ASSERT_NEAR(i[k], 2e-3, 1e-12) << "t = " << t[k];
  }
  const auto run = run_lever({"check", test_model("variant_rc_current_sink.toml")});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("variant of rc_discharge.toml: removed 0 instances, replaced 1 (resistor), changed 0"),
            std::string::npos)
      << run.out;
}

TEST(Variants, RemoveDropsTheInstanceItsEndsAndItsSummaryEntries) {
  // Two 1 kOhm in parallel (tau 0.5 s) less one: tau = 1 s.
  expect_rc_decay(test_model("variant_parallel_one_removed.toml"), 1.0, 2.0);
  const Netlist net = read_netlist(test_model("variant_parallel_one_removed.toml"));
  ASSERT_EQ(net.connections.size(), 2u);  // top, bottom; tap had one end left
  for (const ConnectionDecl& c : net.connections) {
    EXPECT_EQ(c.ends.size(), c.name == "top" ? 2u : 3u) << c.name;
    for (const PortRefDecl& end : c.ends) EXPECT_NE(end.path.rfind("r2.", 0), 0u) << c.name;
  }
  ASSERT_EQ(net.summary.size(), 1u);
  EXPECT_EQ(net.summary[0].name, "v_end");

  const auto base = run_lever({"check", test_model("variant_parallel_base.toml")});
  const auto variant = run_lever({"check", test_model("variant_parallel_one_removed.toml")});
  ASSERT_EQ(variant.exit_code, 0) << variant.err;
  EXPECT_EQ(check_count(base.out, "components"), 4);
  EXPECT_EQ(check_count(variant.out, "components"), 3);
  EXPECT_NE(variant.out.find("variant of variant_parallel_base.toml: removed 1 instances (r2), replaced 0, changed 0"),
            std::string::npos)
      << variant.out;
  EXPECT_NE(variant.out.find("nets dropped (fewer than two ends left): tap"), std::string::npos) << variant.out;
  EXPECT_NE(variant.out.find("summary entries dropped (they name a removed instance): r2_heat"), std::string::npos)
      << variant.out;
}

TEST(Variants, AVariantOfAVariantAppliesBothEdits) {
  // R doubled by the first, C doubled by the second: tau = 4 s.
  expect_rc_decay(test_model("variant_rc_chain.toml"), 4.0, 4.0);
  const auto run = run_lever({"check", test_model("variant_rc_chain.toml")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("model RcChain: ok"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("variant of variant_rc_slower.toml: removed 0 instances, replaced 0, changed 1 (capacitor)"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("variant of rc_discharge.toml: removed 0 instances, replaced 0, changed 1 (resistor)"),
            std::string::npos)
      << run.out;
}

// Each bad variant exits 2 with the variant's file:line and the message.
void expect_bad(const std::string& file, const std::string& where, const std::string& message) {
  const auto run = run_lever({"check", file});
  EXPECT_EQ(run.exit_code, 2) << run.out;
  EXPECT_NE(run.err.find(where), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(message), std::string::npos) << run.err;
}

TEST(Variants, BadVariantsAreInputErrorsAtTheVariantsLine) {
  const ScratchDirectory dir;
  const std::string rc = test_model("rc_discharge.toml");
  write(dir.file("unknown.toml"), "[model]\nbase = \"" + rc + "\"\nremove = [\"resistor\", \"resistr\"]\n");
  expect_bad(dir.file("unknown.toml"), dir.file("unknown.toml") + ":3:23: component 'resistr'",
             "the base netlist " + rc + " has no instance 'resistr'");
  write(dir.file("missing.toml"), "[model]\nbase = \"nowhere.toml\"\n");
  expect_bad(dir.file("missing.toml"), dir.file("missing.toml") + ":2:8", "base netlist 'nowhere.toml' not found");
  write(dir.file("a.toml"), "[model]\nbase = \"b.toml\"\n");
  write(dir.file("b.toml"), "[model]\nbase = \"a.toml\"\n");
  expect_bad(dir.file("a.toml"), dir.file("b.toml") + ":2:8", "the bases form a cycle: a.toml -> b.toml -> a.toml");
  write(dir.file("untyped.toml"), "[model]\nbase = \"" + rc + "\"\n\n[components.extra]\nR = 5.0\n");
  expect_bad(dir.file("untyped.toml"), dir.file("untyped.toml") + ":4:13: component 'extra'",
             "has no type and the base netlist");
  write(dir.file("both.toml"), "[model]\nbase = \"" + rc + "\"\nremove = [\"resistor\"]\n\n[components.resistor]\nR = 5.0\n");
  expect_bad(dir.file("both.toml"), dir.file("both.toml") + ":5:13", "is both removed");
  write(dir.file("no_base.toml"), "[model]\nremove = [\"resistor\"]\n");
  expect_bad(dir.file("no_base.toml"), dir.file("no_base.toml") + ":2:10", "remove edits a base netlist");
  // Removing the only driver of a signal input: the usual check, naming the variant's removal.
  write(dir.file("cut.toml"), "[model]\nbase = \"" + source_path("models/volt_ev.toml") + "\"\nremove = [\"regen_limit\"]\n");
  expect_bad(dir.file("cut.toml"), "component 'controller': signal input 'controller.tau_regen_max' is not connected",
             "(the variant " + dir.file("cut.toml") + ":3 removed regen_limit, which controller was connected to)");
}

TEST(Variants, PathsStayRelativeToTheFileThatWritesThem) {
  // The variant lives elsewhere; the base's table files resolve beside the base, and a file the
  // variant names beside the variant: there, y doubled, so the integral of the table doubles.
  const ScratchDirectory dir;
  const std::string base = std::filesystem::relative(test_model("table_drive.toml"), dir.file("")).string();
  write(dir.file("same.toml"), "[model]\nbase = \"" + base + "\"\n");
  write(dir.file("doubled.toml"), "[model]\nbase = \"" + base + "\"\n\n[components.linear_table]\nfile = \"doubled.csv\"\n");
  write(dir.file("doubled.csv"), "u,y\n0,0\n1,4\n2,4\n3,-2\n");
  const auto integral = [](const std::string& netlist) {
    return test::to_signal_table(test::simulate_netlist(netlist)).column("linear_integral.y").back();
  };
  const double from_base = integral(test_model("table_drive.toml"));
  // Trapezoids of (0,0) (1,2) (2,2) (3,-1), then -1 held to u = 4: 1 + 2 + 0.5 - 1 = 2.5.
  EXPECT_NEAR(from_base, 2.5, 1e-6);
  EXPECT_NEAR(integral(dir.file("same.toml")), from_base, 1e-9);
  EXPECT_NEAR(integral(dir.file("doubled.toml")), 2 * from_base, 1e-6);
}

// A variant written away from its base (lever diagnose's model_revised.toml) still runs
// `--cycle udds` from the base's cycles/, and to the same end time as the base.
TEST(Variants, StandardCycleIsFoundBesideTheBaseWhenNotBesideTheVariant) {
  const ScratchDirectory dir;
  const std::string variant = dir.file("revised.toml");
  write(variant, "[model]\nbase = \"" + source_path("models/volt_ev.toml") + "\"\n[components.body]\nm = 1800.0\n");
  const auto run = run_lever({"simulate", variant, "--cycle", "hwfet", "--signals", "body.v", "-o", dir.file("out.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const test::SignalTable out = test::read_signal_csv(dir.file("out.csv"));
  EXPECT_NEAR(out.time().back(), 765.0, 1e-9);  // the HWFET's last second
}

TEST(Variants, SectionsTheCoreDoesNotReadAreInheritedByKey) {
  // [plots]: the base's first, the variant's replace by key, those over a removed instance dropped.
  const ScratchDirectory dir;
  write(dir.file("base.toml"), test::read_file(test_model("variant_parallel_base.toml")) +
                                   "\n[plots.heat]\nseries = [\"r2.i\"]\n\n[plots.voltage]\nseries = [\"capacitor.v\"]\n");
  write(dir.file("variant.toml"), "[model]\nbase = \"base.toml\"\nremove = [\"r2\"]\n\n[plots.voltage]\nseries = "
                                  "[\"r1.v\"]\n\n[plots.current]\nseries = [\"r1.i\"]\n");
  std::vector<std::string> dropped;
  const std::vector<SectionEntry> plots = inherited_section(dir.file("variant.toml"), "plots", &dropped);
  ASSERT_EQ(plots.size(), 2u);
  EXPECT_EQ(plots[0].key, "voltage");
  EXPECT_EQ(plots[0].file, dir.file("variant.toml"));
  EXPECT_EQ(plots[0].where.line, 5);
  EXPECT_EQ(plots[1].key, "current");
  EXPECT_EQ(dropped, std::vector<std::string>{"heat"});
  const auto run = run_lever({"check", dir.file("variant.toml")});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("plots dropped (they name a removed instance): heat"), std::string::npos) << run.out;
}

// ------------------------------------------------------------------ the shipped Volt variants

test::SignalTable run_volt(const std::string& netlist, const std::string& signals) {
  const ScratchDirectory dir;
  const auto run = run_lever({"simulate", source_path(netlist), "--cycle", "udds", "--stop-time", "120", "--interval", "0.1", "--signals",
                              signals, "-o", dir.file("run.csv")});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return test::read_signal_csv(dir.file("run.csv"));
}

TEST(Variants, VoltOneMotorChecksWithoutMgaAndItsPlanetary) {
  const auto base = run_lever({"check", source_path("models/volt_ev.toml")});
  const auto run = run_lever({"check", source_path("models/volt_ev_one_motor.toml")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(check_count(run.out, "components"), check_count(base.out, "components") - 6) << run.out;
  EXPECT_NE(run.out.find("variant of volt_ev.toml: removed 6 instances (mga, pg1, owc, housing, c1, open), replaced 0, "
                         "changed 1 (controller)"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("summary entries dropped (they name a removed instance): energy_MJ.mga"), std::string::npos);
  const Netlist net = read_netlist(source_path("models/volt_ev_one_motor.toml"));
  for (const InstanceDecl& i : net.components) EXPECT_NE(i.name, "mga");
  for (const SummaryDecl& s : net.summary) EXPECT_EQ(s.expression.find("mga"), std::string::npos) << s.name;
}

TEST(Variants, VoltOneMotorPutsTheWholeAxleTorqueOnMgb) {
  const test::SignalTable sim =
      run_volt("models/volt_ev_one_motor.toml", "driver.tau,mgb.tau,mgb.w,body.v,controller.tau_brake");
  for (const std::string& name : sim.names) EXPECT_NE(name.rfind("mga.", 0), 0u) << name;
  const auto& tau_req = sim.column("driver.tau");
  const auto& tau_b = sim.column("mgb.tau");
  const auto& w_b = sim.column("mgb.w");
  const auto& v = sim.column("body.v");
  const auto& brake = sim.column("controller.tau_brake");
  const double ratio = 2.64 * (1 + 1.8);  // final drive times PG2 with its ring held
  int driving = 0;
  for (std::size_t k = 0; k < sim.rows(); ++k) {
    // Kinematics: MGB turns at the wheel speed times the whole ratio.
    EXPECT_NEAR(w_b[k], v[k] / 0.316 * ratio, 1e-3 * (1 + std::abs(w_b[k]))) << "t = " << sim.time()[k];
    if (brake[k] != 0.0) continue;  // friction brakes share the request
    EXPECT_NEAR(tau_req[k], tau_b[k] * ratio, 1e-6 * (1 + std::abs(tau_req[k]))) << "t = " << sim.time()[k];
    driving += tau_req[k] > 10.0;
  }
  EXPECT_GT(driving, 100);  // the check saw real traction, at low speed (v < 15 km/h) too
}

TEST(Variants, VoltFinalDriveScalesMgbSpeedByTheRatio) {
  const test::SignalTable base = run_volt("models/volt_ev.toml", "mgb.w,body.v");
  const test::SignalTable shorter = run_volt("models/volt_ev_final_drive.toml", "mgb.w,body.v");
  const auto per_speed = [](const test::SignalTable& s, std::size_t k) { return s.column("mgb.w")[k] / s.column("body.v")[k]; };
  int compared = 0;
  for (std::size_t k = 0; k < base.rows() && k < shorter.rows(); ++k) {
    if (base.column("body.v")[k] < 5.0 || shorter.column("body.v")[k] < 5.0) continue;
    EXPECT_NEAR(per_speed(shorter, k) / per_speed(base, k), 3.02 / 2.64, 1e-6) << "t = " << base.time()[k];
    ++compared;
  }
  EXPECT_GT(compared, 100);
}

}  // namespace
}  // namespace lever
