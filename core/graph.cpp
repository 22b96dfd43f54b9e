#include "core/graph.hpp"

#include <algorithm>

namespace lever {

int BipartiteGraph::add_row(std::vector<int> cols_of_row) {
  row_cols.push_back(std::move(cols_of_row));
  return rows() - 1;
}

int BipartiteGraph::add_col() { return cols++; }

void Matching::resize(int rows, int cols) {
  for (int r = rows; r < this->rows(); ++r) unmatch(r, col_of_row_[r]);
  for (int c = cols; c < this->cols(); ++c) unmatch(row_of_col_[c], c);
  col_of_row_.resize(rows, -1);
  row_of_col_.resize(cols, -1);
}

void Matching::unmatch(int row, int col) {
  if (row < 0 || col < 0) return;
  col_of_row_[row] = -1;
  row_of_col_[col] = -1;
  --size_;
}

void Matching::set(int row, int col) {
  if (col_of_row_[row] == col) return;
  unmatch(row, col_of_row_[row]);
  unmatch(row_of_col_[col], col);
  col_of_row_[row] = col;
  row_of_col_[col] = row;
  ++size_;
}

namespace {

// One row on the current search path: the next column to try and the column
// through which the search went down from it.
struct PathFrame {
  int row;
  std::size_t next_col;
  int via_col;
};

// Scratch space of augment(). It is called once per row, so marking columns
// with a per-call stamp (instead of clearing a visited array each time) keeps
// a call proportional to what it explores. Kept per thread so that augment()
// needs no workspace argument.
struct SearchScratch {
  std::vector<unsigned> col_stamp;
  unsigned stamp = 0;
  std::vector<PathFrame> path;

