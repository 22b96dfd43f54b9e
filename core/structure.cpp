#include "core/structure.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "core/alias.hpp"
#include "core/graph.hpp"
#include "core/name_list.hpp"
#include "core/parameter_structure.hpp"

namespace lever {
namespace {

constexpr int kMaxDifferentiations = 8;

class Analyzer {
 public:
  explicit Analyzer(FlatSystem& sys) : sys_(sys), pool_(sys.pool) {}

  DaeLayout run() {
    layout_.components = sys_.components.size();
    // Parameters are inputs, not variables of the flattened model.
    layout_.flat_variables = static_cast<std::size_t>(std::count_if(
        sys_.variables.begin(), sys_.variables.end(), [](const FlatVariable& v) { return v.parameter < 0; }));
    layout_.flat_equations = sys_.equations.size();
    alias_ = eliminate_aliases(sys_);
    layout_.aliases_removed = alias_.removed;
    build_graph();
    check_balance();
    split_discrete();
    reduce_index();
    select_dummy_derivatives();
    order_and_solve();
    solve_discrete();
    collect_constraints();
    collect_observables();
    collect_fixed_initial_values();
    return std::move(layout_);
  }

 private:
  // --- incidence ---
  int column(VarId v) {
    if (col_of_var_.size() <= v) col_of_var_.resize(sys_.variables.size(), -1);
    if (col_of_var_[v] < 0) {
      col_of_var_[v] = graph_.add_col();
      var_of_col_.push_back(v);
    }
    return col_of_var_[v];
  }

  // Inputs of the continuous system have no column: pre(x) and initial() always, discrete
  // variables once their defining equations are split off.
  bool is_input(VarId v) const {
    return sys_.variables[v].input || (discrete_split_ && sys_.variables[v].discrete);
  }

  std::vector<int> incidence(ExprId e) {
    std::vector<int> cols;
    for (VarId v : pool_.variables(e))
      if (!is_input(v)) cols.push_back(column(v));
    return cols;
  }

  bool is_unknown_base(VarId v) const {
    return !alias_.eliminated[v] && sys_.variables[v].derivative_of == kNoVar && sys_.variables[v].parameter < 0 &&
           !sys_.variables[v].name.empty() && sys_.variables[v].name[0] != '$';
  }

  void build_graph() {
    for (const FlatEquation& eq : alias_.equations) {
      rows_.push_back({eq.residual, eq.component, eq.text, eq.where, EquationRole::Residual, 0, kNoVar});
      graph_.add_row(incidence(eq.residual));
    }
    for (VarId v = 0; v < alias_.eliminated.size(); ++v)
      if (is_unknown_base(v)) {
        column(v);  // a variable in no equation still needs one
        ++layout_.unknowns;
      }
  }

  // The variable a column stands for, counting derivatives as their base variable.
  VarId base_of(VarId v) const {
    while (sys_.variables[v].derivative_of != kNoVar) v = sys_.variables[v].derivative_of;
    return v;
  }

  std::string describe_row(int r) const {
    const EquationInfo& e = rows_[r];
    std::string where = e.where.file.empty() ? "" : " (" + e.where.file + ":" + std::to_string(e.where.line) + ")";
    return e.component + ": " + e.text + where;
  }

  // The components an equation is about: its own, and the owners of its variables (a
  // connection equation belongs to a net, not to a component).
  void add_owners(int r, std::set<std::string>& components) const {
    if (sys_.instance_where.count(rows_[r].component)) components.insert(rows_[r].component);
    for (int c : graph_.row_cols[r]) components.insert(sys_.variables[base_of(var_of_col_[c])].component);
  }

