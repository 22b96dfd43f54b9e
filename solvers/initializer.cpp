#include "solvers/initializer.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>

#include "core/graph.hpp"

namespace lever {
namespace {

constexpr int kMaxNewton = 50;
constexpr double kTolerance = 1e-10;

// Columns of the initialization system: 0..n-1 are y'[i] for states (i < n_states) and y[i] for
// algebraics; n + i is the value y[i] of state i (only unknown when released).
class InitSystem {
 public:
  // at_event: the states are known (they are continuous across an event); only the algebraic
  // unknowns and the derivatives are solved for, and start-time conditions do not apply.
  InitSystem(const DaeContext& dae, const FlatSystem& sys, const DaeLayout& layout, double t0, bool at_event)
      : dae_(dae), sys_(sys), layout_(layout), t0_(t0), n_(dae.size()), ns_(dae.states()),
        m_(at_event ? 0 : dae.constraint_count()) {}

  InitialValues solve() {
    InitialValues out;
    out.y.resize(n_);
    out.yp.assign(ns_, 0.0);
    for (std::size_t i = 0; i < n_; ++i) out.y[i] = dae_.start(layout_.y_vars[i]);
    return solve_from(std::move(out));
  }

  InitialValues solve_from(InitialValues out) {
    if (unknown_cols_.empty()) choose_unknowns();  // structural: the same at every event
    for (int c : unknown_cols_)
      if (c >= static_cast<int>(n_)) out.released.push_back(layout_.y_vars[c - n_]);
    out.newton_iterations = newton(out.y, out.yp);
    return out;
  }

  void set_time(double t) { t0_ = t; }

 private:
  int column(const CompiledDae::Entry& e) const {
    if (e.wrt_yp) return e.col;
    return e.col < static_cast<int>(ns_) ? static_cast<int>(n_) + e.col : e.col;
  }

  static std::string describe(const EquationInfo& e) {
    std::string out = e.component + ": " + e.text;
    if (!e.where.file.empty()) out += " (" + e.where.file + ":" + std::to_string(e.where.line) + ")";
    return out;
  }

  std::string equation_name(int row) const {
    if (row < static_cast<int>(n_)) {
      const int eq = layout_.residual_equation[row];
      if (eq < 0) return "der(" + sys_.variables[layout_.y_vars[row]].name + ")";
      return describe(layout_.equations[eq]);
    }
    const std::size_t k = row - n_;
    const int eq = layout_.constraint_equation[k];
    if (eq >= 0) return describe(layout_.equations[eq]);
    std::size_t fixed_index = 0;
    for (std::size_t j = 0; j < k; ++j) fixed_index += layout_.constraint_equation[j] < 0 ? 1 : 0;
    const FlatVariable& v = sys_.variables[layout_.fixed_algebraic[fixed_index]];
    return "fixed start " + v.name + " = " + std::to_string(dae_.start(layout_.fixed_algebraic[fixed_index]));
  }

