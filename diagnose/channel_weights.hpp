// How `lever diagnose` weighs and reads the measured channels: the sigma each residual is divided
// by, the channels an offset may sit on, and whether a mismatch is left once the model's own
// parameters are calibrated.
#pragma once
#include <vector>

#include "diagnose/candidates.hpp"
#include "diagnose/mismatch_region.hpp"
#include "diagnose/recording_set.hpp"

namespace lever::diagnose {

// What the model as written leaves (the residual's RMS over the fitting recordings), never below
// the channel's own noise or 0.1 % of its range: every channel starts with the same weight in the
// fit, and one that already fits is kept so. `mismatches` are the runs' own (their noise).
ChannelSigma channel_sigma(const std::vector<SimulatedRecording>& runs, const std::vector<Mismatch>& mismatches);

// Measured channels an offset may sit on, with their range and noise: not those that started the
// model (an offset there moves the start with it and cancels).
std::vector<ChannelRange> offset_channels(const std::vector<SimulatedRecording>& runs, const std::vector<Mismatch>& mismatches);

// Whether a stretch is still flagged (locate_in_time) with `calibrated` as the residual: then
// "unexplained", else the model so calibrated explains the recordings: "none".
bool mismatch_after_calibration(const std::vector<SimulatedRecording>& runs, const Residuals& calibrated,
                                const ChannelSigma& sigma);

}  // namespace lever::diagnose
