// Whether a recording's battery energy is explained: its error once the model's own parameters
// are calibrated within their tolerances (what the netlist and kParameterTolerance allow it to be
// off by), against the scatter the recording's own noise gives the energy figure. A verdict of
// "none" ("the model explains the recordings within their noise") is only true when every
// recording's energy passes; otherwise the diagnosis is `unexplained` and says how far off.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "diagnose/recording_set.hpp"

namespace lever::diagnose {

// Noise allowance: this many standard deviations of the energy figure's scatter from the
// measurement's white noise, and never less than the floor: a sensor's slow drift (the bench's
// makes the UDDS energy scatter by 0.2 %), the solver's scatter and a sampled log's quadrature.
inline constexpr double kEnergySigmas = 3.0;
inline constexpr double kEnergyFloorPct = 1.0;

struct EnergyCheck {
  std::string recording;                 // as given
  std::optional<double> error_pct;       // measured against simulated, as simulated
  std::optional<double> calibrated_pct;  // the same after the calibration
  double allowed_pct = 0.0;              // what the noise allows (kEnergySigmas, kEnergyFloorPct)
  bool beyond() const { return calibrated_pct && std::abs(*calibrated_pct) > allowed_pct; }
};

// Per run: `residuals` are weighted_residuals(runs, sigma), `calibrated` the same after the
// calibration (the same elements, moved). The calibration's move of the simulated pack voltage
// and current is read back from the residual elements.
std::vector<EnergyCheck> energy_checks(const std::vector<SimulatedRecording>& runs, const Residuals& residuals,
                                       const Residuals& calibrated, const ChannelSigma& sigma);

// "TripB30.csv's battery energy is off by 3.5 % after calibration, where noise allows 0.6 %", or ""
// when every recording passes.
std::string energy_beyond_noise(const std::vector<EnergyCheck>& checks);

}  // namespace lever::diagnose
