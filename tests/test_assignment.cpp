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

// Before the costs were checked, a NaN or infinite entry left the augmenting-path search
// with no column to take, and it looped for ever (a hang here, not a failure).
TEST_CASE("assignment refuses non-finite costs instead of looping", "[assignment]") {
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    for (const auto& [rows, cols] : {std::pair{3, 3}, std::pair{2, 4}, std::pair{4, 2}}) {
      Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(rows, cols, 1.0);
      cost(rows - 1, 0) = bad;
      CHECK_THROWS_AS(min_cost_assignment(cost), std::invalid_argument);
      cost.row(rows - 1).setConstant(bad);  // a whole row with nothing to take
      CHECK_THROWS_AS(min_cost_assignment(cost), std::invalid_argument);
    }
  }
}

// Costs near the largest double: the potentials of the unscaled method overflowed to
// infinity and the search looped for ever on some of these matrices.
TEST_CASE("assignment is optimal on costs near the largest double", "[assignment]") {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> level(-8, 8);
  for (int trial = 0; trial < 200; ++trial) {
    const int rows = 2 + trial % 4, cols = 2 + (trial / 4) % 4;
    Eigen::MatrixXd units(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) units(i, j) = level(rng);
    const Eigen::MatrixXd cost = 2.2e307 * units;  // |entries| up to 1.76e308
    const std::vector<int> column_of_row = min_cost_assignment(cost);
    REQUIRE(static_cast<int>(column_of_row.size()) == rows);
    // Against brute force on the unit matrix: the same assignment must be optimal there.
    INFO("rows " << rows << " cols " << cols);
    CHECK(assignment_cost(units, column_of_row) == brute_force_cost(units));
  }
}
