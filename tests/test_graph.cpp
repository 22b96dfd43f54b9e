#include "core/graph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace lever {
namespace {

using Ints = std::vector<int>;

BipartiteGraph graph_of(int cols, std::vector<Ints> row_cols) { return {std::move(row_cols), cols}; }

Ints sorted(Ints v) {
  std::sort(v.begin(), v.end());
  return v;
}

// A matching is sound if its pairs are edges of g and both directions agree.
void expect_sound(const BipartiteGraph& g, const Matching& m) {
  int pairs = 0;
  for (int r = 0; r < g.rows(); ++r) {
    const int c = m.col_of_row(r);
    if (c < 0) continue;
    ++pairs;
    EXPECT_EQ(m.row_of_col(c), r);
    const Ints& cols = g.row_cols[r];
    EXPECT_NE(std::find(cols.begin(), cols.end(), c), cols.end()) << "row " << r << " col " << c;
  }
  EXPECT_EQ(pairs, m.size());
}

// Chain of n rows whose only perfect matching is row i -> col i+1 (i < n-1)
// and row n-1 -> col 0: row i has {i, i+1}, the last row has {0}. Matching rows
// in order pairs row i with col i first, so the last row needs an augmenting
// path through the whole chain.
BipartiteGraph forcing_chain(int n) {
  BipartiteGraph g;
  g.cols = n;
  for (int i = 0; i + 1 < n; ++i) g.add_row({i, i + 1});
  g.add_row({0});
  return g;
}

void expect_forcing_chain_matching(const Matching& m, int n) {
  ASSERT_EQ(m.size(), n);
  for (int i = 0; i + 1 < n; ++i) ASSERT_EQ(m.col_of_row(i), i + 1) << "row " << i;
  EXPECT_EQ(m.col_of_row(n - 1), 0);
}

TEST(Matching, SetUnmatchesPreviousPartners) {
  Matching m;
  m.resize(2, 2);
  EXPECT_EQ(m.size(), 0);
  EXPECT_EQ(m.col_of_row(0), -1);
  m.set(0, 0);
  m.set(1, 1);
  m.set(0, 1);  // takes col 1 from row 1 and releases col 0
  EXPECT_EQ(m.size(), 1);
  EXPECT_EQ(m.col_of_row(0), 1);
  EXPECT_EQ(m.row_of_col(1), 0);
  EXPECT_EQ(m.col_of_row(1), -1);
  EXPECT_EQ(m.row_of_col(0), -1);
}

TEST(Matching, ResizeKeepsOnlyPairsThatFit) {
  Matching m;
  m.resize(3, 3);
  m.set(0, 2);
  m.set(2, 0);
  m.set(1, 1);
  m.resize(2, 2);  // drops row 2 (pair 2-0) and col 2 (pair 0-2)
  EXPECT_EQ(m.size(), 1);
  EXPECT_EQ(m.col_of_row(0), -1);
  EXPECT_EQ(m.col_of_row(1), 1);
  EXPECT_EQ(m.row_of_col(0), -1);
  m.resize(4, 4);
  EXPECT_EQ(m.size(), 1);
  EXPECT_EQ(m.col_of_row(3), -1);
  EXPECT_EQ(m.row_of_col(3), -1);
}

TEST(MaximumMatching, FindsTheUniquePerfectMatching) {
  // Row 1 can only take col 0, so row 0 must take col 1 and row 2 col 2.
  const BipartiteGraph g = graph_of(3, {{0, 1}, {0}, {1, 2}});
  const Matching m = maximum_matching(g);
  expect_sound(g, m);
  EXPECT_EQ(m.size(), 3);
  EXPECT_EQ(m.col_of_row(0), 1);
  EXPECT_EQ(m.col_of_row(1), 0);
  EXPECT_EQ(m.col_of_row(2), 2);
}

TEST(MaximumMatching, ImperfectMatchingHasMaximumSize) {
  // Rows 0 and 1 both have only col 0, so at most one of them is matched;
  // rows 2 and 3 share cols 1, 2 and are both matched: 3 pairs.
  const BipartiteGraph g = graph_of(3, {{0}, {0}, {1, 2}, {1}});
  const Matching m = maximum_matching(g);
  expect_sound(g, m);
  EXPECT_EQ(m.size(), 3);
  EXPECT_EQ(m.col_of_row(2), 2);
  EXPECT_EQ(m.col_of_row(3), 1);
  EXPECT_TRUE((m.col_of_row(0) < 0) != (m.col_of_row(1) < 0));
}

TEST(MaximumMatching, UsesOnlyAllowedColumns) {
  const BipartiteGraph g = graph_of(2, {{0, 1}, {1}});
  const Matching m = maximum_matching(g, [](int c) { return c != 1; });
  EXPECT_EQ(m.size(), 1);
  EXPECT_EQ(m.col_of_row(0), 0);
  EXPECT_EQ(m.col_of_row(1), -1);
}

TEST(MaximumMatching, LongForcingChainDoesNotOverflowTheStack) {
  const int n = 100000;
  const BipartiteGraph g = forcing_chain(n);
  expect_forcing_chain_matching(maximum_matching(g), n);
}

TEST(Augment, ReportsTheAlternatingTreeOnFailure) {
  // Rows 0 and 2 both want cols 0, 1; row 1 has col 1 only; row 3 has col 2.
  const BipartiteGraph g = graph_of(3, {{0, 1}, {1}, {0, 1}, {2}});
  Matching m;
  m.resize(4, 3);
  m.set(0, 0);
  m.set(1, 1);
  m.set(3, 2);
  Ints rows, cols;
  EXPECT_FALSE(augment(g, m, 2, {}, &rows, &cols));
  // From row 2: cols 0, 1 lead to rows 0, 1, whose columns are 0, 1 again.
  EXPECT_EQ(sorted(rows), (Ints{0, 1, 2}));
  EXPECT_EQ(sorted(cols), (Ints{0, 1}));
  EXPECT_EQ(m.size(), 3);
  EXPECT_EQ(m.col_of_row(0), 0);
  EXPECT_EQ(m.col_of_row(1), 1);
}

TEST(Augment, AppliesTheAugmentingPath) {
  // Row 1 can only get col 0 by moving row 0 to col 1.
  const BipartiteGraph g = graph_of(2, {{0, 1}, {0}});
  Matching m;
  m.resize(2, 2);
  m.set(0, 0);
  EXPECT_TRUE(augment(g, m, 1, {}, nullptr, nullptr));
  EXPECT_EQ(m.size(), 2);
  EXPECT_EQ(m.col_of_row(0), 1);
  EXPECT_EQ(m.col_of_row(1), 0);
}

TEST(Augment, RejectsAMatchedRow) {
  const BipartiteGraph g = graph_of(1, {{0}});
  Matching m;
  m.resize(1, 1);
  m.set(0, 0);
  EXPECT_THROW(augment(g, m, 0, {}, nullptr, nullptr), std::invalid_argument);
}

// Independent check of the promised order: for every edge u -> v, v's
// component comes no later than u's; and every node is in exactly one component.
void expect_dependency_order(const std::vector<Ints>& successors, const std::vector<Ints>& components) {
  std::vector<int> position(successors.size(), -1);
  for (std::size_t k = 0; k < components.size(); ++k)
    for (int node : components[k]) {
      ASSERT_EQ(position[node], -1) << "node " << node << " twice";
      position[node] = static_cast<int>(k);
    }
  for (std::size_t u = 0; u < successors.size(); ++u) {
    ASSERT_GE(position[u], 0) << "node " << u << " missing";
    for (int v : successors[u]) ASSERT_LE(position[v], position[u]) << u << " -> " << v;
  }
}

TEST(StronglyConnectedComponents, DagGivesSingletonsDependenciesFirst) {
  // 0 depends on 1 and 2, both depend on 3.
  const std::vector<Ints> successors = {{1, 2}, {3}, {3}, {}};
  const auto components = strongly_connected_components(successors);
  ASSERT_EQ(components.size(), 4u);
  for (const Ints& c : components) EXPECT_EQ(c.size(), 1u);
  EXPECT_EQ(components.front(), Ints{3});
  EXPECT_EQ(components.back(), Ints{0});
  expect_dependency_order(successors, components);
}

TEST(StronglyConnectedComponents, CyclesBecomeComponentsInDependencyOrder) {
  // Cycle 0 -> 1 -> 2 -> 0 depends on cycle 3 <-> 4; node 5 depends on the first cycle.
  const std::vector<Ints> successors = {{1}, {2}, {0, 3}, {4}, {3}, {0}};
  auto components = strongly_connected_components(successors);
  expect_dependency_order(successors, components);
  for (Ints& c : components) c = sorted(c);
  EXPECT_EQ(components, (std::vector<Ints>{{3, 4}, {0, 1, 2}, {5}}));
}

TEST(StronglyConnectedComponents, LongChainAndLongCycleDoNotOverflowTheStack) {
  const int n = 100000;
  std::vector<Ints> chain(n), cycle(n);
  for (int i = 0; i < n; ++i) {
    if (i + 1 < n) chain[i] = {i + 1};
    cycle[i] = {(i + 1) % n};
  }
  const auto chain_components = strongly_connected_components(chain);
  ASSERT_EQ(chain_components.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(chain_components.front(), Ints{n - 1});
  expect_dependency_order(chain, chain_components);

  const auto cycle_components = strongly_connected_components(cycle);
  ASSERT_EQ(cycle_components.size(), 1u);
  EXPECT_EQ(cycle_components[0].size(), static_cast<std::size_t>(n));
}

TEST(StructuralDefect, NamesOverAndUnderdeterminedParts) {
  // Cols a=0 b=1 c=2 d=3 e=4.
  //   r0: f(a)  r1: g(a)  r2: h(a, b)   -> a is fixed twice (r0, r1); r2 then fixes b
  //   r3: p(c, d)  r4: q(d, e)          -> two equations for three unknowns
  const BipartiteGraph g = graph_of(5, {{0}, {0}, {0, 1}, {2, 3}, {3, 4}});
  StructuralDefect expected;
  expected.overdetermined_rows = {0, 1};
  expected.overdetermined_cols = {0};
  expected.underdetermined_rows = {3, 4};
  expected.underdetermined_cols = {2, 3, 4};

  // The sets do not depend on which maximum matching is used: try two.
  Matching first;
  first.resize(5, 5);
  first.set(0, 0);
  first.set(2, 1);
  first.set(3, 2);
  first.set(4, 3);
  Matching second;
  second.resize(5, 5);
  second.set(1, 0);
  second.set(2, 1);
  second.set(3, 3);
  second.set(4, 4);
  for (const Matching* m : {&first, &second}) {
    const StructuralDefect d = structural_defect(g, *m);
    EXPECT_EQ(d.overdetermined_rows, expected.overdetermined_rows);
    EXPECT_EQ(d.overdetermined_cols, expected.overdetermined_cols);
    EXPECT_EQ(d.underdetermined_rows, expected.underdetermined_rows);
    EXPECT_EQ(d.underdetermined_cols, expected.underdetermined_cols);
  }
}

TEST(StructuralDefect, RegularSystemHasNoDefect) {
  const BipartiteGraph g = graph_of(2, {{0, 1}, {1}});
  const StructuralDefect d = structural_defect(g, maximum_matching(g));
  EXPECT_TRUE(d.overdetermined_rows.empty());
  EXPECT_TRUE(d.overdetermined_cols.empty());
  EXPECT_TRUE(d.underdetermined_rows.empty());
  EXPECT_TRUE(d.underdetermined_cols.empty());
}

// The caller's side of Pantelides for generic equations: the time derivative of
// a row depends on each of its columns and on their derivatives (chain rule).
// Keeps its own record of derivative columns, as a real caller would.
class GenericDifferentiation {
 public:
  GenericDifferentiation(BipartiteGraph& g, Ints col_derivative) : g_(g), der_(std::move(col_derivative)) {}

  PantelidesHooks hooks() {
    return {[this](int c) {
              const int d = g_.add_col();
              der_.resize(g_.cols, -1);
              der_[c] = d;
              return d;
            },
            [this](int r) {
              Ints cols = g_.row_cols[r];
              for (int c : g_.row_cols[r]) {
                if (der_[c] < 0)
                  ADD_FAILURE() << "row " << r << " differentiated before der(col " << c << ") exists";
                else
                  cols.push_back(der_[c]);
              }
              return g_.add_row(std::move(cols));
            }};
  }

 private:
  BipartiteGraph& g_;
  Ints der_;
};

PantelidesHooks hooks_that_must_not_be_called() {
  return {[](int) {
            ADD_FAILURE() << "derivative_col called";
            return -1;
          },
          [](int) {
            ADD_FAILURE() << "differentiate_row called";
            return -1;
          }};
}

// The final system must be matched completely: every row that is not
// differentiated further gets a distinct highest-derivative column of its own.
void expect_highest_order_system_matched(const BipartiteGraph& g, const PantelidesResult& result) {
  expect_sound(g, result.matching);
  int highest_rows = 0;
  for (int r = 0; r < g.rows(); ++r) {
    const int c = result.matching.col_of_row(r);
    if (result.row_derivative[r] >= 0) {
      EXPECT_EQ(c, -1) << "differentiated row " << r << " is still matched";
      continue;
    }
    ++highest_rows;
    ASSERT_GE(c, 0) << "row " << r << " unmatched";
    EXPECT_EQ(result.col_derivative[c], -1) << "row " << r << " matched to a lower-order column";
  }
  EXPECT_EQ(result.matching.size(), highest_rows);
}

TEST(Pantelides, PendulumIsIndexThree) {
  // Columns: x=0 y=1 vx=2 vy=3 lam=4 and the derivatives already present
  // dx=5 dy=6 dvx=7 dvy=8.
  //   r0: dx = vx            r1: dy = vy
  //   r2: dvx = -lam*x       r3: dvy = -lam*y - g
  //   r4: x^2 + y^2 = L^2
  // Highest derivatives (matchable): lam, dx, dy, dvx, dvy. r0..r3 take dx, dy
  // and two of {dvx, dvy, lam}. r4 has only x, y: no matchable column, so
  // r4 -> r5 (x dx + y dy = 0). r5's matchable columns dx, dy belong to r0, r1,
  // whose other columns vx, vy are not matchable: the search fails with rows
  // {r5, r0, r1} and columns {dx, dy}. So ddx=9, ddy=10 are created and
  // r5 -> r6, r0 -> r7 (ddx = dvx), r1 -> r8 (ddy = dvy), with ddx, ddy matched
  // to r7, r8. r6 (in dx, dy, ddx, ddy) now reaches a free column through
  // ddx -> r7 -> dvx -> r2 -> lam. Total: the constraint twice, r0 and r1 once
  // each = 4 differentiations, 2 new columns, no der(lam).
  BipartiteGraph g = graph_of(9, {{5, 2}, {6, 3}, {7, 4, 0}, {8, 4, 1}, {0, 1}});
  const Ints col_derivative = {5, 6, 7, 8, -1, -1, -1, -1, -1};
  GenericDifferentiation caller(g, col_derivative);
  const PantelidesResult result = pantelides(g, col_derivative, caller.hooks(), 10);

  EXPECT_EQ(result.differentiations, 4);
  ASSERT_EQ(g.rows(), 9);
  ASSERT_EQ(g.cols, 11);
  ASSERT_EQ(result.row_derivative.size(), 9u);
  ASSERT_EQ(result.col_derivative.size(), 11u);

  const int constraint_dot = result.row_derivative[4];
  ASSERT_GE(constraint_dot, 5);
  const int constraint_ddot = result.row_derivative[constraint_dot];
  ASSERT_GE(constraint_ddot, 5);
  EXPECT_EQ(result.row_derivative[constraint_ddot], -1);
  for (int r : {0, 1}) {
    ASSERT_GE(result.row_derivative[r], 5) << "row " << r;
    EXPECT_EQ(result.row_derivative[result.row_derivative[r]], -1) << "row " << r;
  }
  EXPECT_EQ(result.row_derivative[2], -1);
  EXPECT_EQ(result.row_derivative[3], -1);

  EXPECT_EQ(result.col_derivative[0], 5);
  EXPECT_EQ(result.col_derivative[3], 8);
  EXPECT_EQ(sorted({result.col_derivative[5], result.col_derivative[6]}), (Ints{9, 10}));
  for (int c : {4, 7, 8, 9, 10}) EXPECT_EQ(result.col_derivative[c], -1) << "col " << c;
  expect_highest_order_system_matched(g, result);
}

TEST(Pantelides, RoundLimitStopsThePendulum) {
  // The pendulum constraint needs two differentiations (see above).
  BipartiteGraph g = graph_of(9, {{5, 2}, {6, 3}, {7, 4, 0}, {8, 4, 1}, {0, 1}});
  const Ints col_derivative = {5, 6, 7, 8, -1, -1, -1, -1, -1};
  GenericDifferentiation caller(g, col_derivative);
  EXPECT_THROW(pantelides(g, col_derivative, caller.hooks(), 1), StructurallySingular);
}

TEST(Pantelides, GearConstraintIsDifferentiatedOnce) {
  // Two inertias on a gear. Columns: w1=0 w2=1 tau=2 dw1=3 dw2=4.
  //   r0: J1*dw1 = -tau    r1: J2*dw2 = r*tau    r2: w1 = r*w2
  // r0, r1 take dw1, dw2; r2 has no highest derivative, so r2 -> r3
  // (dw1 = r*dw2), which takes dw1 after r0 moves to tau. One differentiation,
  // no new columns.
  BipartiteGraph g = graph_of(5, {{3, 2}, {4, 2}, {0, 1}});
  const Ints col_derivative = {3, 4, -1, -1, -1};
  GenericDifferentiation caller(g, col_derivative);
  const PantelidesResult result = pantelides(g, col_derivative, caller.hooks(), 10);

  EXPECT_EQ(result.differentiations, 1);
  EXPECT_EQ(g.rows(), 4);
  EXPECT_EQ(g.cols, 5);
  EXPECT_EQ(result.row_derivative, (Ints{-1, -1, 3, -1}));
  EXPECT_EQ(result.col_derivative, col_derivative);
  expect_highest_order_system_matched(g, result);
}

TEST(Pantelides, IndexOneSystemIsLeftAlone) {
  // Columns x=0 z=1 dx=2.  r0: dx = -x + z   r1: 0 = z - x^2
  // r0 takes dx, r1 takes z: nothing to differentiate.
  BipartiteGraph g = graph_of(3, {{2, 0, 1}, {1, 0}});
  const Ints col_derivative = {2, -1, -1};
  const PantelidesResult result = pantelides(g, col_derivative, hooks_that_must_not_be_called(), 10);

  EXPECT_EQ(result.differentiations, 0);
  EXPECT_EQ(g.rows(), 2);
  EXPECT_EQ(g.cols, 3);
  EXPECT_EQ(result.row_derivative, (Ints{-1, -1}));
  EXPECT_EQ(result.col_derivative, col_derivative);
  EXPECT_EQ(result.matching.col_of_row(0), 2);
  EXPECT_EQ(result.matching.col_of_row(1), 1);
}

TEST(Pantelides, TwoEquationsForOneVariableAreSingular) {
  // Columns x=0 y=1 z=2.  r0: x = 1   r1: x = 2   r2: y + z = 0
  // x is fixed twice; y, z share one equation.
  BipartiteGraph g = graph_of(3, {{0}, {0}, {1, 2}});
  try {
    pantelides(g, {-1, -1, -1}, hooks_that_must_not_be_called(), 10);
    FAIL() << "expected StructurallySingular";
  } catch (const StructurallySingular& e) {
    EXPECT_EQ(e.defect().overdetermined_rows, (Ints{0, 1}));
    EXPECT_EQ(e.defect().overdetermined_cols, (Ints{0}));
    EXPECT_EQ(e.defect().underdetermined_rows, (Ints{2}));
    EXPECT_EQ(e.defect().underdetermined_cols, (Ints{1, 2}));
  }
}

TEST(Pantelides, VariableAndItsDerivativeCountAsOne) {
  // Columns x=0 dx=1 y=2.  r0: dx = 1   r1: x = 2   r2: y = 3
  // r0 and r1 look matchable (dx, x), but both fix the one trajectory x(t);
  // differentiating r1 would chase x forever. Named by the base column x.
  BipartiteGraph g = graph_of(3, {{1}, {0}, {2}});
  try {
    pantelides(g, {1, -1, -1}, hooks_that_must_not_be_called(), 10);
    FAIL() << "expected StructurallySingular";
  } catch (const StructurallySingular& e) {
    EXPECT_EQ(e.defect().overdetermined_rows, (Ints{0, 1}));
    EXPECT_EQ(e.defect().overdetermined_cols, (Ints{0}));
    EXPECT_TRUE(e.defect().underdetermined_rows.empty());
    EXPECT_TRUE(e.defect().underdetermined_cols.empty());
  }
}

TEST(Pantelides, RejectsInconsistentDerivativeColumns) {
  BipartiteGraph g = graph_of(2, {{0}, {1}});
  EXPECT_THROW(pantelides(g, {-1}, hooks_that_must_not_be_called(), 10), std::invalid_argument);
  EXPECT_THROW(pantelides(g, {1, 0}, hooks_that_must_not_be_called(), 10), std::invalid_argument);
  BipartiteGraph three = graph_of(3, {{0}, {1}, {2}});
  EXPECT_THROW(pantelides(three, {2, 2, -1}, hooks_that_must_not_be_called(), 10), std::invalid_argument);
}

TEST(Pantelides, LongIndexOneChainDoesNotOverflowTheStack) {
  const int n = 100000;
  BipartiteGraph g = forcing_chain(n);
  const PantelidesResult result = pantelides(g, Ints(n, -1), hooks_that_must_not_be_called(), 10);
  EXPECT_EQ(result.differentiations, 0);
  expect_forcing_chain_matching(result.matching, n);
}

}  // namespace
}  // namespace lever
