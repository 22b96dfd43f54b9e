#include "bench/concealed/recording_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "bench/concealed/concealed.hpp"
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
  int set;       // the first channel set (index in channel_set_names()) that records it
};

constexpr double kMissingShare = 0.003;
constexpr double kDriftTime = 30;    // s, AR(1) correlation time
constexpr double kDriftShare = 0.3;  // AR(1) sigma over the white noise's

const std::vector<Channel>& channels() {
  static const std::vector<Channel> list{
      {"body.v", "body.v [km/h]", 3.6, 0, 0.03, 0, 4, 0},
      {"battery.v", "battery.v [V]", 1, 0, 0.3, 0.1, 1, 0},
      {"battery.i", "battery.i", 1, 0, 0.5, 0.1, 1, 0},
      {"battery.SOC", "battery.SOC", 1, 0, 0.0005, 0.001, 3, 1},
      {"battery.T", "battery.T [C]", 1, -273.15, 0.1, 0.1, 1, 2},
      // A resolver's speed (10 rpm of noise) and the inverter's torque estimate.
      {"mga.w", "mga.w [rpm]", 60 / (2 * M_PI), 0, 1.0, 1, 0, 3},
      {"mgb.w", "mgb.w [rpm]", 60 / (2 * M_PI), 0, 1.0, 1, 0, 3},
      {"mga.tau", "mga.tau [N*m]", 1, 0, 0.5, 0.1, 1, 3},
      {"mgb.tau", "mgb.tau [N*m]", 1, 0, 0.5, 0.1, 1, 3},
  };
  return list;
}

int set_index(const std::string& set) {
  const auto& names = channel_set_names();
  const auto it = std::find(names.begin(), names.end(), set);
  if (it == names.end()) throw std::runtime_error("unknown channel set '" + set + "' (expected vi, vi_soc, vi_soc_temp or vi_soc_temp_motors)");
  return static_cast<int>(it - names.begin());
}

// The channels set records, in the order written.
std::vector<Channel> recorded(const std::string& set) {
  const int index = set_index(set);
  std::vector<Channel> out;
  for (const Channel& c : channels())
    if (c.set <= index) out.push_back(c);
  return out;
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

std::size_t index_of(const std::vector<Channel>& list, const std::string& signal) {
  for (std::size_t s = 0; s < list.size(); ++s)
    if (signal == list[s].signal) return s;
  throw std::logic_error("no channel " + signal);
}

std::string cell(double written, const Channel& c) {
  if (std::isnan(written)) return "";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*f", c.decimals, written);
  return buffer;
}

}  // namespace

const std::vector<std::string>& channel_set_names() {
  static const std::vector<std::string> names{"vi", "vi_soc", "vi_soc_temp", "vi_soc_temp_motors"};
  return names;
}

std::vector<std::string> recording_signals(const std::string& set) {
  std::vector<std::string> s{"cycle.v_target"};
  for (const Channel& c : recorded(set)) s.push_back(c.signal);
  return s;
}

double write_recording(const Results& results, const std::string& path, const std::string& set,
                       const SensorOffset& offset, std::mt19937& rng) {
  const std::vector<Channel> list = recorded(set);
  const std::vector<double>& t = results.time;
  std::vector<std::vector<double>> si;       // per channel, SI, NaN where missing
  std::vector<std::vector<double>> written;  // per channel, in its unit
  std::bernoulli_distribution missing(kMissingShare);
  for (const Channel& c : list) {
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
  for (const Channel& c : list) out << "," << c.header;
  out << "\n";
  const std::vector<double> target = column(results, "cycle.v_target");
  for (std::size_t k = 0; k < t.size(); ++k) {
    out << number_text(t[k]) << "," << number_text(target[k]);
    for (std::size_t s = 0; s < list.size(); ++s) out << "," << cell(written[s][k], list[s]);
    out << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path);

  const auto& v = si[index_of(list, "battery.v")];
  const auto& i = si[index_of(list, "battery.i")];
  std::vector<double> power(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) power[k] = v[k] * i[k];
  return integral(t, power);
}

}  // namespace lever::concealed
