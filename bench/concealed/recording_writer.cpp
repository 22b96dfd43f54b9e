#include "bench/concealed/recording_writer.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "bench/concealed/simulate_truth.hpp"
#include "core/number_text.hpp"

namespace lever::concealed {
namespace {

// A measured channel: written = SI*scale + shift, in the header's unit. Some headers carry a unit
// and some not, so that a reader's unit handling is exercised.
struct Channel {
  const char* signal;
  const char* header;
  double scale, shift;
  double noise;  // white, 1 sigma, SI
  double step;   // quantization in the written unit, 0: none
  int decimals;  // written with this many decimals
};

constexpr double kMissingShare = 0.003;
constexpr double kDriftTime = 30;    // s, AR(1) correlation time
constexpr double kDriftShare = 0.3;  // AR(1) sigma over the white noise's

const std::vector<Channel>& channels() {
  static const std::vector<Channel> list{
      {"body.v", "body.v [km/h]", 3.6, 0, 0.03, 0, 4},
      {"battery.v", "battery.v [V]", 1, 0, 0.3, 0.1, 1},
      {"battery.i", "battery.i", 1, 0, 0.5, 0.1, 1},
      {"battery.SOC", "battery.SOC", 1, 0, 0.0005, 0.001, 3},
      {"battery.T", "battery.T [C]", 1, -273.15, 0.1, 0.1, 1},
  };
  return list;
}

// The channel's SI measurement: truth + offset + white noise + AR(1) drift.
std::vector<double> measure(const std::vector<double>& t, const std::vector<double>& truth, const Channel& c,
                            double offset, std::mt19937& rng) {
  std::normal_distribution<double> normal(0, 1);
  const double drift_sigma = kDriftShare * c.noise;
  double drift = drift_sigma * normal(rng);  // stationary start
  std::vector<double> y(truth.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (k > 0) {
      const double phi = std::exp(-(t[k] - t[k - 1]) / kDriftTime);
      drift = phi * drift + drift_sigma * std::sqrt(1 - phi * phi) * normal(rng);
    }
    y[k] = truth[k] + offset + c.noise * normal(rng) + drift;
  }
  return y;
}

std::size_t index_of(const std::string& signal) {
  for (std::size_t s = 0; s < channels().size(); ++s)
    if (signal == channels()[s].signal) return s;
  throw std::logic_error("no channel " + signal);
}

std::string cell(double written, const Channel& c) {
  if (std::isnan(written)) return "";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*f", c.decimals, written);
  return buffer;
}

}  // namespace

const std::vector<std::string>& recording_signals() {
  static const std::vector<std::string> list = [] {
    std::vector<std::string> s{"cycle.v_target"};
    for (const Channel& c : channels()) s.push_back(c.signal);
    return s;
  }();
  return list;
}

double write_recording(const Results& results, const std::string& path, const SensorOffset& offset,
                       std::mt19937& rng) {
  const std::vector<double>& t = results.time;
  std::vector<std::vector<double>> si;       // per channel, SI, NaN where missing
  std::vector<std::vector<double>> written;  // per channel, in its unit
  std::bernoulli_distribution missing(kMissingShare);
  for (const Channel& c : channels()) {
    std::vector<double> y = measure(t, column(results, c.signal), c, c.signal == offset.channel ? offset.offset : 0, rng);
    std::vector<double> w(y.size());
    for (std::size_t k = 0; k < y.size(); ++k) {
      w[k] = y[k] * c.scale + c.shift;
      if (c.step > 0) w[k] = std::round(w[k] / c.step) * c.step;
      if (missing(rng)) w[k] = std::numeric_limits<double>::quiet_NaN();
      y[k] = (w[k] - c.shift) / c.scale;  // what a reader gets back
    }
    si.push_back(std::move(y));
    written.push_back(std::move(w));
  }

  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "time,cycle.v_target";
  for (const Channel& c : channels()) out << "," << c.header;
  out << "\n";
  const std::vector<double> target = column(results, "cycle.v_target");
  for (std::size_t k = 0; k < t.size(); ++k) {
    out << number_text(t[k]) << "," << number_text(target[k]);
    for (std::size_t s = 0; s < channels().size(); ++s) out << "," << cell(written[s][k], channels()[s]);
    out << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path);

  const auto& v = si[index_of("battery.v")];
  const auto& i = si[index_of("battery.i")];
  std::vector<double> power(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) power[k] = v[k] * i[k];
  return integral(t, power);
}

}  // namespace lever::concealed
