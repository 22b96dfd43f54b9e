// Two-dimensional tables: bilinear interpolation and its partial derivatives, grid CSV input,
// table2() in equations (symbolic derivatives, compiled Jacobian) and a simulated netlist.
#include "core/table2d.hpp"

#include <gtest/gtest.h>

#include "tests/support/jacobian_check.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/expr.hpp"
#include "core/model.hpp"
#include "core/tape.hpp"
#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace lever {
namespace {

using test::ScratchDirectory;

// f = a + b*u1 + c*u2 + d*u1*u2: bilinear, so bilinear interpolation of its grid samples is f itself.
struct Bilinear {
  double a = 1.5, b = -2.0, c = 0.75, d = 0.3;
  double operator()(double u1, double u2) const { return a + b * u1 + c * u2 + d * u1 * u2; }
  double by_u1(double u2) const { return b + d * u2; }
  double by_u2(double u1) const { return c + d * u1; }
};

std::vector<std::vector<double>> sample(const Bilinear& f, const std::vector<double>& u1, const std::vector<double>& u2) {
  std::vector<std::vector<double>> z(u1.size(), std::vector<double>(u2.size()));
  for (std::size_t i = 0; i < u1.size(); ++i)
    for (std::size_t j = 0; j < u2.size(); ++j) z[i][j] = f(u1[i], u2[j]);
  return z;
}

const std::vector<double> kU1{0.0, 1.0, 2.5, 4.0};
const std::vector<double> kU2{-1.0, 0.5, 3.0};
constexpr int kValue = 0, kByU1 = Table2D::kByU1, kByU2 = Table2D::kByU2, kMixed = kByU1 | kByU2;

TEST(Table2DBilinear, ReproducesABilinearFunctionInsideTheGrid) {
  const Bilinear f;
  const Table2D table(kU1, kU2, sample(f, kU1, kU2), Extrapolation::Linear);
  for (double u1 : {0.0, 0.3, 1.0, 1.7, 2.5, 3.99, 4.0}) {
    for (double u2 : {-1.0, -0.2, 0.5, 2.0, 3.0}) {
      EXPECT_NEAR(table.value(u1, u2), f(u1, u2), 1e-12) << u1 << ", " << u2;
      EXPECT_NEAR(table.evaluate(u1, u2, kByU1), f.by_u1(u2), 1e-12) << u1 << ", " << u2;
      EXPECT_NEAR(table.evaluate(u1, u2, kByU2), f.by_u2(u1), 1e-12) << u1 << ", " << u2;
      EXPECT_NEAR(table.evaluate(u1, u2, kMixed), f.d, 1e-12) << u1 << ", " << u2;
    }
  }
}

TEST(Table2DBilinear, LinearExtrapolationContinuesTheEdgeCellsExactly) {
  const Bilinear f;
  const Table2D table(kU1, kU2, sample(f, kU1, kU2), Extrapolation::Linear);
  for (double u1 : {-3.0, -0.5, 2.0, 4.5, 9.0}) {
    for (double u2 : {-6.0, -1.5, 1.0, 3.2, 7.0}) {
      EXPECT_NEAR(table.value(u1, u2), f(u1, u2), 1e-11) << u1 << ", " << u2;
      EXPECT_NEAR(table.evaluate(u1, u2, kByU1), f.by_u1(u2), 1e-12) << u1 << ", " << u2;
      EXPECT_NEAR(table.evaluate(u1, u2, kByU2), f.by_u2(u1), 1e-12) << u1 << ", " << u2;
      EXPECT_NEAR(table.evaluate(u1, u2, kMixed), f.d, 1e-12) << u1 << ", " << u2;
    }
  }
}

TEST(Table2DBilinear, HandValuesOfANonBilinearGrid) {
  // z = u1*u2 on the corners of [0,2]x[0,1] except z(2,1) = 5: in the cell, z = s*t*5 with s = u1/2, t = u2.
  const Table2D table({0.0, 2.0}, {0.0, 1.0}, {{0.0, 0.0}, {0.0, 5.0}});
  EXPECT_DOUBLE_EQ(table.value(1.0, 0.5), 5.0 * 0.5 * 0.5);
  EXPECT_DOUBLE_EQ(table.evaluate(1.0, 0.5, kByU1), 5.0 * 0.5 / 2.0);  // 5*t*(ds/du1)
  EXPECT_DOUBLE_EQ(table.evaluate(1.0, 0.5, kByU2), 5.0 * 0.5);        // 5*s
  EXPECT_DOUBLE_EQ(table.evaluate(1.0, 0.5, kMixed), 5.0 / 2.0);
}

TEST(Table2DBilinear, ValueIsContinuousAcrossCellBoundaries) {
  // z = u1^2 + u2^2 sampled: not bilinear, so each cell differs, but the cells meet without a step.
  const std::vector<double> u1{0.0, 1.0, 3.0}, u2{0.0, 2.0, 3.0};
  std::vector<std::vector<double>> z(3, std::vector<double>(3));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) z[i][j] = u1[i] * u1[i] + u2[j] * u2[j];
  const Table2D table(u1, u2, z);
  const double eps = 1e-9;
  for (double v : {0.3, 2.5}) {
    EXPECT_NEAR(table.value(1.0 - eps, v), table.value(1.0 + eps, v), 1e-7);
    EXPECT_NEAR(table.value(v, 2.0 - eps), table.value(v, 2.0 + eps), 1e-7);
  }
  // A breakpoint itself takes the value of its grid node.
  EXPECT_DOUBLE_EQ(table.value(1.0, 2.0), 1.0 + 4.0);
  EXPECT_DOUBLE_EQ(table.value(3.0, 3.0), 9.0 + 9.0);
}

