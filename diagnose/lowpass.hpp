// The low-pass a column map may ask for (`lowpass` in docs/diagnose.md, "Foreign logs: --map"):
// a channel whose information is slow and whose samples are noisy (an accelerometer reading the
// road's grade under the car's vibration) is compared as filtered, the recording and the
// simulation alike, so that its residual is the slow mismatch rather than the sensor's noise.
#pragma once
#include <vector>

namespace lever::diagnose {

// First-order low-pass with time constant `tau` [s], run forward and then backward over the
// samples (no lag: a mismatch stays where it happened), exact for uneven steps. Each pass starts
// at its first sample with a value. NaN samples stay NaN and are passed over, the filter's
// state carried across them.
std::vector<double> zero_phase_lowpass(const std::vector<double>& time, const std::vector<double>& values, double tau);

}  // namespace lever::diagnose
