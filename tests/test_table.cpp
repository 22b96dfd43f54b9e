// Table1D: interpolation, derivatives, extrapolation, validation and CSV input, checked against
// hand-derived values, analytic properties and finite differences.
#include "core/table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/error.hpp"

namespace lever {
namespace {

// Expects `action` to throw E whose what() contains `needle`.
template <typename E, typename F>
void expect_error_containing(F action, const std::string& needle) {
  try {
    action();
    ADD_FAILURE() << "expected an exception mentioning \"" << needle << "\"";
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message: " << e.what();
  }
}

// Strictly increasing, non-uniformly spaced knots with random values.
Table1D random_smooth_table(unsigned seed, std::size_t points) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> gap(0.05, 2.0), value(-3.0, 3.0);
  std::vector<double> x{-1.0}, y{value(generator)};
  while (x.size() < points) {
    x.push_back(x.back() + gap(generator));
    y.push_back(value(generator));
  }
  return Table1D(x, y, Interpolation::Smooth);
}

// ---- Linear ----

TEST(Table1DLinear, InterpolatesHandValues) {
  const Table1D table({0.0, 1.0, 3.0}, {0.0, 2.0, -2.0});
  EXPECT_DOUBLE_EQ(table.value(0.0), 0.0);
  EXPECT_DOUBLE_EQ(table.value(0.25), 0.5);
  EXPECT_DOUBLE_EQ(table.value(1.0), 2.0);
  EXPECT_DOUBLE_EQ(table.value(2.0), 0.0);
  EXPECT_DOUBLE_EQ(table.value(2.5), -1.0);
  EXPECT_DOUBLE_EQ(table.value(3.0), -2.0);
}

TEST(Table1DLinear, DerivativesAreSegmentSlopesWithKnotsBelongingToTheRightSegment) {
  const Table1D table({0.0, 1.0, 3.0}, {0.0, 2.0, -2.0});
  EXPECT_DOUBLE_EQ(table.evaluate(0.5, 1), 2.0);
  EXPECT_DOUBLE_EQ(table.evaluate(0.0, 1), 2.0);
  EXPECT_DOUBLE_EQ(table.evaluate(1.0, 1), -2.0);  // knot: right segment
  EXPECT_DOUBLE_EQ(table.evaluate(3.0, 1), -2.0);  // last knot: last segment
  EXPECT_DOUBLE_EQ(table.evaluate(0.5, 2), 0.0);
  EXPECT_DOUBLE_EQ(table.evaluate(1.0, 2), 0.0);
}

TEST(Table1DLinear, HoldExtrapolationIsConstantWithZeroDerivatives) {
  const Table1D table({0.0, 1.0, 3.0}, {0.0, 2.0, -2.0}, Interpolation::Linear, Extrapolation::Hold);
  EXPECT_DOUBLE_EQ(table.value(-5.0), 0.0);
  EXPECT_DOUBLE_EQ(table.value(10.0), -2.0);
  EXPECT_DOUBLE_EQ(table.evaluate(-5.0, 1), 0.0);
  EXPECT_DOUBLE_EQ(table.evaluate(10.0, 1), 0.0);
  EXPECT_DOUBLE_EQ(table.evaluate(10.0, 2), 0.0);
}

TEST(Table1DLinear, LinearExtrapolationContinuesTheEndSegments) {
  const Table1D table({0.0, 1.0, 3.0}, {0.0, 2.0, -2.0}, Interpolation::Linear, Extrapolation::Linear);
  EXPECT_DOUBLE_EQ(table.value(-1.5), -3.0);   // slope 2 to the left
  EXPECT_DOUBLE_EQ(table.value(4.0), -4.0);    // slope -2 to the right
  EXPECT_DOUBLE_EQ(table.evaluate(-1.5, 1), 2.0);
  EXPECT_DOUBLE_EQ(table.evaluate(4.0, 1), -2.0);
  EXPECT_DOUBLE_EQ(table.evaluate(4.0, 2), 0.0);
}

TEST(Table1D, SinglePointIsConstant) {
  for (const auto extrapolation : {Extrapolation::Hold, Extrapolation::Linear}) {
    for (const auto interpolation : {Interpolation::Linear, Interpolation::Smooth}) {
      const Table1D table({2.0}, {7.5}, interpolation, extrapolation);
      for (const double x : {-10.0, 2.0, 10.0}) {
        EXPECT_DOUBLE_EQ(table.value(x), 7.5);
        EXPECT_DOUBLE_EQ(table.evaluate(x, 1), 0.0);
        EXPECT_DOUBLE_EQ(table.evaluate(x, 2), 0.0);
      }
    }
  }
}

// ---- Smooth ----

TEST(Table1DSmooth, ReproducesAStraightLine) {
  const std::vector<double> x{-2.0, -1.7, 0.0, 0.3, 2.9, 3.0, 8.0};
  std::vector<double> y;
  for (const double xi : x) y.push_back(3.0 * xi - 1.0);
  const Table1D table(x, y, Interpolation::Smooth);
  for (double xi = -2.0; xi <= 8.0; xi += 0.037) {
    EXPECT_NEAR(table.value(xi), 3.0 * xi - 1.0, 1e-12) << "x = " << xi;
    EXPECT_NEAR(table.evaluate(xi, 1), 3.0, 1e-12) << "x = " << xi;
    EXPECT_NEAR(table.evaluate(xi, 2), 0.0, 1e-9) << "x = " << xi;
  }
}

TEST(Table1DSmooth, TwoPointsAreLinear) {
  const Table1D table({1.0, 3.0}, {2.0, -2.0}, Interpolation::Smooth);
  for (const double x : {1.0, 1.3, 2.0, 2.9, 3.0}) {
    EXPECT_NEAR(table.value(x), 2.0 - 2.0 * (x - 1.0), 1e-14);
    EXPECT_NEAR(table.evaluate(x, 1), -2.0, 1e-14);
    EXPECT_NEAR(table.evaluate(x, 2), 0.0, 1e-14);
  }
}

TEST(Table1DSmooth, InterpolatesTheKnots) {
  const Table1D table = random_smooth_table(11, 25);
  for (std::size_t i = 0; i < table.xs().size(); ++i) {
    EXPECT_NEAR(table.value(table.xs()[i]), table.ys()[i], 1e-12) << "knot " << i;
  }
}

TEST(Table1DSmooth, ValueAndFirstDerivativeAreContinuousAtEachKnot) {
  const Table1D table = random_smooth_table(7, 30);
  const auto& x = table.xs();
  for (std::size_t i = 1; i + 1 < x.size(); ++i) {
    const double just_left = std::nextafter(x[i], -std::numeric_limits<double>::infinity());
    const double left_slope = table.evaluate(just_left, 1), right_slope = table.evaluate(x[i], 1);
    EXPECT_NEAR(left_slope, right_slope, 1e-9 * std::max(1.0, std::abs(right_slope))) << "knot " << i;
    EXPECT_NEAR(table.value(just_left), table.value(x[i]), 1e-12) << "knot " << i;
  }
}

TEST(Table1DSmooth, DerivativesMatchCentralFiniteDifferences) {
  const Table1D table = random_smooth_table(3, 20);
  const auto& x = table.xs();
  const double h = 1e-6;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    for (const double fraction : {0.2, 0.5, 0.8}) {
      const double at = x[i] + fraction * (x[i + 1] - x[i]);
      const double first_fd = (table.value(at + h) - table.value(at - h)) / (2.0 * h);
      const double second_fd = (table.evaluate(at + h, 1) - table.evaluate(at - h, 1)) / (2.0 * h);
      EXPECT_NEAR(table.evaluate(at, 1), first_fd, 1e-6 * std::max(1.0, std::abs(first_fd))) << "x = " << at;
      EXPECT_NEAR(table.evaluate(at, 2), second_fd, 1e-5 * std::max(1.0, std::abs(second_fd))) << "x = " << at;
    }
  }
}