TEST(Table2DHold, ClampsEachInputAndZeroesItsDerivative) {
  const Bilinear f;
  const Table2D table(kU1, kU2, sample(f, kU1, kU2), Extrapolation::Hold);
  // u1 below range, u2 inside: value at u1 = 0, no slope along u1, slope along u2 of the clamped row.
  EXPECT_NEAR(table.value(-2.0, 1.0), f(0.0, 1.0), 1e-12);
  EXPECT_EQ(table.evaluate(-2.0, 1.0, kByU1), 0.0);
  EXPECT_NEAR(table.evaluate(-2.0, 1.0, kByU2), f.by_u2(0.0), 1e-12);
  EXPECT_EQ(table.evaluate(-2.0, 1.0, kMixed), 0.0);
  // u2 above range, u1 inside.
  EXPECT_NEAR(table.value(2.0, 10.0), f(2.0, 3.0), 1e-12);
  EXPECT_NEAR(table.evaluate(2.0, 10.0, kByU1), f.by_u1(3.0), 1e-12);
  EXPECT_EQ(table.evaluate(2.0, 10.0, kByU2), 0.0);
  // Both outside: the corner value, flat.
  EXPECT_NEAR(table.value(7.0, -5.0), f(4.0, -1.0), 1e-12);
  for (int partial : {kByU1, kByU2, kMixed}) EXPECT_EQ(table.evaluate(7.0, -5.0, partial), 0.0);
}

TEST(Table2D, SingleBreakpointIsConstantAlongThatInput) {
  const Table2D table({2.0}, {0.0, 1.0}, {{3.0, 5.0}}, Extrapolation::Linear);
  EXPECT_DOUBLE_EQ(table.value(-10.0, 0.25), 3.5);
  EXPECT_DOUBLE_EQ(table.value(10.0, 0.25), 3.5);
  EXPECT_EQ(table.evaluate(10.0, 0.25, kByU1), 0.0);
  EXPECT_DOUBLE_EQ(table.evaluate(10.0, 0.25, kByU2), 2.0);
}

TEST(Table2DValidation, RejectsBadGrids) {
  const auto error_of = [](auto make) -> std::string {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error_of([] { Table2D({0, 0}, {0, 1}, {{1, 2}, {3, 4}}); }).find("u1 must be strictly increasing"),
            std::string::npos);
  EXPECT_NE(error_of([] { Table2D({0, 1}, {1, 0}, {{1, 2}, {3, 4}}); }).find("u2 must be strictly increasing"),
            std::string::npos);
  EXPECT_NE(error_of([] { Table2D({0, 1}, {0, 1}, {{1, 2}}); }).find("z has 1 rows but u1 has 2"), std::string::npos);
  EXPECT_NE(error_of([] { Table2D({0, 1}, {0, 1}, {{1, 2}, {3}}); }).find("row 1 of z has 1 values"), std::string::npos);
  EXPECT_NE(error_of([] { Table2D({}, {0, 1}, {}); }).find("u1 has no breakpoints"), std::string::npos);
  EXPECT_NE(error_of([] { Table2D({0, 1}, {0, 1}, {{1, NAN}, {3, 4}}); }).find("z[0][1] is not finite"),
            std::string::npos);
  const Table2D table({0, 1}, {0, 1}, {{1, 2}, {3, 4}});
  EXPECT_NE(error_of([&] { table.evaluate(0.5, 0.5, 4); }).find("partial derivative 4"), std::string::npos);
}

