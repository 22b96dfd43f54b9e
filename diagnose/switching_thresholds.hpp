// Where a thermostatic load switches (thermostatic_load's T_on and T_off): read off the residual
// power of the fitting recordings against the instance's temperature, before any re-simulation.
// A load of power P that is on above T_on and off below T_off adds P*on(t) to the measured
// terminal power; every threshold pair on a 0.25 K grid inside the recorded temperatures
// (smoothed over 10 s against sensor noise) is scored by the least-squares P and what it leaves
// unexplained.
#pragma once
#include <string>
#include <vector>

#include "diagnose/simulated_recording.hpp"

namespace lever::diagnose {

struct SwitchingFit {
  bool found = false;   // needs INSTANCE.v and .i measured and a temperature (measured .T, else simulated)
  double T_on = 0.0, T_off = 0.0;  // [K]
  double power = 0.0;   // [W] least-squares P at these thresholds
};

SwitchingFit switching_thresholds(const std::vector<SimulatedRecording>& runs, const std::string& instance);

// on(t) of a hysteresis switch over `temperature` (NaN samples keep the state), off at the start
// unless above T_on.
std::vector<double> hysteresis(const std::vector<double>& temperature, double T_on, double T_off);

}  // namespace lever::diagnose
