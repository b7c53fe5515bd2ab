// Rectangular assignment against exhaustive enumeration.
#include <algorithm>
#include <catch2/catch.hpp>
#include <numeric>
#include <random>

#include "assignment.hpp"

using namespace isopart;

namespace {

// Minimum over all injective maps of the smaller side into the larger.
double brute_force_cost(const Eigen::MatrixXd& cost) {
  const bool rows_smaller = cost.rows() <= cost.cols();
  const Eigen::MatrixXd c = rows_smaller ? cost : Eigen::MatrixXd(cost.transpose());
  std::vector<int> columns(c.cols());
  std::iota(columns.begin(), columns.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {  // every permutation; its first rows() entries are an injective map
    double total = 0;
    for (int i = 0; i < c.rows(); ++i) total += c(i, columns[i]);
    best = std::min(best, total);
  } while (std::next_permutation(columns.begin(), columns.end()));
  return best;
}

}  // namespace

TEST_CASE("assignment is optimal on small square and rectangular matrices", "[assignment]") {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uniform(0, 10);
  std::uniform_int_distribution<int> small(0, 2);
  for (int trial = 0; trial < 60; ++trial) {
    const int rows = 1 + trial % 6, cols = 1 + (trial / 6) % 6;
    Eigen::MatrixXd cost(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) cost(i, j) = trial % 2 ? uniform(rng) : small(rng);
    const std::vector<int> column_of_row = min_cost_assignment(cost);
    REQUIRE(static_cast<int>(column_of_row.size()) == rows);
    std::vector<int> used;
    for (int c : column_of_row)
      if (c >= 0) used.push_back(c);
    CHECK(static_cast<int>(used.size()) == std::min(rows, cols));  // smaller side all matched
    std::sort(used.begin(), used.end());
    CHECK(std::adjacent_find(used.begin(), used.end()) == used.end());  // injective
    INFO("rows " << rows << " cols " << cols);
    CHECK(assignment_cost(cost, column_of_row) == Approx(brute_force_cost(cost)));
  }
}