  void begin(int cols) {
    if (col_stamp.size() < static_cast<std::size_t>(cols)) col_stamp.resize(cols, 0);
    if (++stamp == 0) {  // wrapped around: old stamps could collide
      std::fill(col_stamp.begin(), col_stamp.end(), 0);
      stamp = 1;
    }
    path.clear();
  }
  // Marks col as visited in this search; false if it already was.
  bool visit(int col) {
    if (col_stamp[col] == stamp) return false;
    col_stamp[col] = stamp;
    return true;
  }
};

thread_local SearchScratch search_scratch;

}  // namespace

bool augment(const BipartiteGraph& g, Matching& m, int row, const ColumnFilter& allowed,
             std::vector<int>* visited_rows, std::vector<int>* visited_cols) {
  if (m.rows() < g.rows() || m.cols() < g.cols) m.resize(std::max(m.rows(), g.rows()), std::max(m.cols(), g.cols));
  if (m.col_of_row(row) >= 0) throw std::invalid_argument("augment: row is already matched");
  if (visited_rows) visited_rows->assign(1, row);
  if (visited_cols) visited_cols->clear();

  auto usable = [&](int c) { return !allowed || allowed(c); };
  auto free_col_of = [&](int r) {
    for (int c : g.row_cols[r])
      if (m.row_of_col(c) < 0 && usable(c)) return c;
    return -1;
  };

  SearchScratch& s = search_scratch;
  s.begin(g.cols);
  s.path.push_back({row, 0, -1});
  int free_col = free_col_of(row);
  while (free_col < 0 && !s.path.empty()) {
    PathFrame& top = s.path.back();
    const std::vector<int>& cols = g.row_cols[top.row];
    while (top.next_col < cols.size() && !(usable(cols[top.next_col]) && s.visit(cols[top.next_col])))
      ++top.next_col;
    if (top.next_col == cols.size()) {
      s.path.pop_back();
      continue;
    }
    // Every usable column of this row is matched, or free_col_of would have found it.
    const int col = cols[top.next_col++];
    const int mate = m.row_of_col(col);
    top.via_col = col;
    if (visited_cols) visited_cols->push_back(col);
    if (visited_rows) visited_rows->push_back(mate);
    free_col = free_col_of(mate);
    s.path.push_back({mate, 0, -1});
  }
  if (free_col < 0) return false;

  // Flip the path: the deepest row takes the free column, every row above it
  // takes the column it went down through.
  m.set(s.path.back().row, free_col);
  for (std::size_t i = s.path.size() - 1; i-- > 0;) m.set(s.path[i].row, s.path[i].via_col);
  return true;
}

Matching maximum_matching(const BipartiteGraph& g, const ColumnFilter& allowed) {
  Matching m;
  m.resize(g.rows(), g.cols);
  // The columns of a failed search are all matched within the explored tree, so
  // no later augmenting path can pass through them: drop them for good.
  std::vector<char> exhausted(g.cols, 0);
  const ColumnFilter usable = [&](int c) { return !exhausted[c] && (!allowed || allowed(c)); };
  std::vector<int> visited_cols;
  for (int r = 0; r < g.rows(); ++r)
    if (!augment(g, m, r, usable, nullptr, &visited_cols))
      for (int c : visited_cols) exhausted[c] = 1;
  return m;
}

std::vector<std::vector<int>> strongly_connected_components(const std::vector<std::vector<int>>& successors) {
  // Tarjan's algorithm emits a component only once every component reachable
  // from it has been emitted, which is exactly the dependency order promised.
  const int n = static_cast<int>(successors.size());
  std::vector<int> index(n, -1), lowlink(n, 0);
  std::vector<char> on_stack(n, 0);
  std::vector<int> open_nodes;  // Tarjan's stack of nodes not yet in a component
  struct Call {
    int node;
    std::size_t next_successor;
  };
  std::vector<Call> calls;  // the explicit DFS recursion
  int next_index = 0;
  std::vector<std::vector<int>> components;

  auto enter = [&](int u) {
    index[u] = lowlink[u] = next_index++;
    open_nodes.push_back(u);
    on_stack[u] = 1;
    calls.push_back({u, 0});
  };

  for (int root = 0; root < n; ++root) {
    if (index[root] >= 0) continue;
    enter(root);
    while (!calls.empty()) {
      Call& call = calls.back();
      const int u = call.node;
      if (call.next_successor < successors[u].size()) {
        const int v = successors[u][call.next_successor++];
        if (index[v] < 0)
          enter(v);
        else if (on_stack[v])
          lowlink[u] = std::min(lowlink[u], index[v]);
        continue;
      }
      calls.pop_back();
      if (!calls.empty()) {
        const int parent = calls.back().node;
        lowlink[parent] = std::min(lowlink[parent], lowlink[u]);
      }
      if (lowlink[u] != index[u]) continue;
      std::vector<int>& component = components.emplace_back();
      int w;
      do {
        w = open_nodes.back();
        open_nodes.pop_back();
        on_stack[w] = 0;
        component.push_back(w);
      } while (w != u);
    }
  }
  return components;
}

namespace {

// Breadth-first search along alternating paths: from a node of side A to every
// neighbour on side B, from a B node to its mate on A (if matched). Returns the
// reached nodes of each side, sorted.
struct Reached {
  std::vector<int> a, b;
};

Reached alternating_reach(const std::vector<std::vector<int>>& neighbours_of_a, int b_count,
                          const std::function<int(int b)>& mate_of_b, const std::vector<int>& starts) {
  std::vector<char> a_seen(neighbours_of_a.size(), 0), b_seen(b_count, 0);
  Reached reached;
  for (int a : starts) {
    a_seen[a] = 1;
    reached.a.push_back(a);
  }
  for (std::size_t next = 0; next < reached.a.size(); ++next) {
    for (int b : neighbours_of_a[reached.a[next]]) {
      if (b_seen[b]) continue;
      b_seen[b] = 1;
      reached.b.push_back(b);
      const int mate = mate_of_b(b);
      if (mate < 0 || a_seen[mate]) continue;
      a_seen[mate] = 1;
      reached.a.push_back(mate);
    }
  }
  std::sort(reached.a.begin(), reached.a.end());
  std::sort(reached.b.begin(), reached.b.end());
  return reached;
}

}  // namespace

StructuralDefect structural_defect(const BipartiteGraph& g, const Matching& m) {
  if (m.rows() != g.rows() || m.cols() != g.cols)
    throw std::invalid_argument("structural_defect: matching and graph differ in size");
  std::vector<std::vector<int>> col_rows(g.cols);
  for (int r = 0; r < g.rows(); ++r)
    for (int c : g.row_cols[r]) col_rows[c].push_back(r);

  std::vector<int> unmatched_rows, unmatched_cols;
  for (int r = 0; r < g.rows(); ++r)
    if (m.col_of_row(r) < 0) unmatched_rows.push_back(r);
  for (int c = 0; c < g.cols; ++c)
    if (m.row_of_col(c) < 0) unmatched_cols.push_back(c);

  Reached over = alternating_reach(g.row_cols, g.cols, [&](int c) { return m.row_of_col(c); }, unmatched_rows);
  Reached under = alternating_reach(col_rows, g.rows(), [&](int r) { return m.col_of_row(r); }, unmatched_cols);
  return {std::move(over.a), std::move(over.b), std::move(under.b), std::move(under.a)};
}

namespace {

// The chains column -> derivative -> second derivative -> ..., numbered in the
// order of their base columns (the columns that are nobody's derivative).
struct DerivativeChains {
  std::vector<int> chain_of_col;
  std::vector<int> base_col_of_chain;
};

DerivativeChains derivative_chains(const std::vector<int>& col_derivative) {
  const int n = static_cast<int>(col_derivative.size());
  std::vector<char> is_derivative(n, 0);
  for (int d : col_derivative) {
    if (d < 0) continue;
    if (d >= n || is_derivative[d])
      throw std::invalid_argument("pantelides: a column must be the derivative of at most one existing column");
    is_derivative[d] = 1;
  }
  DerivativeChains chains;
  chains.chain_of_col.assign(n, -1);
  for (int c = 0; c < n; ++c) {
    if (is_derivative[c]) continue;
    const int chain = static_cast<int>(chains.base_col_of_chain.size());
    chains.base_col_of_chain.push_back(c);
    for (int x = c; x >= 0; x = col_derivative[x]) chains.chain_of_col[x] = chain;
  }
  // With unique antiderivatives, only a cycle can leave a column off every chain.
  for (int chain : chains.chain_of_col)
    if (chain < 0) throw std::invalid_argument("pantelides: col_derivative contains a cycle");
  return chains;
}

// Pantelides terminates iff every row can be matched to a distinct variable
// when a variable and its derivatives count as one; check that up front.
void require_matchable_with_merged_derivatives(const BipartiteGraph& g, const std::vector<int>& col_derivative) {
  const DerivativeChains chains = derivative_chains(col_derivative);
  BipartiteGraph merged;
  merged.cols = static_cast<int>(chains.base_col_of_chain.size());
  for (const std::vector<int>& cols : g.row_cols) {
    std::vector<int>& merged_cols = merged.row_cols.emplace_back();
    for (int c : cols) merged_cols.push_back(chains.chain_of_col[c]);
  }
  const Matching m = maximum_matching(merged);
  if (m.size() == merged.rows()) return;

  StructuralDefect defect = structural_defect(merged, m);
  // Chains are numbered in base column order, so the mapped lists stay sorted.
  for (std::vector<int>* cols : {&defect.overdetermined_cols, &defect.underdetermined_cols})
    for (int& c : *cols) c = chains.base_col_of_chain[c];
  throw StructurallySingular("structurally singular", std::move(defect));
}

// Runs a hook that must append exactly one element and return its index.
int appended_index(const std::function<int(int)>& hook, int argument, int expected, const char* name) {
  const int index = hook(argument);
  if (index != expected) throw std::logic_error(std::string("pantelides: ") + name + " must return the index it appended");
  return index;
}

}  // namespace

PantelidesResult pantelides(BipartiteGraph& g, std::vector<int> col_derivative, const PantelidesHooks& hooks,
                            int max_rounds) {
  if (static_cast<int>(col_derivative.size()) != g.cols)
    throw std::invalid_argument("pantelides: col_derivative must have one entry per column");
  require_matchable_with_merged_derivatives(g, col_derivative);

  const int original_rows = g.rows();
  std::vector<int> row_derivative(original_rows, -1);
  Matching m;
  m.resize(g.rows(), g.cols);
  const ColumnFilter highest = [&](int c) { return col_derivative[c] < 0; };
  std::vector<int> rows_visited, cols_visited;
  int differentiations = 0;

  // Rows appended by differentiation are handled through their original row.
  for (int k = 0; k < original_rows; ++k) {
    int row = k;
    for (int rounds = 0; !augment(g, m, row, highest, &rows_visited, &cols_visited); ++rounds) {
      if (rounds >= max_rounds) {
        std::sort(rows_visited.begin(), rows_visited.end());
        std::sort(cols_visited.begin(), cols_visited.end());
        throw StructurallySingular(
            "index reduction needs more than " + std::to_string(max_rounds) + " differentiations of one equation",
            {rows_visited, cols_visited, {}, {}});
      }
      // Columns first, so that every row to differentiate finds the derivatives
      // of all its columns (its other columns are lower-order ones already).
      for (int c : cols_visited) {
        col_derivative[c] = appended_index(hooks.derivative_col, c, g.cols, "derivative_col");
        col_derivative.push_back(-1);
      }
      for (int r : rows_visited) {
        row_derivative[r] = appended_index(hooks.differentiate_row, r, g.rows(), "differentiate_row");
        row_derivative.push_back(-1);
      }
      differentiations += static_cast<int>(rows_visited.size());
      m.resize(g.rows(), g.cols);
      // The differentiated pairs match again: der(v) is solved from the
      // derivative of the row that solved v.
      for (int c : cols_visited) m.set(row_derivative[m.row_of_col(c)], col_derivative[c]);
      row = row_derivative[row];
    }
  }

  PantelidesResult result;
  result.matching.resize(g.rows(), g.cols);
  for (int r = 0; r < g.rows(); ++r)
    if (row_derivative[r] < 0 && m.col_of_row(r) >= 0) result.matching.set(r, m.col_of_row(r));
  result.row_derivative = std::move(row_derivative);
  result.col_derivative = std::move(col_derivative);
  result.differentiations = differentiations;
  return result;
}

}  // namespace lever