// ---- grid CSV ----

class Table2DCsv : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    const std::string path = scratch_.file("map.csv");
    std::ofstream(path) << text;
    return path;
  }
  // The InputError of reading `text`, formatted as "file:line[:column]: message".
  std::string error_of(const std::string& text) {
    const std::string path = write(text);
    try {
      Table2D::from_grid_csv(path);
    } catch (const InputError& e) {
      return e.formatted();
    }
    return "no error";
  }
  std::string path() const { return scratch_.file("map.csv"); }
  ScratchDirectory scratch_;
};

TEST_F(Table2DCsv, ReadsTheGridWithCommentsAnywhere) {
  const Table2D table = Table2D::from_grid_csv(write(
      "# loss map, measured 2024 on rig 3\n"
      "w[rad/s]\\tau[N*m], -10, 0, 10\n"
      "# speeds in rad/s\n"
      "0, 5, 1, 5\n"
      "\n"
      "100, 25, 12, 26,\n"  // a trailing comma as spreadsheets write it
      "  # provenance note\n"
      "+200, 60, 40, 61\n"));
  EXPECT_EQ(table.u1s(), (std::vector<double>{0, 100, 200}));
  EXPECT_EQ(table.u2s(), (std::vector<double>{-10, 0, 10}));
  EXPECT_EQ(table.z(1, 2), 26.0);
  EXPECT_EQ(table.z(2, 0), 60.0);
  // Midway in the cell [100, 200] x [0, 10]: the mean of its four corners.
  EXPECT_DOUBLE_EQ(table.value(150.0, 5.0), (12.0 + 26.0 + 40.0 + 61.0) / 4.0);
}

TEST_F(Table2DCsv, RaggedRowNamesItsLine) {
  const std::string message = error_of("# c\nx, 1, 2\n0, 1, 2\n1, 3\n");
  EXPECT_NE(message.find(path() + ":4: row has 2 cells but the first row (line 2) has 3"), std::string::npos)
      << message;
}

TEST_F(Table2DCsv, NonNumericCellNamesLineAndColumn) {
  const std::string message = error_of("x, 1, 2\n0, 1, 2\n1, 3, abc\n");
  EXPECT_NE(message.find(path() + ":3:7: table value: 'abc' is not a finite number"), std::string::npos) << message;
  const std::string empty_cell = error_of("x, 1, 2\n0, , 2\n");
  EXPECT_NE(empty_cell.find(":2:3: table value: an empty cell is not a finite number"), std::string::npos)
      << empty_cell;
  const std::string header = error_of("x, 1, two\n0, 1, 2\n");
  EXPECT_NE(header.find(":1:7: u2 breakpoint: 'two' is not a finite number"), std::string::npos) << header;
}

TEST_F(Table2DCsv, NonIncreasingBreakpointsNameTheirLines) {
  const std::string columns = error_of("x, 1, 3, 3\n0, 1, 2, 3\n");
  EXPECT_NE(columns.find(path() + ":1:10: u2 breakpoints must be strictly increasing, but 3 is not greater than 3"),
            std::string::npos)
      << columns;
  const std::string rows = error_of("x, 1, 2\n5, 1, 2\n# gap\n4, 3, 4\n");
  EXPECT_NE(rows.find(path() + ":4:1: u1 breakpoints must be strictly increasing, but 4 is not greater than 5 on line 2"),
            std::string::npos)
      << rows;
}

TEST_F(Table2DCsv, MissingRowsAreErrors) {
  EXPECT_NE(error_of("# only a comment\n").find("has no rows"), std::string::npos);
  EXPECT_NE(error_of("x, 1, 2\n").find(":1: grid table has no data rows"), std::string::npos);
  EXPECT_NE(error_of("x\n0\n").find(":1: the first row of a grid table needs a corner cell"), std::string::npos);
}

