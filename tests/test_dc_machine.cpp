// DC_PermanentMagnet (components/machines.toml) on a constant 100 V without load: by hand,
// psi_e = (VaNominal - Ra*IaNominal)/wNominal = 95 V / (1425 rpm), the no-load speed is
// Va/psi_e, and the energy drawn equals the kinetic energy of the rotor and load plus Ra's heat.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace lever {
namespace {

TEST(DcPermanentMagnet, RunsUpToTheNoLoadSpeedAndConservesEnergy) {
  test::ScratchDirectory dir;
  const std::string path = dir.file("net.toml");
  std::ofstream(path) << R"(
[settings]
stop_time = 3.0
interval = 0.001
rtol = 1e-9
[components.source]
type = "ConstantVoltage"
V = 100.0
[components.ground]
type = "Ground"
[components.dcpm]
type = "DC_PermanentMagnet"
la.i = { start = 0.0, fixed = true }
inertiaRotor.w = { start = 0.0, fixed = true }
[components.load]
type = "Inertia"
J = 0.15
[components.meter]
type = "CurrentSensor"
[connections]
plus = ["source.p", "meter.p"]
armature = ["meter.n", "dcpm.pin_ap"]
minus = ["source.n", "dcpm.pin_an", "ground.p"]
shaft = ["dcpm.flange", "load.a"]
)";
  const test::SignalTable s = test::to_signal_table(test::simulate_netlist(path));
  const double psi_e = 95.0 / (1425 * 2 * std::numbers::pi / 60);
  EXPECT_NEAR(s.column("dcpm.wMechanical").back(), 100.0 / psi_e, 1e-4 * 100.0 / psi_e);
  EXPECT_NEAR(s.column("dcpm.tauElectrical")[s.rows() / 2], psi_e * s.column("dcpm.ia")[s.rows() / 2], 1e-9);
  // trapezoidal energy: electrical in = kinetic + resistive heat (the inductor's energy is back to 0)
  double in = 0, heat = 0;
  const auto& t = s.time();
  const auto& i = s.column("dcpm.ia");
  for (std::size_t k = 1; k < s.rows(); ++k) {
    const double dt = t[k] - t[k - 1];
    in += 100.0 * (i[k] + i[k - 1]) / 2 * dt;
    heat += 0.05 * (i[k] * i[k] + i[k - 1] * i[k - 1]) / 2 * dt;
  }
  const double w = s.column("dcpm.wMechanical").back();
  const double kinetic = 0.5 * (0.15 + 0.15) * w * w + 0.5 * 1.5e-3 * i.back() * i.back();
  EXPECT_NEAR(in, kinetic + heat, 2e-3 * in);
}

}  // namespace
}  // namespace lever