// Knot slopes worked by hand from the documented rule (secants 1, 0, 1; end secants continued):
// node 1: weights 1.5 (on secant 1) and 1 (on secant 0) -> 0.6; node 2 by symmetry 0.6; ends 1.
TEST(Table1DSmooth, KnotSlopesFollowTheModifiedAkimaRule) {
  const Table1D table({0.0, 1.0, 2.0, 4.0}, {0.0, 1.0, 1.0, 3.0}, Interpolation::Smooth);
  EXPECT_NEAR(table.evaluate(0.0, 1), 1.0, 1e-14);
  EXPECT_NEAR(table.evaluate(1.0, 1), 0.6, 1e-14);
  EXPECT_NEAR(table.evaluate(2.0, 1), 0.6, 1e-14);
  EXPECT_NEAR(table.evaluate(4.0, 1), 1.0, 1e-14);
  // Hermite on [1, 2] at t = 1/4: 1 + 0.6 * (t (1-t)^2 + t^2 (t-1)) = 1 + 0.6 * 0.09375.
  EXPECT_NEAR(table.value(1.25), 1.05625, 1e-14);
}

TEST(Table1DSmooth, NoOvershootOnStepData) {
  const std::vector<std::vector<double>> steps{
      {0, 0, 0, 1, 1, 1}, {0, 0, 1, 1}, {0, 0, 0, 1}, {1, 0, 0, 0}, {2, 2, 2, -1, -1}, {0, 0, 1, 1, 2, 2}};
  for (const auto& y : steps) {
    std::vector<double> x;
    for (std::size_t i = 0; i < y.size(); ++i) x.push_back(static_cast<double>(i * i) + 0.3 * i);  // non-uniform
    const Table1D table(x, y, Interpolation::Smooth);
    const auto [low, high] = std::minmax_element(y.begin(), y.end());
    for (double at = x.front(); at <= x.back(); at += (x.back() - x.front()) / 997.0) {
      const double v = table.value(at);
      EXPECT_GE(v, *low - 1e-12) << "step data starting " << y[0] << ", x = " << at;
      EXPECT_LE(v, *high + 1e-12) << "step data starting " << y[0] << ", x = " << at;
    }
  }
}