  void choose_unknowns() {
    BipartiteGraph g;
    g.cols = static_cast<int>(n_ + ns_);
    g.row_cols.resize(n_ + m_);
    for (const auto& e : dae_.residual_jacobian_entries()) g.row_cols[e.row].push_back(column(e));
    if (m_)
      for (const auto& e : dae_.constraint_jacobian_entries()) g.row_cols[n_ + e.row].push_back(column(e));
    for (auto& cols : g.row_cols) {
      std::sort(cols.begin(), cols.end());
      cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
    }
    Matching m;
    m.resize(g.rows(), g.cols);
    const int n = static_cast<int>(n_);
    for (int r = 0; r < n; ++r)
      if (!augment(g, m, r, [&](int c) { return c < n; }, nullptr, nullptr))
        throw SolverError("initialization: the equation '" + equation_name(r) +
                          "' cannot be solved for any derivative or algebraic unknown (index above 1?)");
    const auto movable = [&](int c, bool written_too) {
      if (c < n) return true;
      const FlatVariable& v = sys_.variables[layout_.y_vars[c - n]];
      return !v.fixed && (written_too || !v.start_given);
    };
    for (int r = n; r < g.rows(); ++r) {
      if (augment(g, m, r, [&](int c) { return movable(c, false); }, nullptr, nullptr)) continue;
      std::vector<int> rows, cols;
      if (augment(g, m, r, [&](int c) { return movable(c, true); }, &rows, &cols)) continue;
      std::string fixed;
      for (int c : g.row_cols[r])
        if (c >= n) fixed += (fixed.empty() ? "" : ", ") + sys_.variables[layout_.y_vars[c - n]].name;
      throw InputError("over-determined initial conditions: '" + equation_name(r) +
                       "' must hold at the start, but the fixed start values of " +
                       (fixed.empty() ? std::string("the other variables") : fixed) +
                       " leave nothing free to satisfy it (remove a fixed = true)");
    }
    for (int r = 0; r < g.rows(); ++r) unknown_cols_.push_back(m.col_of_row(r));
    col_position_.assign(n_ + ns_, -1);
    for (std::size_t k = 0; k < unknown_cols_.size(); ++k) col_position_[unknown_cols_[k]] = static_cast<int>(k);
  }

  double& value(int col, std::vector<double>& y, std::vector<double>& yp) const {
    if (col >= static_cast<int>(n_)) return y[col - n_];
    return col < static_cast<int>(ns_) ? yp[col] : y[col];
  }

  void evaluate(const std::vector<double>& y, const std::vector<double>& yp, Eigen::VectorXd& f) const {
    f.resize(n_ + m_);
    dae_.residual(t0_, y.data(), yp.data(), f.data());
    if (m_) dae_.constraints(t0_, y.data(), yp.data(), f.data() + n_);
  }

  int newton(std::vector<double>& y, std::vector<double>& yp) {
    const std::size_t size = n_ + m_;
    if (size == 0) return 0;
    Eigen::VectorXd f, f_trial;
    evaluate(y, yp, f);
    std::vector<double> res_values(dae_.residual_jacobian_entries().size());
    std::vector<double> con_values(dae_.constraint_jacobian_entries().size());
    for (int iteration = 0; iteration < kMaxNewton; ++iteration) {
      if (converged(f)) return iteration;
      std::vector<Eigen::Triplet<double>> triplets;
      dae_.residual_jacobian(t0_, y.data(), yp.data(), res_values.data());
      dae_.constraint_jacobian(t0_, y.data(), yp.data(), con_values.data());
      add_entries(dae_.residual_jacobian_entries(), res_values, 0, triplets);
      if (m_) add_entries(dae_.constraint_jacobian_entries(), con_values, static_cast<int>(n_), triplets);
      Eigen::SparseMatrix<double> jac(size, size);
      jac.setFromTriplets(triplets.begin(), triplets.end());
      // The pattern is structural (every entry is written, zero or not): order it once.
      if (!pattern_analysed_) {
        lu_.analyzePattern(jac);
        pattern_analysed_ = true;
      }
      lu_.factorize(jac);
      if (lu_.info() != Eigen::Success) throw_singular(jac);
      const Eigen::VectorXd step = lu_.solve(-f);
      if (negligible(step, y, yp)) return iteration + 1;
      // Damped: halve the step until the residual norm decreases.
      double lambda = 1.0;
      const std::vector<double> y0 = y, yp0 = yp;
      for (int halving = 0; halving < 20; ++halving, lambda *= 0.5) {
        y = y0;
        yp = yp0;
        for (std::size_t k = 0; k < size; ++k) value(unknown_cols_[k], y, yp) += lambda * step[k];
        evaluate(y, yp, f_trial);
        if (f_trial.lpNorm<Eigen::Infinity>() < f.lpNorm<Eigen::Infinity>() || halving == 19) break;
      }
      f = f_trial;
    }
    if (converged(f)) return kMaxNewton;
    Eigen::Index worst = 0;
    f.cwiseAbs().maxCoeff(&worst);
    throw SolverError("initialization did not converge: the largest residual is " + std::to_string(f[worst]) +
                      " in '" + equation_name(static_cast<int>(worst)) + "'");
  }