  // Ends a structural message with the components involved, located, and points the error at the
  // first of them that has a place in a file.
  [[noreturn]] void throw_with_components(std::string message, const std::set<std::string>& components) const {
    std::vector<std::string> located;
    SourceLoc where;
    std::string first;
    for (const std::string& c : components) {
      located.push_back(sys_.located(c));
      auto it = sys_.instance_where.find(c);
      if (where.file.empty() && it != sys_.instance_where.end()) {
        where = it->second;
        first = c;
      }
    }
    message += "\n  components involved: " + name_list(located);
    throw InputError(message, where, first);
  }

  // Counts equations against unknowns, where a variable and its derivatives are one unknown.
  void check_balance() {
    const std::size_t n_rows = rows_.size();
    if (n_rows == layout_.unknowns) return;
    BipartiteGraph collapsed;
    std::map<VarId, int> base_col;
    std::vector<VarId> base_var;
    for (std::size_t r = 0; r < n_rows; ++r) {
      std::vector<int> cols;
      for (int c : graph_.row_cols[r]) {
        const VarId b = base_of(var_of_col_[c]);
        auto [it, inserted] = base_col.emplace(b, static_cast<int>(base_var.size()));
        if (inserted) {
          base_var.push_back(b);
          collapsed.add_col();
        }
        cols.push_back(it->second);
      }
      std::sort(cols.begin(), cols.end());
      cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
      collapsed.add_row(cols);
    }
    for (VarId v = 0; v < alias_.eliminated.size(); ++v)
      if (is_unknown_base(v) && base_col.emplace(v, static_cast<int>(base_var.size())).second) {
        base_var.push_back(v);
        collapsed.add_col();
      }
    Matching m = maximum_matching(collapsed);
    StructuralDefect d = structural_defect(collapsed, m);
    std::string message;
    std::set<std::string> components;
    if (n_rows > layout_.unknowns) {
      message = "too many equations: " + std::to_string(n_rows) + " equations for " +
                std::to_string(layout_.unknowns) + " unknowns.";
    } else {
      message = "too few equations: " + std::to_string(n_rows) + " equations for " +
                std::to_string(layout_.unknowns) + " unknowns.";
    }
    if (!d.overdetermined_rows.empty()) {
      std::vector<std::string> eqs, vars;
      for (int r : d.overdetermined_rows) {
        eqs.push_back(describe_row(r));
        add_owners(r, components);
      }
      for (int c : d.overdetermined_cols) vars.push_back(sys_.variables[base_var[c]].name);
      message += "\n  over-determined: the equations\n    " + name_list(eqs, 8) + "\n  all constrain only " +
                 (vars.empty() ? std::string("constants") : name_list(vars));
    }
    if (!d.underdetermined_cols.empty()) {
      std::vector<std::string> vars;
      for (int c : d.underdetermined_cols) {
        vars.push_back(sys_.variables[base_var[c]].name);
        components.insert(sys_.variables[base_var[c]].component);
      }
      message += "\n  under-determined: no equation is left to determine " + name_list(vars);
    }
    throw_with_components(message, components);
  }

