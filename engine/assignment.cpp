#include "assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace isopart {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// The problem with rows <= columns, scaled, one row contiguous (every phase reads rows).
struct RowMajorCosts {
  int rows = 0, columns = 0;
  std::vector<double> values;
  const double* row(int i) const { return &values[static_cast<std::size_t>(i) * columns]; }
};

// Jonker & Volgenant's dual state. Row potentials stay implicit: u_i = min_j (c_ij - v_j),
// attained at the assigned column of every assigned row. A column without a row keeps
// v_j = 0 and no v_j is positive when rows < columns: the optimality conditions of the
// rectangular problem (a column left out has the largest potential).
struct AssignmentState {
  std::vector<int> column_of_row, row_of_column;  // -1: none
  std::vector<double> v;                          // column potentials
  std::vector<int> free_rows;
};

// Square problems only (a column reduction would give left-out columns nonzero v_j).
// Column reduction: v_j = min_i c_ij, each column offered to its cheapest row, a row
// offered several keeping its cheapest. Reduction transfer: a row assigned by this pass
// and no other hands its slack to its column, v_j -= min over other columns of c_ik - v_k.
void reduce_columns(const RowMajorCosts& c, AssignmentState& state) {
  const int n = c.rows;
  std::vector<double>& v = state.v;
  std::vector<int> cheapest_row(n, 0), offers(n, 0);
  std::copy(c.row(0), c.row(0) + n, v.begin());
  for (int i = 1; i < n; ++i) {  // by rows: each pass is one contiguous sweep
    const double* row = c.row(i);
    for (int j = 0; j < n; ++j)
      if (row[j] < v[j]) v[j] = row[j], cheapest_row[j] = i;
  }
  for (int j = n - 1; j >= 0; --j) {
    const int i = cheapest_row[j];
    if (++offers[i] == 1) {
      state.column_of_row[i] = j, state.row_of_column[j] = i;
    } else if (v[j] < v[state.column_of_row[i]]) {
      state.row_of_column[state.column_of_row[i]] = -1;
      state.column_of_row[i] = j, state.row_of_column[j] = i;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (offers[i] == 0) {
      state.free_rows.push_back(i);
    } else if (offers[i] == 1) {
      const int own = state.column_of_row[i];
      const double* row = c.row(i);
      double slack = infinity;
      for (int j = 0; j < n; ++j)
        if (j != own) slack = std::min(slack, row[j] - v[j]);
      if (slack < infinity) v[own] -= slack;
    }
  }
}

// Augmenting row reduction: a free row takes its cheapest column j1 and lowers v_j1 to its
// second-cheapest reduced cost; the row it displaces is free again and, when v_j1 moved,
// tries at once. Lowering v_j1 keeps every assigned row at its minimum and no v_j positive.
// A heuristic start for the exact phase below: one pass (Jonker & Volgenant run two), cut
// off after as many steps as rows past its queue. On the dense stage's flat costs a
// displaced row mostly displaces another, and longer passes cost more than the path search
// they save (measured on 400 matrices of one query, CPU time per solve: 27-28 us for this,
// 29 us with two such passes, 37 us with two passes of four times the rows, 36 us without).
void reduce_rows(const RowMajorCosts& c, AssignmentState& state) {
  const int m = c.columns;
  std::vector<double>& v = state.v;
  std::vector<int> queue;
  queue.swap(state.free_rows);
  std::size_t next = 0;
  long steps_left = c.rows + static_cast<long>(queue.size());
  while (next < queue.size()) {
    if (--steps_left < 0) {  // out of budget: the rest waits for the path search
      state.free_rows.insert(state.free_rows.end(), queue.begin() + next, queue.end());
      break;
    }
    const int i = queue[next++];
    const double* row = c.row(i);
    double first = row[0] - v[0], second = infinity;
    int j1 = 0, j2 = -1;
    for (int j = 1; j < m; ++j) {
      const double reduced = row[j] - v[j];
      if (reduced < second) {
        if (reduced >= first) {
          second = reduced, j2 = j;
        } else {
          second = first, j2 = j1;
          first = reduced, j1 = j;
        }
      }
    }
    int displaced = state.row_of_column[j1];
    const bool strict = j2 >= 0 && first < second;  // j2 < 0: a single column
    if (strict) {
      v[j1] -= second - first;
    } else if (displaced >= 0 && j2 >= 0) {  // a tie: take the other column unchanged
      j1 = j2;
      displaced = state.row_of_column[j1];
    }
    state.column_of_row[i] = j1, state.row_of_column[j1] = i;
    if (displaced >= 0) {
      state.column_of_row[displaced] = -1;
      if (strict)
        queue[--next] = displaced;  // retry now, in the slot just read
      else
        state.free_rows.push_back(displaced);
    }
  }
}

// Shortest augmenting paths (Dijkstra on reduced costs c_ij - u_i - v_j >= 0) from each
// free row. The columns sit in one list split into done | at the current distance | to do,
// so a step scans only the columns still to do; the search stops at the first column
// without a row at the current distance, and only the done columns' potentials move.
void augment_shortest_paths(const RowMajorCosts& c, AssignmentState& state) {
  const int m = c.columns;
  std::vector<double>& v = state.v;
  std::vector<double> distance(m);
  std::vector<int> predecessor(m), columns(m);
  for (const int start : state.free_rows) {
    const double* start_row = c.row(start);
    for (int j = 0; j < m; ++j) {
      distance[j] = start_row[j] - v[j];
      predecessor[j] = start;
      columns[j] = j;
    }
    // columns[0, done) are done, [done, frontier) at the distance `closest`, the rest to do.
    int done = 0, frontier = 0, finished_before = 0, end_of_path = -1;
    double closest = 0;
    while (end_of_path < 0) {
      if (frontier == done) {  // next distance: gather the to-do columns at the minimum
        finished_before = done;
        closest = infinity;
        for (int k = done; k < m; ++k) {
          const int j = columns[k];
          const double d = distance[j];
          if (d <= closest) {
            if (d < closest) frontier = done, closest = d;
            columns[k] = columns[frontier], columns[frontier++] = j;
          }
        }
        if (closest == infinity)
          throw std::invalid_argument("assignment: no augmenting path (non-finite reduced costs)");
        for (int k = done; k < frontier; ++k)
          if (state.row_of_column[columns[k]] < 0) {
            end_of_path = columns[k];
            break;
          }
        if (end_of_path >= 0) break;
      }
      // Scan one column at the current distance through its row.
      const int j1 = columns[done++];
      const int i = state.row_of_column[j1];
      const double* row = c.row(i);
      const double shift = row[j1] - v[j1] - closest;
      for (int k = frontier; k < m; ++k) {
        const int j = columns[k];
        const double reduced = row[j] - v[j] - shift;
        if (reduced < distance[j]) {
          predecessor[j] = i;
          distance[j] = reduced;
          if (reduced == closest) {
            if (state.row_of_column[j] < 0) {
              end_of_path = j;
              break;
            }
            columns[k] = columns[frontier], columns[frontier++] = j;
          }
        }
      }
    }
    // Potentials of the columns finished before the last distance step (the others are at
    // distance `closest` and would not move), then the flip along the path.
    for (int k = 0; k < finished_before; ++k) {
      const int j = columns[k];
      v[j] += distance[j] - closest;
    }
    for (int j = end_of_path;;) {
      const int i = predecessor[j];
      state.row_of_column[j] = i;
      const int previous = state.column_of_row[i];
      state.column_of_row[i] = j;
      if (i == start) break;
      j = previous;
    }
  }
}

// rows <= columns, every cost finite and at most about 1 in magnitude (so that no
// potential overflows).
std::vector<int> assign_rows_to_columns(const RowMajorCosts& c) {
  AssignmentState state;
  state.column_of_row.assign(c.rows, -1);
  state.row_of_column.assign(c.columns, -1);
  state.v.assign(c.columns, 0);
  if (c.rows == c.columns) {
    reduce_columns(c, state);
  } else {
    for (int i = 0; i < c.rows; ++i) state.free_rows.push_back(i);
  }
  reduce_rows(c, state);
  augment_shortest_paths(c, state);
  return state.column_of_row;
}

}  // namespace

