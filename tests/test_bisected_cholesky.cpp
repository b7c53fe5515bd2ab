// BisectedCholesky and its two orders against their contracts: the order is a permutation
// whose two halves share no entry of the pattern, it is the same when made on several
// threads at once, and the bisected solve of k right-hand sides at once equals Eigen's own
// sparse LDL^T solve of each (a reference with its own fill-reducing order).
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <catch2/catch.hpp>
#include <thread>
#include <vector>

#include "bisected_cholesky.hpp"
#include "heat_operators.hpp"
#include "primitive_meshes.hpp"

using namespace isopart;

namespace {

// Every vertex has one place; no entry couples a vertex of the first half to one of the
// second; the separator is what remains.
void check_bisection(const Eigen::SparseMatrix<double>& pattern, const BisectionOrder& order) {
  const int n = static_cast<int>(pattern.rows());
  REQUIRE(static_cast<int>(order.new_index.size()) == n);
  std::vector<int> seen(n, 0);
  for (int place : order.new_index) {
    REQUIRE(place >= 0);
    REQUIRE(place < n);
    ++seen[place];
  }
  CHECK(std::all_of(seen.begin(), seen.end(), [](int count) { return count == 1; }));
  CHECK(0 < order.first_end);
  CHECK(order.first_end < order.second_end);
  CHECK(order.second_end < n);
  const auto half = [&](int v) {
    const int place = order.new_index[v];
    return place < order.first_end ? 0 : place < order.second_end ? 1 : 2;
  };
  int coupled = 0;
  for (int j = 0; j < n; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(pattern, j); it; ++it)
      coupled += (half(j) == 0 && half(it.row()) == 1) || (half(j) == 1 && half(it.row()) == 0);
  CHECK(coupled == 0);
}

}  // namespace

TEST_CASE("bisected orders split a mesh operator into two uncoupled halves and a separator",
          "[cholesky]") {
  // A sphere, a long ellipsoid (a limb's shape) and a disc (a border).
  Mesh ellipsoid = icosphere(4);
  for (auto& p : ellipsoid.positions) p.x() *= 4;
  for (const Mesh& mesh : {icosphere(4), ellipsoid, flat_disc(1.0, 30)}) {
    const HeatOperators operators = heat_method_operators(mesh);
    INFO("vertices " << mesh.vertex_count());
    const BisectionOrder metis = bisection_order(operators.laplacian, mesh.positions);
    const BisectionOrder geometric = geometric_bisection_order(operators.laplacian, mesh.positions);
    check_bisection(operators.laplacian, metis);
    check_bisection(operators.laplacian, geometric);
    CHECK(metis.new_index != geometric.new_index);  // METIS's separator, not the fallback
  }
}

TEST_CASE("bisection orders made on several threads at once equal one made alone", "[cholesky]") {
  const Mesh mesh = icosphere(4);
  const HeatOperators operators = heat_method_operators(mesh);
  const BisectionOrder alone = bisection_order(operators.laplacian, mesh.positions);
  std::vector<BisectionOrder> orders(4);
  std::vector<std::thread> threads;
  for (BisectionOrder& order : orders)
    threads.emplace_back([&] { order = bisection_order(operators.laplacian, mesh.positions); });
  for (std::thread& thread : threads) thread.join();
  for (const BisectionOrder& order : orders) {
    CHECK(order.new_index == alone.new_index);
    CHECK(order.first_end == alone.first_end);
    CHECK(order.second_end == alone.second_end);
  }
}

TEST_CASE("the bisected solve of k right-hand sides equals a sparse LDL^T solve of each",
          "[cholesky]") {
  const Mesh mesh = icosphere(4);
  const HeatOperators operators = heat_method_operators(mesh);
  const Eigen::SparseMatrix<double>& matrix = operators.heat;
  const int n = static_cast<int>(matrix.rows());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> reference(matrix);
  REQUIRE(reference.info() == Eigen::Success);
  for (const BisectionOrder& order :
       {bisection_order(operators.laplacian, mesh.positions),
        geometric_bisection_order(operators.laplacian, mesh.positions)}) {
    const BisectedCholesky factor(matrix, order);
    for (int k : {1, 3, BisectedCholesky::max_block}) {
      // Right-hand side c: a delta at vertex 97 c (the heat method's) plus a smooth field.
      Eigen::MatrixXd b(n, k);
      for (int c = 0; c < k; ++c)
        for (int v = 0; v < n; ++v)
          b(v, c) = (v == 97 * c ? 1.0 : 0.0) + 0.01 * mesh.positions[v].z() * (c + 1);
      std::vector<double> y(static_cast<std::size_t>(n) * k);
      for (int c = 0; c < k; ++c)
        for (int v = 0; v < n; ++v)
          y[static_cast<std::size_t>(order.new_index[v]) * k + c] = b(v, c);
      factor.solve(k, y);
      for (int c = 0; c < k; ++c) {
        const Eigen::VectorXd expected = reference.solve(b.col(c));
        double worst = 0;
        for (int v = 0; v < n; ++v)
          worst = std::max(worst, std::abs(y[static_cast<std::size_t>(order.new_index[v]) * k + c] -
                                           expected[v]));
        INFO("k " << k << " right-hand side " << c << " worst " << worst);
        CHECK(worst <= 1e-10 * expected.cwiseAbs().maxCoeff());
      }
    }
  }
}