  // --- discrete variables ---
  // A discrete variable is defined by the equation that names it alone on the left (mode = ...),
  // evaluated only at events; everywhere else it is an input of the continuous system, held
  // since the last event. (Structural matching alone cannot tell: "locked = not startForward"
  // contains startForward too.)
  void split_discrete() {
    std::map<VarId, int> defining;
    for (int r = 0; r < static_cast<int>(rows_.size()); ++r) {
      VarId lhs = alias_.equations[r].lhs;
      if (lhs == kNoVar) continue;
      const Node& n = pool_.node(alias_.replacement[lhs]);
      if (n.op != Op::Var) continue;
      lhs = n.aux;
      if (sys_.variables[lhs].discrete && !defining.count(lhs)) defining[lhs] = r;
    }
    bool any = false;
    for (VarId v = 0; v < alias_.eliminated.size(); ++v) {
      if (!is_unknown_base(v) || !sys_.variables[v].discrete) continue;
      any = true;
      if (!defining.count(v))
        throw InputError("the discrete variable '" + sys_.variables[v].name +
                             "' needs an equation with it alone on the left: " + sys_.variables[v].name + " = ...",
                         sys_.instance_where[sys_.variables[v].component], sys_.variables[v].component);
    }
    if (!any) return;
    std::set<int> discrete_rows;
    for (const auto& [v, r] : defining) {
      discrete_rows.insert(r);
      EquationInfo e = rows_[r];
      e.solves = v;
      e.role = EquationRole::Discrete;
      discrete_rows_.push_back(e);
    }
    std::vector<EquationInfo> continuous;
    for (int r = 0; r < static_cast<int>(rows_.size()); ++r)
      if (!discrete_rows.count(r)) continuous.push_back(rows_[r]);
    discrete_split_ = true;
    rows_.clear();
    graph_ = BipartiteGraph();
    col_of_var_.clear();
    var_of_col_.clear();
    for (EquationInfo& e : continuous) {
      rows_.push_back(e);
      graph_.add_row(incidence(e.expr));
    }
    for (VarId v = 0; v < alias_.eliminated.size(); ++v)
      if (is_unknown_base(v) && !sys_.variables[v].discrete) column(v);
  }

  // Discrete equations solved for their variable, in dependency order, in terms of the solver's
  // variables, pre() values and the discrete variables (as they were before this update).
  void solve_discrete() {
    if (discrete_rows_.empty()) return;
    std::map<VarId, int> row_of;
    for (int k = 0; k < static_cast<int>(discrete_rows_.size()); ++k) row_of[discrete_rows_[k].solves] = k;
    std::vector<std::vector<int>> depends(discrete_rows_.size());
    for (int k = 0; k < static_cast<int>(discrete_rows_.size()); ++k)
      for (VarId v : pool_.variables(discrete_rows_[k].expr))
        if (auto it = row_of.find(v); it != row_of.end() && it->second != k) depends[k].push_back(it->second);
    std::map<VarId, ExprId> solved;  // discrete variables given explicitly by their update
    const auto resolved = [&](VarId v) -> std::optional<ExprId> {
      if (auto it = solved.find(v); it != solved.end()) return it->second;
      if (v < solution_.size() && solution_[v] != kNoExpr) return solution_[v];
      return std::nullopt;
    };
    std::set<VarId> states(layout_.y_vars.begin(), layout_.y_vars.begin() + static_cast<std::ptrdiff_t>(layout_.n_states));
    // A relation on anything re-solved at an event (an algebraic unknown, a derivative, a discrete
    // variable) makes its discrete variable part of a mixed discrete/continuous loop.
    const auto reads_resolved = [&](ExprId expr) {
      bool mixed = false;
      pool_.map_relations(expr, [&](ExprId relation) -> std::optional<ExprId> {
        for (VarId v : pool_.variables(relation)) {
          const FlatVariable& var = sys_.variables[v];
          const bool fixed_at_event = states.count(v) || var.pre_of != kNoVar || v == sys_.initial;
          if (!fixed_at_event) mixed = true;
        }
        return std::nullopt;
      });
      return mixed;
    };
    for (const std::vector<int>& block : strongly_connected_components(depends)) {
      const EquationInfo& e = discrete_rows_[block[0]];
      if (block.size() > 1)
        throw InputError("discrete variables defined in a loop: '" + sys_.variables[e.solves].name +
                             "' depends on itself through other discrete variables (use pre())",
                         e.where, e.component);
      const ExprId expr = pool_.substitute(e.expr, resolved);
      auto lin = pool_.linear_in(expr, e.solves);
      if (!lin || !known_nonzero(sys_, lin->first))
        throw InputError("the discrete variable '" + sys_.variables[e.solves].name +
                             "' must be given explicitly by its equation (x = ...)",
                         e.where, e.component);
      const ExprId value = pool_.div(pool_.neg(lin->second), lin->first);
      const bool mixed = reads_resolved(value);
      // A mixed variable is not substituted into the others: they read its current value, so
      // that event iteration can hold it at its guess (Modelica's pre() start) while the rest settle.
      if (!mixed) solved[e.solves] = value;
      layout_.discrete_mixed.push_back(mixed);
      layout_.discrete_vars.push_back(e.solves);
      layout_.discrete_updates.push_back(value);
      layout_.equations.push_back(e);
      layout_.equations.back().expr = expr;
    }
    for (VarId v = 0; v < sys_.variables.size(); ++v)
      if (sys_.variables[v].pre_of != kNoVar) layout_.pre_vars.push_back(v);
  }