TEST(Table2DCsvFile, MissingFileIsAnError) {
  try {
    Table2D::from_grid_csv("/nonexistent/lever/map.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "/nonexistent/lever/map.csv");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

// ---- table2 in expressions: the chain rule through both inputs ----

TEST(Table2DExpr, SymbolicDerivativesMatchTheChainRule) {
  const Bilinear f;
  const Table2D table(kU1, kU2, sample(f, kU1, kU2), Extrapolation::Linear);
  ExprPool pool;
  const VarId x = 0, y = 1;
  const ExprId vx = pool.variable(x), vy = pool.variable(y);
  // g(x, y) = f(x^2, sin y), so that both inputs carry an inner derivative.
  const ExprId g = pool.table2(0, 0, pool.mul(vx, vx), pool.call(Fn::Sin, vy));
  const Table2Eval tables2 = [&](std::uint32_t, int partial, double u1, double u2) {
    return table.evaluate(u1, u2, partial);
  };
  const auto at = [&](ExprId e, double xv, double yv) {
    return pool.evaluate(e, [&](VarId v) { return v == x ? xv : yv; }, 0.0, {}, tables2);
  };
  const ExprId dx = pool.derivative(g, x), dy = pool.derivative(g, y);
  const ExprId dxx = pool.derivative(dx, x), dxy = pool.derivative(dx, y), dyx = pool.derivative(dy, x);
  for (const auto& [xv, yv] : {std::pair{0.7, 0.4}, std::pair{1.3, -0.9}, std::pair{2.4, 2.0}}) {
    const double s = std::sin(yv), c = std::cos(yv);
    EXPECT_NEAR(at(g, xv, yv), f(xv * xv, s), 1e-12);
    EXPECT_NEAR(at(dx, xv, yv), f.by_u1(s) * 2 * xv, 1e-12);
    EXPECT_NEAR(at(dy, xv, yv), f.by_u2(xv * xv) * c, 1e-12);
    // d2/dx2 of a + b x^2 + c s + d x^2 s: 2(b + d s); the mixed partial both ways: 2 x d cos y.
    EXPECT_NEAR(at(dxx, xv, yv), 2 * f.by_u1(s), 1e-12);
    EXPECT_NEAR(at(dxy, xv, yv), 2 * xv * f.d * c, 1e-12);
    EXPECT_NEAR(at(dyx, xv, yv), 2 * xv * f.d * c, 1e-12);
  }
  // The tape evaluates the same expressions with the table given to it.
  const Tape tape(pool, {x, y}, {g, dx, dxy}, {}, {&table});
  const double in[2] = {0.7, 0.4};
  double out[3];
  tape.evaluate(0.0, in, out);
  EXPECT_NEAR(out[0], f(0.49, std::sin(0.4)), 1e-12);
  EXPECT_NEAR(out[1], f.by_u1(std::sin(0.4)) * 1.4, 1e-12);
  EXPECT_NEAR(out[2], 1.4 * f.d * std::cos(0.4), 1e-12);
  EXPECT_THROW(Tape(pool, {x, y}, {g}), std::invalid_argument);  // no 2-D table given
  EXPECT_NE(pool.to_string(dx, {}, {}, [](std::uint32_t) { return "map"; }).find("table2_du1(map, "),
            std::string::npos);
}

// ---- netlists ----

// A component library and grid file in a scratch directory; netlists are written next to them.
class Table2DNetlist : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(scratch_.file("parts.toml")) << R"toml(
[MapFollower]
doc = "y follows a measured map (grid CSV, hold) of two signals of time; x integrates a bilinear table"
parameters = { map = { default = "soc_temp.csv", type = "string" } }
variables = { soc = {}, temp = {}, y = {}, s = {}, T = {}, q = {}, x = { start = 0.0, fixed = true } }
tables = { measured = { file = "${map}", format = "grid" }, plane = { u1 = [0, 1], u2 = [0, 2], z = [[1.0, 0.0], [3.0, 3.6]], extrapolation = "linear" } }
equations = [
  "soc = 0.1 + 0.2*time",
  "temp = 285 + 30*sin(time)",
  "y = table2(measured, soc, temp)",
  "s = 0.2 + 0.5*time",
  "T = 1 - 0.4*time",
  "q = table2(plane, s, T)",
  "der(x) = q",
]

[Coupled]
doc = "two states coupled through a 2-D table of both, so that the Jacobian has table2 partials"
variables = { a = { start = 0.3, fixed = true }, b = { start = 0.6, fixed = true }, y = {} }
tables = { m = { u1 = [-1.3, 0.1, 0.55, 1.7], u2 = [-1.1, -0.23, 1.4], z = [[0.5, -1, 2], [1, 0.3, -0.7], [2.2, 1.1, 0.4], [-0.6, 0.9, 1.8]], extrapolation = "linear" } }
equations = ["der(a) = y - a*b", "der(b) = -table2(m, b*a, a - b)", "y = table2(m, a, b)^2"]

[WrongKind]
tables = { flat = { x = [0, 1], y = [0, 1] }, grid = { u1 = [0, 1], u2 = [0, 1], z = [[0, 1], [1, 2]] } }
variables = { y = {} }
equations = ["y = table2(flat, time, time)"]

[WrongKindOther]
tables = { grid = { u1 = [0, 1], u2 = [0, 1], z = [[0, 1], [1, 2]] } }
variables = { y = {} }
equations = ["y = table1(grid, time)"]
)toml";
    // A battery-like map over SOC (rows) and temperature (columns), deliberately not bilinear.
    std::ofstream(scratch_.file("soc_temp.csv")) << "# open-circuit voltage, made-up data for the test\n"
                                                    "soc\\T[K], 260, 280, 300, 320\n"
                                                    "0.0, 3.00, 3.10, 3.15, 3.16\n"
                                                    "0.25, 3.40, 3.55, 3.60, 3.62\n"
                                                    "# mid-range\n"
                                                    "0.5, 3.60, 3.70, 3.78, 3.80\n"
                                                    "1.0, 4.00, 4.10, 4.18, 4.20\n";
  }

  std::string netlist(const std::string& type, double stop_time) {
    const std::string path = scratch_.file(type + ".toml");
    std::ofstream(path) << "[model]\nname = \"" << type << "\"\nlibrary = [\"parts.toml\"]\n"
                        << "[settings]\nstop_time = " << stop_time << "\ninterval = 0.05\nrtol = 1e-9\n"
                        << "[components.part]\ntype = \"" << type << "\"\n";
    return path;
  }

  ScratchDirectory scratch_;
};