TEST(Table1DSmooth, ExtrapolationUsesEndValuesOrEndSlopes) {
  // Same data as the hand-worked slopes: end slopes are 1 at both ends.
  const std::vector<double> x{0.0, 1.0, 2.0, 4.0}, y{0.0, 1.0, 1.0, 3.0};
  const Table1D hold(x, y, Interpolation::Smooth, Extrapolation::Hold);
  EXPECT_DOUBLE_EQ(hold.value(-2.0), 0.0);
  EXPECT_DOUBLE_EQ(hold.value(6.0), 3.0);
  EXPECT_DOUBLE_EQ(hold.evaluate(6.0, 1), 0.0);
  const Table1D linear(x, y, Interpolation::Smooth, Extrapolation::Linear);
  EXPECT_NEAR(linear.value(-2.0), -2.0, 1e-14);
  EXPECT_NEAR(linear.value(6.0), 5.0, 1e-14);
  EXPECT_NEAR(linear.evaluate(6.0, 1), 1.0, 1e-14);
  EXPECT_DOUBLE_EQ(linear.evaluate(6.0, 2), 0.0);
}

// ---- validation ----

TEST(Table1DValidation, RejectsBadPoints) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_error_containing<std::invalid_argument>([] { Table1D({}, {}); }, "no points");
  expect_error_containing<std::invalid_argument>([] { Table1D({0, 1, 2}, {0, 1}); }, "x has 3 values but y has 2");
  expect_error_containing<std::invalid_argument>([] { Table1D({0, 1, 1}, {0, 1, 2}); }, "x[2]");
  expect_error_containing<std::invalid_argument>([] { Table1D({0, 2, 1, 3}, {0, 1, 2, 3}); }, "x[2] = 1");
  expect_error_containing<std::invalid_argument>([&] { Table1D({0, nan}, {0, 1}); }, "x[1] is not finite");
  expect_error_containing<std::invalid_argument>([&] { Table1D({0, 1}, {inf, 1}); }, "y[0] is not finite");
}

TEST(Table1DValidation, RejectsUnsupportedDerivativeOrder) {
  const Table1D table({0.0, 1.0}, {0.0, 1.0});
  expect_error_containing<std::invalid_argument>([&] { table.evaluate(0.5, 3); }, "order 3");
  expect_error_containing<std::invalid_argument>([&] { table.evaluate(0.5, -1); }, "order -1");
}

