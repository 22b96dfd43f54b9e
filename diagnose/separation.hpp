// What would tell apart two effects the recordings fit alike (issue 22, item 2): an offset of a
// recorded torque and a drag on its shaft, a drag at a fixed gear ratio and a road-load term.
// Both fits are compared where they are simulated: on every recorded channel (in its sigma), to
// find the recording and channel that separate them best, and on every signal the model has but
// no recording measures (relative to its own size), to find the measurement that would.
#pragma once
#include <string>
#include <vector>

#include "diagnose/recording_set.hpp"

namespace lever::diagnose {

// One fitted effect's simulations; a sensor offset is the model as written read through it.
struct FittedRuns {
  std::string name;                          // "effect@component" or "effect@channel"
  const std::vector<SimulatedRecording>* runs = nullptr;
  std::string offset_channel = "";           // sensor_offset only
  double offset = 0.0;
};

struct Separation {
  std::string recording, channel;  // the recorded channel (and its recording) where the fits differ most
  double recorded_sigmas = 0.0;    // their difference there, RMS over the channel's sigma
  std::string unrecorded;          // the unmeasured model signal where they differ most ("" when none does)
  double unrecorded_share = 0.0;   // their difference there, RMS over the signal's own RMS
};

// The runs of `a` and `b` must be of the same recordings, in the same order.
Separation separate(const FittedRuns& a, const FittedRuns& b, const ChannelSigma& sigma);

// Plain words: why the two are a set, and what would separate them.
std::string separation_words(const std::string& winner, const std::string& other, const Separation& s);

}  // namespace lever::diagnose