// An independent bilinear lookup over the same grid: clamp, find the cell by scanning, weight the corners.
double reference_hold_bilinear(double u1, double u2) {
  const std::vector<double> rows{0.0, 0.25, 0.5, 1.0}, cols{260, 280, 300, 320};
  const double z[4][4] = {{3.00, 3.10, 3.15, 3.16}, {3.40, 3.55, 3.60, 3.62}, {3.60, 3.70, 3.78, 3.80},
                          {4.00, 4.10, 4.18, 4.20}};
  u1 = std::clamp(u1, rows.front(), rows.back());
  u2 = std::clamp(u2, cols.front(), cols.back());
  std::size_t i = 0, j = 0;
  while (i + 2 < rows.size() && u1 >= rows[i + 1]) ++i;
  while (j + 2 < cols.size() && u2 >= cols[j + 1]) ++j;
  const double s = (u1 - rows[i]) / (rows[i + 1] - rows[i]), t = (u2 - cols[j]) / (cols[j + 1] - cols[j]);
  return (1 - s) * (1 - t) * z[i][j] + s * (1 - t) * z[i + 1][j] + (1 - s) * t * z[i][j + 1] + s * t * z[i + 1][j + 1];
}

TEST_F(Table2DNetlist, VariableFollowsTheBilinearValueOfTwoTimeSignals) {
  // soc runs 0.1 -> 1.1 and temp 255 -> 315 over 5 s: cells inside and held edges on both inputs.
  const auto sim = test::to_signal_table(test::simulate_netlist(netlist("MapFollower", 5.0)));
  const auto& time = sim.time();
  ASSERT_GT(time.size(), 90u);
  int held = 0;
  for (std::size_t k = 0; k < time.size(); ++k) {
    const double t = time[k];
    const double soc = 0.1 + 0.2 * t, temp = 285 + 30 * std::sin(t);
    held += soc > 1.0 || temp < 260.0;
    EXPECT_NEAR(sim.column("part.y")[k], reference_hold_bilinear(soc, temp), 1e-9) << "t = " << t;
  }
  EXPECT_GT(held, 5) << "the run should reach the held edges";
}

