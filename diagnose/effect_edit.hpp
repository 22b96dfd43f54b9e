// What a candidate effect does to a netlist, written once and rendered two ways: applied to the
// netlist in memory while it is fitted, and written as a variant of the input netlist
// (DIR/model_revised.toml) once it is chosen.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "core/declarations.hpp"

namespace lever::diagnose {

// The named library of the parts an effect adds (libraries/effects/).
inline const std::string kEffectsLibrary = "effects";

struct AddedInstance {
  std::string name, type;
  std::vector<std::pair<std::string, double>> parameters;  // SI
  std::string comment;                                     // one line above it in the variant
  std::vector<std::pair<std::string, std::string>> texts = {};  // text parameters (a context channel's name)
};

struct AddedNet {
  std::string name;
  std::vector<std::string> ends;  // an end already in a net joins this one to it
};

struct ParameterChange {
  std::string instance, parameter;
  double value = 0.0;  // SI
  std::string comment;
  // A value fitted for one recording only (a payload): applied when that recording (its file as
  // given) is simulated, and no other; "" for every recording.
  std::string recording = "";
};

struct EffectEdit {
  std::vector<std::string> removed;  // instances, with their connection ends
  std::vector<AddedInstance> added;
  std::vector<AddedNet> nets;
  std::vector<ParameterChange> changed;
};

// `more` after `into`: both effects inserted (diagnose inserts one effect after another).
void append_effect(EffectEdit& into, const EffectEdit& more);

// Applies the edit to a netlist as read (a NetlistEdit body) for simulating `recording` (a file
// as given; "" for none): changes meant for other recordings are left out.
void apply_effect(const EffectEdit& edit, Netlist& netlist, const std::string& recording = "");

// A variant of `base_written` (the path as the variant will name it): [model] base and remove,
// the changed parameters, the added instances and nets, `header` as comment lines at the top.
// A change for one recording only is not the netlist's: it is written as a comment.
std::string effect_variant_text(const EffectEdit& edit, const std::string& base_written,
                                const std::vector<std::string>& header);

}  // namespace lever::diagnose
