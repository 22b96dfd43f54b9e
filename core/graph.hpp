// Structural analysis on plain integer graphs: bipartite matching, strongly
// connected components, Dulmage-Mendelsohn defects and Pantelides index
// reduction. Rows are equations and columns are variables, but nothing here
// knows about expressions; the caller maps indices to equations and variables.
//
// Everything is iterative (explicit stacks), so chains of 10^5 nodes are fine.
#pragma once
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lever {

// Incidence of equations (rows) on variables (columns).
struct BipartiteGraph {
  std::vector<std::vector<int>> row_cols;  // columns of each row, each in [0, cols)
  int cols = 0;

  int rows() const { return static_cast<int>(row_cols.size()); }
  int add_row(std::vector<int> cols);  // returns the new row's index
  int add_col();                       // returns the new column's index
};

// A one-to-one pairing of rows and columns; -1 means unmatched.
class Matching {
 public:
  // Grows or shrinks to the given sizes; pairs that still fit are kept.
  void resize(int rows, int cols);
  int rows() const { return static_cast<int>(col_of_row_.size()); }
  int cols() const { return static_cast<int>(row_of_col_.size()); }

  int col_of_row(int row) const { return col_of_row_[row]; }
  int row_of_col(int col) const { return row_of_col_[col]; }
  int size() const { return size_; }  // number of matched pairs

  // Pairs row with col; their previous partners (if any) become unmatched.
  void set(int row, int col);

 private:
  void unmatch(int row, int col);  // clears the pair (row, col); no-op if either is -1

  std::vector<int> col_of_row_;
  std::vector<int> row_of_col_;
  int size_ = 0;
};

// Column filter for the searches below; an empty function allows every column.
using ColumnFilter = std::function<bool(int col)>;

// Looks for an augmenting path from the unmatched `row` that uses only allowed
// columns (a free column of the row itself is tried first). On success the path
// is applied to m and true is returned. On failure m is unchanged, false is
// returned, and visited_rows / visited_cols (either may be null) hold the whole
// alternating tree that was explored: `row` plus the mates of the visited
// columns, and every allowed column adjacent to those rows. These are the
// "coloured" sets of Pantelides. m is grown to the size of g if it is smaller.
// Throws std::invalid_argument if `row` is already matched.
bool augment(const BipartiteGraph& g, Matching& m, int row, const ColumnFilter& allowed,
             std::vector<int>* visited_rows, std::vector<int>* visited_cols);

// A maximum matching of g restricted to the allowed columns.
Matching maximum_matching(const BipartiteGraph& g, const ColumnFilter& allowed = {});

// Strongly connected components of the directed graph with nodes
// 0..successors.size()-1 and edges u -> v for every v in successors[u].
//
// Orientation: read u -> v as "u depends on v". The components are returned in
// evaluation order: for every edge u -> v, v's component comes before u's, or
// both are in the same component. Nodes inside a component are in no
// particular order.
std::vector<std::vector<int>> strongly_connected_components(const std::vector<std::vector<int>>& successors);

// Coarse Dulmage-Mendelsohn decomposition of a graph under a maximum matching.
// All lists are sorted ascending.
struct StructuralDefect {
  // Reached from unmatched rows by alternating paths (row -> any of its
  // columns -> that column's mate -> ...): too many equations for these columns.
  std::vector<int> overdetermined_rows, overdetermined_cols;
  // Reached from unmatched columns (column -> any row containing it -> that
  // row's mate -> ...): too few equations for these columns.
  std::vector<int> underdetermined_rows, underdetermined_cols;
};

// m must be a maximum matching of g (same sizes); throws std::invalid_argument
// if the sizes differ.
StructuralDefect structural_defect(const BipartiteGraph& g, const Matching& m);

// Thrown when the equations cannot be matched to distinct variables even when
// a variable and all its derivatives count as one.
class StructurallySingular : public std::runtime_error {
 public:
  StructurallySingular(const std::string& message, StructuralDefect defect)
      : std::runtime_error(message), defect_(std::move(defect)) {}
  const StructuralDefect& defect() const { return defect_; }

 private:
  StructuralDefect defect_;
};

struct PantelidesResult {
  // Matching of the final, highest-order system: every row that was not
  // differentiated further is paired with a highest-derivative column
  // (col_derivative == -1). Differentiated rows and lower-order columns are
  // unmatched.
  Matching matching;
  std::vector<int> row_derivative;  // per row of the final graph: row of its derivative, or -1
  std::vector<int> col_derivative;  // per column of the final graph: column of its derivative, or -1
  int differentiations = 0;         // number of rows created by differentiation
};

// How pantelides() extends the graph; the caller does the symbolic work and
// keeps its own record of which column is whose derivative.
struct PantelidesHooks {
  // Appends the column for der(col) with g.add_col() and returns its index.
  std::function<int(int col)> derivative_col;
  // Appends the time derivative of `row` with g.add_row(...) and returns its
  // index. When this is called, every column of `row` already has its
  // derivative column (derivative_col has been called for those that lacked one).
  std::function<int(int row)> differentiate_row;
};

// Pantelides' index reduction (Pantelides 1988). col_derivative (size g.cols)
// gives, for each column, the column of its derivative if the equations already
// contain it, else -1. Columns without a derivative are the highest derivatives
// and the only ones matched. Rows are differentiated until every original row
// (or its last derivative) is matched.
//
// Throws StructurallySingular
//  - before any differentiation, if the rows have no perfect matching when each
//    column is merged with all its derivatives; the defect names the rows and
//    the base columns (the ones that are no column's derivative);
//  - if one row would need more than max_rounds differentiations; the defect's
//    overdetermined sets then hold the rows and columns of the last failed search.
// Throws std::invalid_argument if col_derivative has the wrong size, gives a
// column two antiderivatives, or forms a cycle; std::logic_error if a hook does
// not return the index it appended.
PantelidesResult pantelides(BipartiteGraph& g, std::vector<int> col_derivative, const PantelidesHooks& hooks,
                            int max_rounds);

}  // namespace lever
