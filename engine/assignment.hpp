// Exact minimum-cost rectangular assignment (Jonker & Volgenant 1987: column reduction and
// reduction transfer on square problems, augmenting row reduction, then shortest augmenting
// paths with potentials, O(n^2 m)): every row of the smaller side is matched.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace isopart {

// column_of_row[i] = column assigned to row i, or -1 when there are more rows than
// columns and row i is left out (the paper's virtual vertices). Minimises the summed cost.
std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost);

double assignment_cost(const Eigen::MatrixXd& cost, const std::vector<int>& column_of_row);

}  // namespace isopart