  void reduce_index() {
    std::vector<int> col_derivative(graph_.cols, -1);
    for (int c = 0; c < graph_.cols; ++c) {
      const VarId d = sys_.variables[var_of_col_[c]].derivative;
      if (d != kNoVar && d < col_of_var_.size() && col_of_var_[d] >= 0) col_derivative[c] = col_of_var_[d];
    }
    PantelidesHooks hooks;
    hooks.derivative_col = [&](int c) {
      const VarId d = sys_.derivative(var_of_col_[c]);
      return column(d);
    };
    hooks.differentiate_row = [&](int r) {
      EquationInfo e = rows_[r];
      e.expr = pool_.time_derivative(rows_[r].expr, [&](VarId x) { return sys_.derivative_expression(x); });
      e.differentiated = rows_[r].differentiated + 1;
      rows_.push_back(e);
      const int row = graph_.add_row(incidence(e.expr));
      return row;
    };
    try {
      result_ = pantelides(graph_, col_derivative, hooks, kMaxDifferentiations);
    } catch (const StructurallySingular& s) {
      std::vector<std::string> eqs, vars;
      std::set<std::string> components;
      for (int r : s.defect().overdetermined_rows) {
        if (r < static_cast<int>(rows_.size())) {
          eqs.push_back(describe_row(r));
          add_owners(r, components);
        }
      }
      for (int c : s.defect().overdetermined_cols)
        if (c < static_cast<int>(var_of_col_.size())) vars.push_back(sys_.variables[var_of_col_[c]].name);
      throw_with_components("structurally singular system: the equations\n    " + name_list(eqs, 8) +
                                "\n  cannot all be satisfied by choosing " +
                                (vars.empty() ? std::string("any unknown") : name_list(vars)),
                            components);
    }
    for (const EquationInfo& e : rows_) layout_.differentiated += e.differentiated > 0 ? 1 : 0;
  }

  // --- dummy derivatives (Mattsson and Soederlind 1993) ---
  // Index reduction leaves, for each differentiated equation, a derivative in the system; keeping
  // the original as well, and turning as many states into algebraic unknowns (with their
  // derivatives as "dummy" algebraic unknowns), makes the constraint hold exactly instead of
  // drifting at the integration tolerance: a speed source imposes its speed, a gear its ratio.
  // The selection is static (fine for the constant-coefficient constraints of gears, sources and
  // planetary sets); if it fails, the differentiated equations alone are integrated and the
  // originals enforced at t0.
  void select_dummy_derivatives() {
    const int n_rows = static_cast<int>(rows_.size());
    kept_row_.assign(n_rows, false);
    for (int r = 0; r < n_rows; ++r) kept_row_[r] = result_.row_derivative[r] < 0;
    dummy_col_.assign(graph_.cols, false);
    final_matching_ = result_.matching;
    if (layout_.differentiated == 0) return;

    std::vector<int> anti_row(n_rows, -1), anti_col(graph_.cols, -1);
    for (int r = 0; r < n_rows; ++r)
      if (result_.row_derivative[r] >= 0) anti_row[result_.row_derivative[r]] = r;
    for (int c = 0; c < graph_.cols; ++c)
      if (result_.col_derivative[c] >= 0) anti_col[result_.col_derivative[c]] = c;
    std::vector<bool> dummy(graph_.cols, false);
    std::vector<int> level;
    for (int r = 0; r < n_rows; ++r)
      if (kept_row_[r] && rows_[r].differentiated > 0) level.push_back(r);
    std::set<int> candidates;
    for (int r : level)
      for (int c : graph_.row_cols[r])
        if (anti_col[c] >= 0 && result_.col_derivative[c] < 0) candidates.insert(c);
    while (!level.empty()) {
      std::vector<int> chosen;
      if (!choose_dummies(level, candidates, anti_col, chosen)) return;
      std::vector<int> next_level;
      std::set<int> next_candidates;
      for (int c : chosen) {
        dummy[c] = true;
        if (anti_col[anti_col[c]] >= 0) next_candidates.insert(anti_col[c]);
      }
      for (int r : level)
        if (rows_[anti_row[r]].differentiated > 0) next_level.push_back(anti_row[r]);
      level = std::move(next_level);
      candidates = std::move(next_candidates);
    }
    const std::vector<bool> saved_dummy = dummy_col_;
    dummy_col_ = dummy;
    Matching m = maximum_matching(graph_, [&](int c) { return !is_state(var_of_col_[c]); });
    if (m.size() != n_rows) {  // no perfect matching with these dummies: keep the integrated form
      dummy_col_ = saved_dummy;
      return;
    }
    kept_row_.assign(n_rows, true);
    final_matching_ = std::move(m);
  }

