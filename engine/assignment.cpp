#include "assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace isopart {
namespace {

// rows <= columns, every cost finite and at most about 1 in magnitude (so that no potential
// overflows). Classic potentials formulation: 1-based arrays, column 0 is the virtual start
// of each augmenting path. Each step of the path search visits a column it has not visited
// before, so the search ends within m steps; a step that finds no column (only possible
// if round-off left no finite reduced cost) is an error, never a loop.
std::vector<int> assign_rows_to_columns(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  constexpr double infinity = std::numeric_limits<double>::infinity();
  // The path search reads whole rows: a row-major copy, 1-based columns (column 0 unused).
  std::vector<double> by_row(static_cast<std::size_t>(n) * (m + 1));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) by_row[static_cast<std::size_t>(i) * (m + 1) + j + 1] = cost(i, j);
  std::vector<double> u(n + 1, 0), v(m + 1, 0), min_reduced(m + 1);
  std::vector<int> row_of_column(m + 1, 0), way(m + 1, 0);
  std::vector<char> visited(m + 1);
  for (int i = 1; i <= n; ++i) {
    row_of_column[0] = i;
    int j0 = 0;
    std::fill(min_reduced.begin(), min_reduced.end(), infinity);
    std::fill(visited.begin(), visited.end(), 0);
    do {
      visited[j0] = 1;
      const int i0 = row_of_column[j0];
      const double* row = &by_row[static_cast<std::size_t>(i0 - 1) * (m + 1)];
      const double u0 = u[i0];
      double delta = infinity;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (visited[j]) continue;
        const double reduced = row[j] - u0 - v[j];
        if (reduced < min_reduced[j]) min_reduced[j] = reduced, way[j] = j0;
        if (min_reduced[j] < delta) delta = min_reduced[j], j1 = j;
      }
      if (j1 == 0)
        throw std::invalid_argument("assignment: no augmenting path (non-finite reduced costs)");
      for (int j = 0; j <= m; ++j) {
        if (visited[j]) {
          u[row_of_column[j]] += delta;
          v[j] -= delta;
        } else {
          min_reduced[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of_column[j0] != 0);
    do {  // flip the augmenting path
      const int j1 = way[j0];
      row_of_column[j0] = row_of_column[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> column_of_row(n, -1);
  for (int j = 1; j <= m; ++j)
    if (row_of_column[j] != 0) column_of_row[row_of_column[j] - 1] = j - 1;
  return column_of_row;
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
  const Eigen::MatrixXd scaled =
      largest > 1 ? Eigen::MatrixXd(std::ldexp(1.0, -(std::ilogb(largest) + 1)) * cost) : cost;
  if (scaled.rows() <= scaled.cols()) return assign_rows_to_columns(scaled);
  const std::vector<int> row_of_column = assign_rows_to_columns(scaled.transpose());
  std::vector<int> column_of_row(cost.rows(), -1);
  for (int j = 0; j < static_cast<int>(row_of_column.size()); ++j)
    column_of_row[row_of_column[j]] = j;
  return column_of_row;
}

double assignment_cost(const Eigen::MatrixXd& cost, const std::vector<int>& column_of_row) {
  double total = 0;
  for (int i = 0; i < static_cast<int>(column_of_row.size()); ++i)
    if (column_of_row[i] >= 0) total += cost(i, column_of_row[i]);
  return total;
}

}  // namespace isopart
