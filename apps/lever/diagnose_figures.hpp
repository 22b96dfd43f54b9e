// The figures of the `lever diagnose` report (docs/diagnose.md), in display units: each fitting
// recording's residual over time with its flagged windows, the residual binned over the operating
// region, and the held-out recordings before and after the revision.
#pragma once
#include <string>
#include <vector>

#include "apps/lever/plot_figure.hpp"
#include "diagnose/diagnosis.hpp"

namespace lever::cli {

// How a signal is shown: shown = (SI - offset) / scale. body.v in km/h, *.T in C, SOC as is.
struct DisplayUnit {
  std::string label;  // "" when dimensionless or unknown
  double scale = 1, offset = 0;
};
DisplayUnit display_unit(const std::string& signal);

// Per measured signal: measured - before over time, the recording's windows as bands.
std::vector<LineFigure> residual_figures(const diagnose::RecordingTraces& trace);

// Per measured signal: measured, before and (when simulated) after over time.
std::vector<LineFigure> holdout_figures(const diagnose::RecordingTraces& trace);

// The mean of (measured - before) over the signal's measured range, in %, binned over vehicle
// speed [km/h] x battery power [kW], pooled over the fitting recordings (held_out == false).
HeatFigure region_figure(const std::vector<diagnose::RecordingTraces>& traces, const std::string& signal);

}  // namespace lever::cli