  // Picks |level| derivative columns in which the level's equations are structurally regular,
  // preferring derivatives of states whose start value nobody wrote (those states become
  // algebraic), and keeping states marked prefer_state (a clutch's w_rel: while locked, its
  // der(w_rel) = 0 then holds w_rel exactly, instead of letting it drift with the inertias' speeds).
  bool choose_dummies(const std::vector<int>& level, const std::set<int>& candidates, const std::vector<int>& anti_col,
                      std::vector<int>& chosen) const {
    std::vector<int> local_to_col(candidates.begin(), candidates.end());
    std::map<int, int> col_to_local;
    for (int k = 0; k < static_cast<int>(local_to_col.size()); ++k) col_to_local[local_to_col[k]] = k;
    BipartiteGraph g;
    g.cols = static_cast<int>(local_to_col.size());
    for (int r : level) {
      std::vector<int> cols;
      for (int c : graph_.row_cols[r])
        if (auto it = col_to_local.find(c); it != col_to_local.end()) cols.push_back(it->second);
      g.add_row(cols);
    }
    const auto tier = [&](int local) {
      const FlatVariable& state = sys_.variables[var_of_col_[anti_col[local_to_col[local]]]];
      return (state.prefer_state ? 3 : 0) + (state.fixed ? 2 : (state.start_given ? 1 : 0));
    };
    Matching m;
    m.resize(g.rows(), g.cols);
    for (int r = 0; r < g.rows(); ++r) {
      bool matched = false;
      for (int allowed_tier = 0; allowed_tier <= 5 && !matched; ++allowed_tier)
        matched = augment(g, m, r, [&](int c) { return tier(c) <= allowed_tier; }, nullptr, nullptr);
      if (!matched) return false;
    }
    for (int r = 0; r < g.rows(); ++r) chosen.push_back(local_to_col[m.col_of_row(r)]);
    return true;
  }

  // --- BLT and causalization ---
  // A state: a variable whose derivative is in the system and is not a dummy derivative.
  bool is_state(VarId v) const {
    const int c = v < col_of_var_.size() ? col_of_var_[v] : -1;
    if (c < 0 || c >= static_cast<int>(result_.col_derivative.size())) return false;
    const int d = result_.col_derivative[c];
    return d >= 0 && !dummy_col_[d];
  }

  // The expression standing for der(x) in IDA's y' (a state's derivative that is itself a
  // state gets a private y' variable and a residual tying the two together).
  VarId derivative_slot(VarId state) {
    const VarId d = sys_.variables[state].derivative;
    if (!is_state(d)) return d;
    FlatVariable slot;
    slot.name = "$yp(" + sys_.variables[state].name + ")";
    slot.component = sys_.variables[state].component;
    return sys_.add_variable(std::move(slot));
  }