std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost) {
  if (cost.rows() == 0 || cost.cols() == 0) return std::vector<int>(cost.rows(), -1);
  // NaN compares false and infinity never shrinks: either would leave the path search with
  // no column to take.
  if (!cost.allFinite()) throw std::invalid_argument("assignment: non-finite cost (NaN or inf)");
  // Scaling every cost by one positive factor keeps the optimal assignment; a power of two
  // keeps the costs exact, and bounds them by 1 so that the potentials cannot overflow.
  const double largest = cost.cwiseAbs().maxCoeff();
  const double scale = largest > 1 ? std::ldexp(1.0, -(std::ilogb(largest) + 1)) : 1.0;
  // One copy, scaled, with the smaller side as rows: a row of the transposed problem is a
  // column of `cost`, contiguous already.
  const bool transposed = cost.rows() > cost.cols();
  RowMajorCosts c;
  c.rows = static_cast<int>(std::min(cost.rows(), cost.cols()));
  c.columns = static_cast<int>(std::max(cost.rows(), cost.cols()));
  c.values.resize(static_cast<std::size_t>(c.rows) * c.columns);
  double* out = c.values.data();
  if (transposed) {
    for (int i = 0; i < c.rows; ++i)
      for (int j = 0; j < c.columns; ++j) *out++ = scale * cost(j, i);
  } else {
    for (int i = 0; i < c.rows; ++i)
      for (int j = 0; j < c.columns; ++j) *out++ = scale * cost(i, j);
  }
  const std::vector<int> assigned = assign_rows_to_columns(c);
  if (!transposed) return assigned;
  std::vector<int> column_of_row(cost.rows(), -1);
  for (int j = 0; j < c.rows; ++j) column_of_row[assigned[j]] = j;
  return column_of_row;
}

double assignment_cost(const Eigen::MatrixXd& cost, const std::vector<int>& column_of_row) {
  double total = 0;
  for (int i = 0; i < static_cast<int>(column_of_row.size()); ++i)
    if (column_of_row[i] >= 0) total += cost(i, column_of_row[i]);
  return total;
}

}  // namespace isopart
