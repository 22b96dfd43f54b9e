// The candidate physics library of `lever diagnose` as typed templates (docs/diagnose.md, "The
// candidate library"): each effect with its free parameters, their units, physical ranges and the
// value that means "no effect", the netlist edit that inserts it, and the size below which it is
// a calibration of the model rather than a missing effect.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "diagnose/declared_tolerance.hpp"
#include "diagnose/effect_edit.hpp"

namespace lever::diagnose {

struct FreeParameter {
  std::string name;       // the component's parameter name
  std::string unit;       // SI, "" when dimensionless
  double none = 0.0;      // the value with no effect: the model as written
  double lower = 0.0, upper = 0.0;  // physical range (the prior); a fit pinned at a bound other than `none` fails
  double step = 1.0;      // finite-difference step and the fit's scale: about the size of a typical
                          // effect, so the simulations' own scatter stays small beside what it moves
  bool calibrates = false;  // one of the model's own parameters: every candidate is judged against
                            // the model with these moved within their tolerance (Calibration)
  double tolerance = 0.0;   // a tolerance the netlist declares, SI about `none` (a level the model does
                            // not know): free in every fit as well. 0: kParameterTolerance of |none|
  double prior = 0.0;       // width of the physical prior, a normal about `none` (0: flat); ranks
                            // effects the data cannot tell apart by how typical their values are
  bool cap = false;         // a limit that may bind nowhere as written: when none of the effect's
                            // caps binds, they are probed along their ranges (effect_fit.cpp)
};

// The model's own parameters are trusted to this fraction (mass, road load, capacity, resistance,
// regeneration cap): a fitted change within it is calibration, not a missing effect.
inline constexpr double kParameterTolerance = 0.05;

// What the gates need to judge whether a fitted effect is material.
struct EffectSize {
  double energy_share_pct = 0.0;   // battery-energy change over the fitting recordings, % of it
  double coldest_temperature = 0.0, warmest_temperature = 0.0;  // [K] of the fitting recordings
  bool after_other_effects = false;  // a later round: effects found before it are in the model
  // A conditional effect's battery-energy change on each fitting recording, % of that recording's
  // (empty for the others): on a recording where it is inactive it need not fit better.
  std::vector<double> recording_share_pct;
};

struct Candidate {
  std::string effect, component, channel;  // channel: sensor_offset only
  std::vector<FreeParameter> parameters;
  // The edit inserting the effect with these parameter values; empty for sensor_offset, which
  // changes the measurement (measured - offset), not the model.
  std::function<EffectEdit(const std::vector<double>&)> edit;
  // "" when the effect is material at these values, else why not (plain words).
  std::function<std::string(const std::vector<double>&, const EffectSize&)> immaterial;
  bool first_required = false;        // every fitted subset keeps parameter 0 (the effect's own)
  bool switching_thresholds = false;  // parameters 1 and 2 are thresholds found on a grid (thermostatic_load)
  bool conditional = false;           // acts only in some conditions (a temperature): may be inactive held out
  bool per_recording = false;         // one parameter per fitting recording (payload), none on the others
  std::string where;                  // plain words: where it goes ("on mgb's shaft")
};

struct ChannelRange {
  std::string name;
  double range = 0.0;  // max - min of the measurement (SI)
  double noise = 0.0;  // its noise sigma (SI), the sensor's own scatter
};

// The context channels (recorded signals no model variable names, log_map.hpp) the library reads.
inline const std::string kElevationChannel = "elevation";  // [m]
inline const std::string kAmbientChannel = "T_ambient";    // [K]

// Every candidate the netlist's structure allows, from the instances' types: a drag on each
// MotorGenerator's shaft; loads across each BatteryPack's terminals (thermostatic on its
// temperature output), its resistance and capacity; VehicleBody's mass, road load and grade (when
// a Constant drives its grade); RegenLimit's torque and power caps; an offset on each measured
// channel that does not start the model (start_from_recording). With the context channels every
// fitting recording has:
// the grade of the recorded elevation (grade_profile) and a load set by the recorded ambient
// temperature (ambient_load). With two fitting `recordings` (files as given) or more, or one and
// recordings `held_out`: a payload of the body fitted per recording.
// `declared`: the netlist's [diagnose]: a channel's level_tolerance makes its offset calibration
// (free in every fit, immaterial within it); a parameter_tolerance widens a calibration
// parameter's tolerance (a declared parameter diagnose does not calibrate by scale: InputError at
// its line).
std::vector<Candidate> candidate_library(const Model& model, const std::vector<ChannelRange>& offset_channels,
                                         const std::vector<std::string>& context = {},
                                         const std::vector<std::string>& recordings = {}, bool held_out = false,
                                         const DeclaredTolerances& declared = {});

// A top-level instance's parameter value in SI, as the netlist sets it.
double instance_parameter(const Model& model, const std::string& instance, const std::string& parameter);

}  // namespace lever::diagnose
