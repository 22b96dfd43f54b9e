// One-dimensional interpolation tables (component characteristics, drive cycles).
#pragma once
#include <string>
#include <vector>

namespace lever {

enum class Interpolation {
  Linear,  // piecewise linear
  Smooth,  // piecewise cubic with a continuous first derivative (Akima-type, no overshoot ringing)
};

enum class Extrapolation {
  Hold,    // constant beyond the ends (derivative 0 there)
  Linear,  // continue the end slope
};

class Table1D {
 public:
  // x strictly increasing, same length as y, at least 2 points (1 point: a constant).
  // Throws std::invalid_argument with a clear message otherwise.
  Table1D(std::vector<double> x, std::vector<double> y, Interpolation interpolation = Interpolation::Linear,
          Extrapolation extrapolation = Extrapolation::Hold);

  double value(double x) const { return evaluate(x, 0); }
  // order 0: value, 1: dy/dx, 2: d2y/dx2 (0 for linear pieces).
  double evaluate(double x, int order) const;

  const std::vector<double>& xs() const { return x_; }
  const std::vector<double>& ys() const { return y_; }
  Interpolation interpolation() const { return interpolation_; }
  Extrapolation extrapolation() const { return extrapolation_; }

  // Reads two columns of a CSV file (header row with column names; ',' separated; '#' comment lines).
  // Columns are named, or given by 0-based index as a decimal string.
  // Throws lever::InputError naming the file and line on bad input.
  static Table1D from_csv(const std::string& path, const std::string& x_column, const std::string& y_column,
                          Interpolation interpolation = Interpolation::Linear,
                          Extrapolation extrapolation = Extrapolation::Hold);

 private:
  std::size_t segment(double x) const;  // index i with x_[i] <= x < x_[i+1], clamped
  std::vector<double> x_, y_;
  std::vector<double> slope_;  // Smooth: node derivatives (Hermite form)
  Interpolation interpolation_;
  Extrapolation extrapolation_;
};

}  // namespace lever