  void order_and_solve() {
    // States: every variable whose derivative is in the final system.
    for (int c = 0; c < graph_.cols; ++c)
      if (is_state(var_of_col_[c])) layout_.y_vars.push_back(var_of_col_[c]);
    std::sort(layout_.y_vars.begin(), layout_.y_vars.end());
    layout_.n_states = layout_.y_vars.size();
    for (VarId s : layout_.y_vars) layout_.yp_vars.push_back(derivative_slot(s));
    layout_.residuals.assign(layout_.n_states, pool_.zero());
    layout_.residual_equation.assign(layout_.n_states, -1);
    std::map<VarId, std::size_t> slot_of_derivative;
    for (std::size_t i = 0; i < layout_.n_states; ++i) {
      const VarId s = layout_.y_vars[i];
      slot_of_derivative[sys_.variables[s].derivative] = i;
      if (layout_.yp_vars[i] != sys_.variables[s].derivative)  // y'[s] = y[der(s)]
        layout_.residuals[i] = pool_.sub(pool_.variable(layout_.yp_vars[i]), pool_.variable(sys_.variables[s].derivative));
    }

    // Final rows, and the dependency of each on the rows that determine its other unknowns.
    std::vector<int> final_rows;
    std::vector<int> index_of_row(rows_.size(), -1);
    for (int r = 0; r < static_cast<int>(rows_.size()); ++r) {
      if (!kept_row_[r]) continue;
      index_of_row[r] = static_cast<int>(final_rows.size());
      final_rows.push_back(r);
    }
    std::vector<std::vector<int>> depends(final_rows.size());
    for (std::size_t k = 0; k < final_rows.size(); ++k) {
      const int r = final_rows[k];
      for (int c : graph_.row_cols[r]) {
        const int other = final_matching_.row_of_col(c);
        if (other >= 0 && other != r && index_of_row[other] >= 0) depends[k].push_back(index_of_row[other]);
      }
    }
    solution_.assign(sys_.variables.size(), kNoExpr);
    const auto resolved = [&](VarId v) -> std::optional<ExprId> {
      if (v < solution_.size() && solution_[v] != kNoExpr) return solution_[v];
      return std::nullopt;
    };
    for (const std::vector<int>& block : strongly_connected_components(depends)) {
      for (int k : block) {
        const int r = final_rows[k];
        rows_[r].solves = var_of_col_[final_matching_.col_of_row(r)];
        rows_[r].expr = pool_.substitute(rows_[r].expr, resolved);
      }
      if (block.size() == 1 && !slot_of_derivative.count(rows_[final_rows[block[0]]].solves) &&
          try_explicit(final_rows[block[0]]))
        continue;
      for (int k : block) add_residual(final_rows[k], slot_of_derivative);
    }
    for (const EquationInfo& e : rows_) layout_.equations.push_back(e);
  }

  // An algebraic unknown that appears linearly with a known coefficient (a constant or tunable
  // parameters) is assigned, not iterated.
  bool try_explicit(int r) {
    const VarId v = rows_[r].solves;
    auto lin = pool_.linear_in(rows_[r].expr, v);
    if (!lin || !known_nonzero(sys_, lin->first)) return false;
    solution_[v] = pool_.div(pool_.neg(lin->second), lin->first);
    rows_[r].role = EquationRole::Explicit;
    ++layout_.explicit_count;
    return true;
  }

