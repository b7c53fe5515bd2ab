#include "assignment.hpp"

#include <limits>

namespace isopart {
namespace {

// rows <= columns. Classic potentials formulation: 1-based arrays, column 0 is the
// virtual start of each augmenting path.
std::vector<int> assign_rows_to_columns(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  constexpr double infinity = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(m + 1, 0);
  std::vector<int> row_of_column(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    row_of_column[0] = i;
    int j0 = 0;
    std::vector<double> min_reduced(m + 1, infinity);
    std::vector<bool> visited(m + 1, false);
    do {
      visited[j0] = true;
      const int i0 = row_of_column[j0];
      double delta = infinity;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (visited[j]) continue;
        const double reduced = cost(i0 - 1, j - 1) - u[i0] - v[j];
        if (reduced < min_reduced[j]) min_reduced[j] = reduced, way[j] = j0;
        if (min_reduced[j] < delta) delta = min_reduced[j], j1 = j;
      }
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
  if (cost.rows() <= cost.cols()) return assign_rows_to_columns(cost);
  const std::vector<int> row_of_column = assign_rows_to_columns(cost.transpose());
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
