// Scalable benchmark netlists: the same physical system cut into N sections, so that cost can be
// measured against N while the dynamics stay comparable (totals fixed, per-section values scaled).
#pragma once
#include <filesystem>
#include <string>

namespace lever::bench {

struct GeneratedNetlist {
  std::string name;     // file stem, e.g. "rc_ladder_100"
  std::string toml;     // the netlist text
  std::string signals;  // a couple of variables to sample, for Model::signals
};

// A 1 Hz sine voltage source feeding N series-R / shunt-C sections to ground, far end open.
// Total R = 1 kOhm and total C = 1 mF, so the line's diffusion time (about 0.4 s for the
// slowest mode) is the same for every N and the 1 s horizon is never trivial.
GeneratedNetlist rc_ladder(int sections);

// A 1 Hz sine torque on the first of N inertias joined by N-1 spring-dampers, the last inertia
// damped to a fixed housing. Total inertia 1 kg*m^2 and total (series) stiffness 40 N*m/rad,
// so the first elastic mode (about 3 Hz, lightly damped) does not depend on N.
GeneratedNetlist inertia_chain(int sections);

// Writes netlist.toml to dir/<name>.toml (creating dir) and returns the path.
std::filesystem::path write_netlist(const GeneratedNetlist& netlist, const std::filesystem::path& dir);

}  // namespace lever::bench
