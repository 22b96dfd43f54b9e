#include "diagnose/box_least_squares.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace lever::diagnose {
namespace {

// Minimises x'Gx + 2g'x over the box by an active-set method (bounded-variable least squares on
// the normal equations): solve on the free variables, step back to the first bound a solution
// crosses, and free a bound variable whose gradient points inside. Exact in finitely many steps;
// collinear columns (mass and capacity both move the SOC slope) are no obstacle, unlike descent.
Eigen::VectorXd solve_box(const Eigen::MatrixXd& G, const Eigen::VectorXd& g, const std::vector<double>& lo,
                          const std::vector<double>& hi) {
  const int k = static_cast<int>(g.size());
  Eigen::VectorXd x(k);
  std::vector<bool> bound(k, false);
  for (int j = 0; j < k; ++j) {
    x[j] = std::clamp(0.0, lo[j], hi[j]);
    bound[j] = lo[j] >= hi[j];  // a fixed variable never moves
  }
  const double ridge = 1e-12 * std::max(G.diagonal().maxCoeff(), 1e-300);
  for (int iteration = 0; iteration < 20 * k + 20; ++iteration) {
    std::vector<int> free;
    for (int j = 0; j < k; ++j)
      if (!bound[j]) free.push_back(j);
    Eigen::VectorXd z = x;
    if (!free.empty()) {
      const int m = static_cast<int>(free.size());
      Eigen::MatrixXd A(m, m);
      Eigen::VectorXd b(m);
      for (int a = 0; a < m; ++a) {
        b[a] = -g[free[a]];
        for (int j = 0; j < k; ++j)
          if (bound[j]) b[a] -= G(free[a], j) * x[j];
        for (int c = 0; c < m; ++c) A(a, c) = G(free[a], free[c]);
        A(a, a) += ridge;
      }
      const Eigen::VectorXd s = A.ldlt().solve(b);
      for (int a = 0; a < m; ++a) z[free[a]] = s[a];
    }
    // step towards z until the first bound
    double alpha = 1.0;
    int hits = -1;
    for (int j : free) {
      const double d = z[j] - x[j];
      if (z[j] > hi[j] && d > 0 && (hi[j] - x[j]) / d < alpha) alpha = (hi[j] - x[j]) / d, hits = j;
      if (z[j] < lo[j] && d < 0 && (lo[j] - x[j]) / d < alpha) alpha = (lo[j] - x[j]) / d, hits = j;
    }
    for (int j : free) x[j] += alpha * (z[j] - x[j]);
    if (hits >= 0) {
      x[hits] = z[hits] > hi[hits] ? hi[hits] : lo[hits];
      bound[hits] = true;
      continue;
    }
    // optimal on the free set: release the bound variable whose gradient points inside most
    const Eigen::VectorXd descent = -(G * x + g);
    int release = -1;
    double most = 0.0;
    for (int j = 0; j < k; ++j) {
      if (!bound[j] || lo[j] >= hi[j]) continue;
      const double inside = (x[j] <= lo[j] ? descent[j] : -descent[j]) / std::sqrt(std::max(G(j, j), 1e-300));
      if (inside > most * (1 + 1e-12) && inside > 1e-12 * std::sqrt(std::abs(g.squaredNorm()) + 1e-300))
        most = inside, release = j;
    }
    if (release < 0) break;
    bound[release] = false;
  }
  return x;
}

}  // namespace

BoxSolution box_least_squares(const std::vector<double>& r, const std::vector<const std::vector<double>*>& columns,
                              const std::vector<double>& lo, const std::vector<double>& hi) {
  const int k = static_cast<int>(columns.size());
  const std::size_t n = r.size();
  Eigen::MatrixXd G(k, k);
  Eigen::VectorXd g(k);
  for (int a = 0; a < k; ++a) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += (*columns[a])[i] * r[i];
    g[a] = s;
    for (int b = a; b < k; ++b) {
      double t = 0.0;
      for (std::size_t i = 0; i < n; ++i) t += (*columns[a])[i] * (*columns[b])[i];
      G(a, b) = G(b, a) = t;
    }
  }
  double rr = 0.0;
  for (double v : r) rr += v * v;
  const Eigen::VectorXd x = k > 0 ? solve_box(G, g, lo, hi) : Eigen::VectorXd();
  BoxSolution out;
  out.x.assign(x.data(), x.data() + k);
  out.cost = k > 0 ? std::max(0.0, rr + 2.0 * g.dot(x) + x.dot(G * x)) : rr;
  return out;
}

std::vector<double> apply_step(const std::vector<double>& r, const std::vector<const std::vector<double>*>& columns,
                               const std::vector<double>& x) {
  std::vector<double> out = r;
  for (std::size_t a = 0; a < columns.size(); ++a)
    for (std::size_t i = 0; i < out.size(); ++i) out[i] += (*columns[a])[i] * x[a];
  return out;
}

}  // namespace lever::diagnose
