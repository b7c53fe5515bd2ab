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

namespace {

// An assignment of every row of the smaller side is optimal iff its residual graph has no
// negative cycle (flow optimality). Nodes: rows, columns, and one sink joined to every
// column (free column -> sink and sink -> assigned column at cost 0); row -> column at
// c_ij off the assignment, column -> row at -c_ij on it. Bellman-Ford from a virtual
// source at distance 0 to every node: a relaxation still possible after |nodes| rounds
// (by more than `tolerance`) is a negative cycle.
bool has_no_negative_cycle(const Eigen::MatrixXd& cost, const std::vector<int>& column_of_row,
                           double tolerance) {
  const bool rows_smaller = cost.rows() <= cost.cols();
  const Eigen::MatrixXd c = rows_smaller ? cost : Eigen::MatrixXd(cost.transpose());
  std::vector<int> assigned(c.rows(), -1);  // column of each row of c
  if (rows_smaller) {
    assigned = column_of_row;
  } else {
    for (int i = 0; i < static_cast<int>(column_of_row.size()); ++i)
      if (column_of_row[i] >= 0) assigned[column_of_row[i]] = i;
  }
  const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
  std::vector<char> column_used(m, 0);
  for (int j : assigned) column_used[j] = 1;
  struct Arc {
    int from, to;
    double cost;
  };
  std::vector<Arc> arcs;
  const int sink = n + m;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j)
      arcs.push_back(assigned[i] == j ? Arc{n + j, i, -c(i, j)} : Arc{i, n + j, c(i, j)});
  for (int j = 0; j < m; ++j)
    arcs.push_back(column_used[j] ? Arc{sink, n + j, 0.0} : Arc{n + j, sink, 0.0});
  std::vector<double> distance(n + m + 1, 0.0);
  for (int round = 0; round <= n + m + 1; ++round) {
    bool relaxed = false;
    for (const Arc& a : arcs)
      if (distance[a.from] + a.cost < distance[a.to] - tolerance) {
        distance[a.to] = distance[a.from] + a.cost;
        relaxed = true;
      }
    if (!relaxed) return true;
  }
  return false;
}

bool is_complete_injection(const Eigen::MatrixXd& cost, const std::vector<int>& column_of_row) {
  if (static_cast<int>(column_of_row.size()) != cost.rows()) return false;
  std::vector<int> used;
  for (int c : column_of_row) {
    if (c < -1 || c >= cost.cols()) return false;
    if (c >= 0) used.push_back(c);
  }
  std::sort(used.begin(), used.end());
  return static_cast<int>(used.size()) == std::min(cost.rows(), cost.cols()) &&
         std::adjacent_find(used.begin(), used.end()) == used.end();
}

}  // namespace

// The initialisation (column reduction and reduction transfer on square matrices,
// augmenting row reduction on all) leaves rows for the path search in different ways with
// ties and negative costs: every shape, both orientations, many ties, mixed signs.
TEST_CASE("assignment is optimal with ties and costs of mixed sign", "[assignment]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> signed_uniform(-5, 5);
  std::uniform_int_distribution<int> signed_small(-2, 2);
  for (int trial = 0; trial < 180; ++trial) {
    const int rows = 1 + trial % 6, cols = 1 + (trial / 6) % 6;
    const int kind = (trial / 36) % 5;  // reals, small integers, constant, rank one, one row
    Eigen::MatrixXd cost(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) {
        switch (kind) {
          case 0:
            cost(i, j) = signed_uniform(rng);
            break;
          case 1:
            cost(i, j) = signed_small(rng);
            break;
          case 2:
            cost(i, j) = -3;
            break;
          case 3:
            cost(i, j) = (i - 2) * (j - 1);
            break;
          default:
            cost(i, j) = i == 0 ? signed_small(rng) : 0;
            break;
        }
      }
    const std::vector<int> column_of_row = min_cost_assignment(cost);
    INFO("rows " << rows << " cols " << cols << " kind " << kind);
    REQUIRE(is_complete_injection(cost, column_of_row));
    CHECK(assignment_cost(cost, column_of_row) == Approx(brute_force_cost(cost)));
  }
}

// Sizes of the dense stage (tens to a few hundred), too large for brute force: optimality
// by the residual-graph certificate, square and rectangular both ways, continuous costs
// (as in the dense stage), integers with many ties, and mixed signs.
TEST_CASE("assignment is optimal at dense-stage sizes (no negative residual cycle)",
          "[assignment]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(0, 1), signed_uniform(-1, 1);
  std::uniform_int_distribution<int> ties(0, 3);
  const std::vector<std::pair<int, int>> sizes = {{40, 40}, {60, 45}, {45, 60},  {80, 80},
                                                  {30, 90}, {90, 30}, {120, 118}};
  for (const auto& [rows, cols] : sizes)
    for (int kind = 0; kind < 3; ++kind) {
      Eigen::MatrixXd cost(rows, cols);
      for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j)
          cost(i, j) = kind == 0 ? uniform(rng) : kind == 1 ? ties(rng) : signed_uniform(rng);
      const std::vector<int> column_of_row = min_cost_assignment(cost);
      INFO("rows " << rows << " cols " << cols << " kind " << kind);
      REQUIRE(is_complete_injection(cost, column_of_row));
      CHECK(has_no_negative_cycle(cost, column_of_row, 1e-9));
      // The certificate itself can fail: swapping two rows' columns of an optimal
      // assignment with distinct costs leaves a negative cycle.
      if (kind != 1) {
        std::vector<int> worse = column_of_row;
        int a = -1, b = -1;
        for (int i = 0; i < rows && b < 0; ++i)
          if (worse[i] >= 0) (a < 0 ? a : b) = i;
        const double before = cost(a, worse[a]) + cost(b, worse[b]);
        const double after = cost(a, worse[b]) + cost(b, worse[a]);
        if (after > before + 1e-6) {
          std::swap(worse[a], worse[b]);
          CHECK_FALSE(has_no_negative_cycle(cost, worse, 1e-9));
        }
      }
    }
}