TEST_F(Table2DNetlist, IntegralOfABilinearTableMatchesItsClosedForm) {
  // plane holds f = 1 + 2 s - 0.5 T + 0.8 s T at its corners, so with linear extrapolation
  // table2(plane, s, T) = f everywhere; s = 0.2 + 0.5 t and T = 1 - 0.4 t leave the grid after t = 1.6.
  // x = integral of (a + b s + c T + d s T) dt with s, T linear in t: a polynomial in t.
  const double a = 1, b = 2, c = -0.5, d = 0.8, s0 = 0.2, s1 = 0.5, T0 = 1, T1 = -0.4;
  const auto x_exact = [&](double t) {
    return a * t + b * (s0 * t + s1 * t * t / 2) + c * (T0 * t + T1 * t * t / 2) +
           d * (s0 * T0 * t + (s0 * T1 + s1 * T0) * t * t / 2 + s1 * T1 * t * t * t / 3);
  };
  const auto sim = test::to_signal_table(test::simulate_netlist(netlist("MapFollower", 5.0)));
  for (double t : {0.5, 1.6, 3.0, 5.0})
    EXPECT_NEAR(test::interpolate(sim.time(), sim.column("part.x"), t), x_exact(t), 1e-6 * (1 + std::abs(x_exact(t))))
        << "t = " << t;
}

TEST_F(Table2DNetlist, CompiledJacobianMatchesFiniteDifferences) {
  auto model = load_model(netlist("Coupled", 1.0));
  const DaeContext dae(*model->dae);
  const std::size_t n = dae.size();
  ASSERT_GE(dae.states(), 2u);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);  // inside and beyond the grid
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<double> y(n), yp(n);
    for (auto& v : y) v = uniform(rng);
    for (auto& v : yp) v = uniform(rng);
    // h = 1e-7: far below the distance to a breakpoint at these random points.
    test::expect_jacobian_matches_differences(dae, 0.3, y, yp, 40.0, 1e-7, "trial " + std::to_string(trial));
  }
}

TEST_F(Table2DNetlist, ReadingATableWithTheWrongFunctionNamesTheEquation) {
  const auto message_of = [&](const std::string& type) -> std::string {
    try {
      load_model(netlist(type, 1.0));
    } catch (const InputError& e) {
      return e.formatted();
    }
    return "no error";
  };
  const std::string two_for_one = message_of("WrongKind");
  EXPECT_NE(two_for_one.find(scratch_.file("parts.toml") + ":"), std::string::npos) << two_for_one;
  EXPECT_NE(two_for_one.find("table 'flat' is one-dimensional: read it with table1(flat, x)"), std::string::npos)
      << two_for_one;
  const std::string one_for_two = message_of("WrongKindOther");
  EXPECT_NE(one_for_two.find("table 'grid' is two-dimensional: read it with table2(grid, u1, u2)"), std::string::npos)
      << one_for_two;
  // The CLI reports it as bad input: exit code 2.
  const auto run = test::run_lever({"check", netlist("WrongKindOther", 1.0)});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("two-dimensional"), std::string::npos) << run.err;
}

TEST_F(Table2DNetlist, BadDeclarationsAreLocated) {
  const auto error_for = [&](const std::string& tables) -> std::string {
    const std::string lib = scratch_.file("bad.toml");
    std::ofstream(lib) << "[Bad]\nvariables = { y = {} }\ntables = { " << tables << " }\n"
                       << "equations = [\"y = table2(m, time, time)\"]\n";
    const std::string net = scratch_.file("bad_net.toml");
    std::ofstream(net) << "[model]\nlibrary = [\"bad.toml\"]\n[components.b]\ntype = \"Bad\"\n";
    try {
      load_model(net);
    } catch (const InputError& e) {
      return e.formatted();
    }
    return "no error";
  };
  const std::string lib = scratch_.file("bad.toml");
  EXPECT_NE(error_for("m = { u1 = [0, 1], u2 = [0, 1], z = [[0, 1], [2]] }").find(lib + ":3:"), std::string::npos);
  EXPECT_NE(error_for("m = { u1 = [0, 1], u2 = [0, 1], z = [[0, 1], [2]] }").find("has 1 values but u2 has 2"),
            std::string::npos);
  EXPECT_NE(error_for("m = { u1 = [0, 1], u2 = [0, 1] }").find("'z' is missing"), std::string::npos);
  EXPECT_NE(error_for("m = { file = \"soc_temp.csv\", format = \"table\" }").find("must be \"grid\""),
            std::string::npos);
  EXPECT_NE(error_for("m = { u1 = [1, 0], u2 = [0, 1], z = [[0, 1], [2, 3]] }").find("u1 must be strictly increasing"),
            std::string::npos);
  EXPECT_NE(error_for("m = { file = \"missing.csv\", format = \"grid\" }").find("missing.csv: cannot open"),
            std::string::npos);
  EXPECT_NE(error_for("m = { u1 = [0, 1], u2 = [0, 1], z = [[0, 1], [2, 3]], x = [1] }").find("unknown key 'x'"),
            std::string::npos);
}

}  // namespace
}  // namespace lever