  void add_residual(int r, const std::map<VarId, std::size_t>& slot_of_derivative) {
    const VarId v = rows_[r].solves;
    ExprId residual = rows_[r].expr;
    std::size_t slot;
    if (auto it = slot_of_derivative.find(v); it != slot_of_derivative.end()) {
      slot = it->second;
      // Solved for the derivative when that is linear: F = y' - f(y) keeps the Jacobian diagonal.
      auto lin = pool_.linear_in(residual, v);
      if (lin && known_nonzero(sys_, lin->first))
        residual = pool_.add(pool_.variable(v), pool_.div(lin->second, lin->first));
      if (layout_.yp_vars[slot] != v) residual = pool_.substitute(residual, [&](VarId x) -> std::optional<ExprId> {
        if (x == v) return pool_.variable(layout_.yp_vars[slot]);
        return std::nullopt;
      });
    } else {
      slot = layout_.y_vars.size();
      layout_.y_vars.push_back(v);
      layout_.residuals.push_back(pool_.zero());
      layout_.residual_equation.push_back(-1);
    }
    layout_.residuals[slot] = residual;
    layout_.residual_equation[slot] = r;
  }

  void collect_constraints() {
    const auto resolved = [&](VarId v) -> std::optional<ExprId> {
      if (v < solution_.size() && solution_[v] != kNoExpr) return solution_[v];
      return std::nullopt;
    };
    for (int r = 0; r < static_cast<int>(rows_.size()); ++r) {
      if (kept_row_[r]) continue;
      layout_.equations[r].role = EquationRole::Constraint;
      layout_.constraints.push_back(pool_.substitute(rows_[r].expr, resolved));
      layout_.constraint_equation.push_back(r);
    }
  }

  void collect_observables() {
    const std::size_t n = sys_.variables.size();
    solution_.resize(n, kNoExpr);
    const auto resolved = [&](VarId v) -> std::optional<ExprId> {
      if (v < solution_.size() && solution_[v] != kNoExpr) return solution_[v];
      return std::nullopt;
    };
    layout_.value_of.resize(n);
    layout_.observable.resize(n);
    for (VarId v = 0; v < n; ++v) {
      const FlatVariable& var = sys_.variables[v];
      layout_.observable[v] = var.derivative_of == kNoVar && var.parameter < 0 && !var.name.empty() && var.name[0] != '$';
      const ExprId base = v < alias_.replacement.size() ? alias_.replacement[v] : pool_.variable(v);
      layout_.value_of[v] = pool_.substitute(base, resolved);
    }
  }

  // A fixed start value of a variable that is not a state becomes one more initial constraint.
  void collect_fixed_initial_values() {
    std::set<VarId> states(layout_.y_vars.begin(), layout_.y_vars.begin() + layout_.n_states);
    for (VarId v = 0; v < layout_.value_of.size(); ++v) {
      const FlatVariable& var = sys_.variables[v];
      if (!var.fixed || !layout_.observable[v] || alias_.eliminated[v] || states.count(v)) continue;
      const ExprId value = layout_.value_of[v];
      if (pool_.is_constant(value)) continue;  // pinned by an alias: checked when it was pinned
      layout_.constraints.push_back(pool_.sub(value, pool_.constant(var.start)));
      layout_.constraint_equation.push_back(-1);
      layout_.fixed_algebraic.push_back(v);
    }
  }

  static constexpr ExprId kNoExpr = static_cast<ExprId>(-1);

  FlatSystem& sys_;
  ExprPool& pool_;
  DaeLayout layout_;
  AliasResult alias_;
  BipartiteGraph graph_;
  std::vector<EquationInfo> rows_;
  std::vector<int> col_of_var_;
  std::vector<VarId> var_of_col_;
  PantelidesResult result_;
  std::vector<EquationInfo> discrete_rows_;
  bool discrete_split_ = false;
  std::vector<bool> kept_row_;   // rows in the final system
  std::vector<bool> dummy_col_;  // derivative columns turned into algebraic unknowns
  Matching final_matching_;
  std::vector<ExprId> solution_;
};

}  // namespace

DaeLayout analyze(FlatSystem& sys) { return Analyzer(sys).run(); }

}  // namespace lever
