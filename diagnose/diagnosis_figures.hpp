// The before/after figures and traces of `lever diagnose`: NRMSE and battery-energy error pooled
// over recordings, and each recording's measured and simulated channels for the report.
#pragma once
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"
#include "diagnose/simulated_recording.hpp"

namespace lever::diagnose {

// NRMSE per measured signal over the runs' samples pooled, and the pooled battery-energy error
// (battery.v and battery.i measured); `offset` is taken off the measurement of `offset_channel`.
HoldoutFigures figures(const std::vector<SimulatedRecording>& runs, const std::string& offset_channel = "",
                       double offset = 0.0);

// A run's channels as measured and as the model as written simulates them.
RecordingTraces traces_of(const SimulatedRecording& run, bool held_out, const std::vector<TimeWindow>& windows);

// The revised model's channels (`run`), read through the fitted offset of `offset_channel`.
void set_after(RecordingTraces& t, const SimulatedRecording& run, const std::string& offset_channel, double offset);

}  // namespace lever::diagnose
