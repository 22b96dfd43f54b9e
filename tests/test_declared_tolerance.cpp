// A netlist's [diagnose] level_tolerance and parameter_tolerance (diagnose/declared_tolerance.hpp):
// read through a variant's base, converted to SI from the channel's unit or read as a fraction,
// taken by the candidates that calibrate the parameter, and bad input named at its line.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "core/error.hpp"
#include "core/model.hpp"
#include "diagnose/candidates.hpp"
#include "diagnose/declared_tolerance.hpp"
#include "tests/support/run_lever.hpp"

namespace lever {
namespace {

using test::ScratchDirectory;
using test::source_path;

// A variant of the i3 with `diagnose` as its [diagnose] section (from line 4 of the file).
std::string i3_variant(const ScratchDirectory& dir, const std::string& diagnose) {
  const std::string path = dir.file("variant.toml");
  std::ofstream(path) << "[model]\nbase = \"" << source_path("models/bmw_i3.toml") << "\"\n\n" << diagnose;
  return path;
}

diagnose::DeclaredTolerances read(const std::string& path) { return diagnose::declared_tolerances(path, *load_model(path)); }

// The InputError that reading the declared tolerances of `path`, or the library taking them, throws.
InputError error_of(const std::string& path) {
  const auto model = load_model(path);
  try {
    diagnose::candidate_library(*model, {}, {}, {}, false, diagnose::declared_tolerances(path, *model));
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << path;
  return InputError("");
}

TEST(DeclaredTolerance, IsReadInTheChannelsUnitOrAsAFractionAndThroughAVariantsBase) {
  const ScratchDirectory dir;
  const auto own = read(i3_variant(dir, "[diagnose.level_tolerance]\n\"battery.v\" = \"800 mV\"\n\"battery.T\" = \"2 K\"\n"
                                        "[diagnose.parameter_tolerance]\n\"battery.Q_cell\" = \"20 %\"\n\"motor.loss_scale\" = 0.3\n"));
  ASSERT_EQ(own.level.size(), 2u);
  EXPECT_DOUBLE_EQ(own.level.at("battery.v"), 0.8);
  EXPECT_DOUBLE_EQ(own.level.at("battery.T"), 2.0);
  ASSERT_EQ(own.parameter.size(), 3u) << "its two and the base's resistance level";
  EXPECT_DOUBLE_EQ(own.parameter.at("battery.Q_cell"), 0.2);
  EXPECT_DOUBLE_EQ(own.fraction("motor", "loss_scale", 0.05), 0.3);
  EXPECT_DOUBLE_EQ(own.fraction("motor", "loss_scale", 0.5), 0.5) << "never below the tolerance it widens";
  EXPECT_DOUBLE_EQ(own.fraction("body", "m", 0.05), 0.05) << "undeclared";
  const std::string base_only = i3_variant(dir, "");
  const auto inherited = read(base_only);
  EXPECT_EQ(inherited.level.count("battery.v"), 1u) << "the i3 declares its pack's voltage level";
  EXPECT_EQ(inherited.parameter.count("battery.r_scale"), 1u) << "and its resistance level";
  EXPECT_EQ(inherited.parameter.count("battery.Q_cell"), 1u) << "and the capacity its SoC counts";
}

// A variant's [diagnose] tables merge with its base's name by name: one more declaration keeps the
// base's others, and a name it declares again takes the variant's value.
TEST(DeclaredTolerance, AVariantAddsToItsBasesDeclarationsNameByName) {
  const ScratchDirectory dir;
  const auto merged = read(i3_variant(dir, "[diagnose.parameter_tolerance]\n\"motor.loss_scale\" = 0.3\n"
                                           "\"battery.r_scale\" = \"10 %\"\n"));
  EXPECT_EQ(merged.level.count("battery.v"), 1u) << "the base's level, in a table the variant does not write";
  ASSERT_EQ(merged.parameter.size(), 3u) << "the variant's two and the base's capacity";
  EXPECT_DOUBLE_EQ(merged.parameter.at("motor.loss_scale"), 0.3);
  EXPECT_DOUBLE_EQ(merged.parameter.at("battery.r_scale"), 0.1) << "the variant's value replaces the base's 40 %";
}

// The capacity declared 20 %: its calibration spans 20 % of Q_cell, and a change within it is
// immaterial (calibration, never an effect), one beyond it is not.
TEST(DeclaredTolerance, WidensTheCalibrationAndTheMaterialityOfTheParameter) {
  const ScratchDirectory dir;
  const std::string path = i3_variant(dir, "[diagnose.parameter_tolerance]\n\"battery.Q_cell\" = \"20 %\"\n");
  const auto model = load_model(path);
  const std::vector<diagnose::Candidate> library =
      diagnose::candidate_library(*model, {}, {}, {}, false, diagnose::declared_tolerances(path, *model));
  const auto capacity = std::find_if(library.begin(), library.end(), [](const diagnose::Candidate& c) { return c.effect == "capacity_error"; });
  ASSERT_NE(capacity, library.end());
  const double q = capacity->parameters[0].none;
  EXPECT_NEAR(capacity->parameters[0].tolerance, 0.2 * q, 1e-9 * q);
  EXPECT_FALSE(capacity->immaterial({0.85 * q}, {}).empty()) << "15 %: within the declared 20 %";
  EXPECT_TRUE(capacity->immaterial({0.75 * q}, {}).empty()) << "25 %: beyond it";
  const auto mass = std::find_if(library.begin(), library.end(), [](const diagnose::Candidate& c) { return c.effect == "mass_error"; });
  ASSERT_NE(mass, library.end());
  EXPECT_EQ(mass->parameters[0].tolerance, 0.0) << "undeclared: the 5 % that only judges";
  EXPECT_TRUE(mass->immaterial({0.85 * mass->parameters[0].none}, {}).empty());
}

TEST(DeclaredTolerance, AChannelTheModelLacksIsNamedAtItsLineWithTheCloseNames) {
  const ScratchDirectory dir;
  const InputError e = error_of(i3_variant(dir, "[diagnose.level_tolerance]\n\"battery.vv\" = \"1 V\"\n"));
  EXPECT_EQ(e.where().line, 5);
  EXPECT_NE(std::string(e.what()).find("'battery.vv' names no variable"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("battery.v"), std::string::npos) << e.what();
}

TEST(DeclaredTolerance, AQuantityOfTheWrongKindOrSignIsNamedAtItsLine) {
  const ScratchDirectory dir;
  for (const char* bad : {"\"2 kg\"", "\"-1 V\"", "1.5"}) {
    const InputError e = error_of(i3_variant(dir, std::string("[diagnose.level_tolerance]\n\"battery.v\" = ") + bad + "\n"));
    EXPECT_EQ(e.where().line, 5) << bad;
    EXPECT_EQ(e.component(), bad == std::string("1.5") ? "" : "battery.v") << bad;
  }
  const InputError celsius = error_of(i3_variant(dir, "[diagnose.level_tolerance]\n\"battery.T\" = \"2 C\"\n"));
  EXPECT_NE(std::string(celsius.what()).find("write it in K"), std::string::npos) << celsius.what();
}

TEST(DeclaredTolerance, AParameterDiagnoseDoesNotCalibrateByScaleIsNamedAtItsLine) {
  const ScratchDirectory dir;
  const InputError missing = error_of(i3_variant(dir, "[diagnose.parameter_tolerance]\n\"battery.r_scal\" = 0.3\n"));
  EXPECT_EQ(missing.where().line, 5);
  EXPECT_NE(std::string(missing.what()).find("names no parameter"), std::string::npos) << missing.what();
  EXPECT_NE(std::string(missing.what()).find("battery.r_scale"), std::string::npos) << missing.what();
  const InputError unscaled = error_of(i3_variant(dir, "[diagnose.parameter_tolerance]\n\"body.F0\" = 0.3\n"));
  EXPECT_EQ(unscaled.where().line, 5);
  EXPECT_NE(std::string(unscaled.what()).find("does not calibrate 'body.F0' by its scale"), std::string::npos)
      << unscaled.what();
  const InputError unit = error_of(i3_variant(dir, "[diagnose.parameter_tolerance]\n\"battery.r_scale\" = \"3 V\"\n"));
  EXPECT_NE(std::string(unit.what()).find("not a fraction"), std::string::npos) << unit.what();
}

TEST(DeclaredTolerance, AnUnknownSettingIsNamed) {
  const ScratchDirectory dir;
  const InputError e = error_of(i3_variant(dir, "[diagnose]\nlevel_tolerances = { \"battery.v\" = \"1 V\" }\n"));
  EXPECT_EQ(e.where().line, 5);
  EXPECT_NE(std::string(e.what()).find("known: level_tolerance, parameter_tolerance"), std::string::npos) << e.what();
}

// `lever check` reads [diagnose] as diagnose does: what it declares is listed, a bad key is exit 2
// at its line before any diagnosis.
TEST(DeclaredTolerance, CheckListsItAndStopsAtABadKey) {
  const ScratchDirectory dir;
  const auto good = test::run_lever({"check", source_path("models/bmw_i3.toml")});
  ASSERT_EQ(good.exit_code, 0) << good.err;
  EXPECT_NE(good.out.find("diagnose tolerances      battery.v level 1.5 V, battery.Q_cell 5 %, battery.r_scale 40 %"), std::string::npos)
      << good.out;
  const std::string bad = i3_variant(dir, "[diagnose.parameter_tolerance]\n\"body.F0\" = 0.3\n");
  const auto run = test::run_lever({"check", bad});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("variant.toml:5"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("body.F0"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace lever