  // A singular initial Jacobian with a structurally regular system means some equations are
  // linearly dependent (one repeated, or contradicting another): a modeling error, named here.
  [[noreturn]] void throw_singular(const Eigen::SparseMatrix<double>& jac) const {
    constexpr Eigen::Index kLargestDense = 3000;
    std::string names;
    if (jac.rows() <= kLargestDense) {
      const Eigen::MatrixXd transposed = Eigen::MatrixXd(jac).transpose();
      Eigen::FullPivLU<Eigen::MatrixXd> lu(transposed);
      lu.setThreshold(1e-10);
      const Eigen::MatrixXd left_null = lu.kernel();
      int listed = 0;
      for (Eigen::Index r = 0; r < left_null.rows() && listed < 8; ++r)
        if (left_null.cols() > 0 && left_null.row(r).cwiseAbs().maxCoeff() > 1e-8) {
          names += "\n    " + equation_name(static_cast<int>(r));
          ++listed;
        }
    }
    throw InputError("the equations are linearly dependent at t = " + std::to_string(t0_) +
                     " (an equation repeated, or two that contradict each other):" +
                     (names.empty() ? std::string(" the system is numerically singular") : names));
  }

  // A Newton step below round-off of the unknowns: converged even if residual scales are large.
  bool negligible(const Eigen::VectorXd& step, std::vector<double>& y, std::vector<double>& yp) const {
    for (Eigen::Index k = 0; k < step.size(); ++k)
      if (std::abs(step[k]) > 1e-14 * (1.0 + std::abs(value(unknown_cols_[k], y, yp)))) return false;
    return true;
  }

  static bool converged(const Eigen::VectorXd& f) {
    return f.lpNorm<Eigen::Infinity>() <= kTolerance;
  }

  void add_entries(const std::vector<CompiledDae::Entry>& entries, const std::vector<double>& values, int row_offset,
                   std::vector<Eigen::Triplet<double>>& triplets) const {
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const int pos = col_position_[column(entries[k])];
      if (pos >= 0) triplets.emplace_back(row_offset + entries[k].row, pos, values[k]);
    }
  }

  const DaeContext& dae_;
  const FlatSystem& sys_;
  const DaeLayout& layout_;
  double t0_;
  std::size_t n_, ns_, m_;
  std::vector<int> unknown_cols_;  // per row of the init system: the column it determines
  std::vector<int> col_position_;  // column -> position in the unknown vector, -1 if held
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu_;
  bool pattern_analysed_ = false;
};

}  // namespace

InitialValues initialize(const DaeContext& dae, const FlatSystem& sys, const DaeLayout& layout, double t0) {
  return InitSystem(dae, sys, layout, t0, false).solve();
}

struct EventReinitializer::Impl {
  Impl(const DaeContext& dae, const FlatSystem& sys, const DaeLayout& layout) : system(dae, sys, layout, 0.0, true) {}
  InitSystem system;
};

EventReinitializer::EventReinitializer(const DaeContext& dae, const FlatSystem& sys, const DaeLayout& layout)
    : impl_(std::make_unique<Impl>(dae, sys, layout)), states_(dae.states()) {}

EventReinitializer::~EventReinitializer() = default;

void EventReinitializer::operator()(double t, std::vector<double>& y, std::vector<double>& yp) {
  InitialValues guess;
  guess.y = y;
  guess.yp.assign(yp.begin(), yp.begin() + static_cast<std::ptrdiff_t>(states_));
  impl_->system.set_time(t);
  InitialValues out = impl_->system.solve_from(std::move(guess));
  y = std::move(out.y);
  std::copy(out.yp.begin(), out.yp.end(), yp.begin());
}

}  // namespace lever