// ---- CSV ----

class Table1DCsv : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    std::ofstream(path_) << text;
    return path_.string();
  }
  void TearDown() override { std::filesystem::remove(path_); }

 private:
  // Unique per test and process, so tests run in parallel do not share a file.
  std::filesystem::path path_ =
      std::filesystem::temp_directory_path() /
      ("lever_table_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
       std::to_string(::getpid()) + ".csv");
};

// Expects from_csv to throw an InputError at `line` of the file whose message contains `needle`.
void expect_csv_error(const std::string& path, const std::string& x_column, const std::string& y_column, int line,
                      const std::string& needle) {
  try {
    Table1D::from_csv(path, x_column, y_column);
    ADD_FAILURE() << "expected an InputError mentioning \"" << needle << "\"";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, path);
    EXPECT_EQ(e.where().line, line) << e.formatted();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.formatted();
  }
}

constexpr const char* drive_cycle =
    "# drive cycle\n"
    "\n"
    " time , \"speed\" ,grade\n"
    "0, 0, 0.5\n"
    "# pause\n"
    "1.5, -1e1, 0.75\n"
    "2.5, 3, 1\n"
    "4, , 2\r\n";

// A column may end before the file does (speed here); its table ends there.
TEST_F(Table1DCsv, ReadsNamedColumnsSkippingCommentsBlankLinesAndTrailingEmptyCells) {
  const Table1D table = Table1D::from_csv(write(drive_cycle), "time", "speed");
  EXPECT_EQ(table.xs(), (std::vector<double>{0.0, 1.5, 2.5}));
  EXPECT_EQ(table.ys(), (std::vector<double>{0.0, -10.0, 3.0}));
  EXPECT_DOUBLE_EQ(table.value(0.75), -5.0);
}

// An empty cell with values after it is a hole, not something to interpolate over (issue 24).
TEST_F(Table1DCsv, EmptyCellInsideAColumnNamesItsLine) {
  const std::string path = write("t,v\n0,1\n1,\n2,3\n");
  expect_csv_error(path, "t", "v", 3, "an empty cell, but values follow it on line 4");
}

TEST_F(Table1DCsv, ReadsColumnsByIndexAndKeepsTheRequestedKinds) {
  const Table1D table =
      Table1D::from_csv(write(drive_cycle), "0", "2", Interpolation::Smooth, Extrapolation::Linear);
  EXPECT_EQ(table.xs(), (std::vector<double>{0.0, 1.5, 2.5, 4.0}));
  EXPECT_EQ(table.ys(), (std::vector<double>{0.5, 0.75, 1.0, 2.0}));
  EXPECT_EQ(table.interpolation(), Interpolation::Smooth);
  EXPECT_EQ(table.extrapolation(), Extrapolation::Linear);
}

TEST_F(Table1DCsv, NonNumberCellNamesLineAndColumn) {
  const std::string path = write("t,v\n0,1\n# note\n1,abc\n2,3\n");
  expect_csv_error(path, "t", "v", 4, "column 'v': 'abc' is not a finite number");
}

TEST_F(Table1DCsv, MissingColumnListsTheAvailableOnes) {
  const std::string path = write("#c\nt,v\n0,1\n1,2\n");
  expect_csv_error(path, "t", "speed", 2, "'speed' not found");
  expect_csv_error(path, "t", "speed", 2, "'t', 'v'");
  expect_csv_error(path, "5", "v", 2, "'5' not found");
}

TEST_F(Table1DCsv, DecreasingXNamesTheLine) {
  const std::string path = write("t,v\n0,1\n2,2\n1,3\n");
  expect_csv_error(path, "t", "v", 4, "1 is not greater than 2 on line 3");
}

TEST_F(Table1DCsv, TooFewRowsIsAnError) {
  const std::string path = write("t,v\n0,1\n");
  expect_csv_error(path, "t", "v", 0, "at least 2 data rows");
}

TEST(Table1DCsvFile, MissingFileIsAnError) {
  expect_csv_error("/nonexistent/lever/table.csv", "t", "v", 0, "cannot open");
}

}  // namespace
}  // namespace lever
