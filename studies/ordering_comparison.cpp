// The elimination orders of BisectedCholesky side by side: METIS's vertex separator with
// minimum-degree halves, nested dissection where those fill too much (bisection_order),
// against the geometric one it falls back on (geometric_bisection_order), on the heat
// method's first operator M + t L_c, the heat solver's own (heat_method_operators: lumped
// mass, cotan Laplacian on the intrinsic Delaunay triangulation, t = mean edge length
// squared). Per mesh and order: time to order, nonzeros of L, factorisation time, one
// back-substitution pass for 8 right-hand sides, and the largest difference between the
// two orders' solutions. Rounds alternate the two orders; each figure is the median over
// the rounds.
//
// Usage: ordering_comparison [--rounds R] MESH...
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "bisected_cholesky.hpp"
#include "heat_operators.hpp"
#include "mesh_io.hpp"
#include "stopwatch.hpp"
#include "summary_statistics.hpp"

namespace {

using namespace isopart;
using bench::median_of;
using SparseMatrix = Eigen::SparseMatrix<double>;
using Clock = std::chrono::steady_clock;

struct Figures {
  std::vector<double> order_ms, factor_ms, pass_ms;
  long long nonzeros = 0;
  int separator = 0;
  std::vector<double> solution;
};

void measure(const SparseMatrix& matrix, const std::vector<Eigen::Vector3d>& positions, bool metis,
             Figures& figures) {
  auto start = Clock::now();
  const BisectionOrder order =
      metis ? bisection_order(matrix, positions) : geometric_bisection_order(matrix, positions);
  figures.order_ms.push_back(1e3 * seconds_since(start));
  start = Clock::now();
  const BisectedCholesky factor(matrix, order);
  figures.factor_ms.push_back(1e3 * seconds_since(start));
  figures.nonzeros = factor.factor_nonzeros();
  figures.separator = static_cast<int>(matrix.rows()) - order.second_end;
  constexpr int k = BisectedCholesky::max_block;
  const int n = static_cast<int>(matrix.rows());
  std::vector<double> y(static_cast<std::size_t>(n) * k, 0.0);
  for (int c = 0; c < k; ++c) y[static_cast<std::size_t>(order.new_index[(c * n) / k]) * k + c] = 1;
  start = Clock::now();
  factor.solve(k, y);
  figures.pass_ms.push_back(1e3 * seconds_since(start));
  figures.solution.assign(static_cast<std::size_t>(n) * k, 0.0);
  for (int v = 0; v < n; ++v)
    for (int c = 0; c < k; ++c)
      figures.solution[static_cast<std::size_t>(v) * k + c] =
          y[static_cast<std::size_t>(order.new_index[v]) * k + c];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"METIS against geometric nested dissection for BisectedCholesky"};
  int rounds = 5;
  std::vector<std::string> paths;
  app.add_option("--rounds", rounds, "alternating rounds per mesh")->check(CLI::PositiveNumber);
  app.add_option("meshes", paths, "mesh files")->required();
  CLI11_PARSE(app, argc, argv);

  fmt::print("{:<24} {:>8} {:<9} {:>10} {:>6} {:>9} {:>10} {:>9}\n", "mesh", "vertices", "order",
             "nnz(L)", "sep", "order ms", "factor ms", "pass8 ms");
  for (const std::string& path : paths) try {
      const Mesh mesh = load_mesh(path).mesh;
      const SparseMatrix matrix = heat_method_operators(mesh).heat;
      Figures geometric, metis;
      for (int r = 0; r < rounds; ++r) {
        measure(matrix, mesh.positions, r % 2 != 0, r % 2 != 0 ? metis : geometric);
        measure(matrix, mesh.positions, r % 2 == 0, r % 2 == 0 ? metis : geometric);
      }
      double difference = 0, largest = 0;
      for (std::size_t i = 0; i < geometric.solution.size(); ++i) {
        difference = std::max(difference, std::abs(geometric.solution[i] - metis.solution[i]));
        largest = std::max(largest, std::abs(geometric.solution[i]));
      }
      const std::string name = path.substr(path.find_last_of('/') + 1);
      const auto row = [&](const char* label, const Figures& f) {
        fmt::print("{:<24} {:>8} {:<9} {:>10} {:>6} {:>9.1f} {:>10.1f} {:>9.2f}\n", name,
                   mesh.vertex_count(), label, f.nonzeros, f.separator, median_of(f.order_ms),
                   median_of(f.factor_ms), median_of(f.pass_ms));
      };
      row("geometric", geometric);
      row("metis", metis);
      fmt::print(
          "{:<24} {:>8} {:<9} {:>10.3f} {:>6} {:>9.2f} {:>10.2f} {:>9.2f}   "
          "max |x_geometric - x_metis| / max |x| = {:.1e}\n",
          name, "", "geo/metis", double(geometric.nonzeros) / double(metis.nonzeros), "",
          median_of(geometric.order_ms) / median_of(metis.order_ms),
          median_of(geometric.factor_ms) / median_of(metis.factor_ms),
          median_of(geometric.pass_ms) / median_of(metis.pass_ms), difference / largest);
    } catch (const MeshError& e) {  // names the file itself
      fmt::print(stderr, "ordering_comparison: {}\n", e.what());
      return 1;
    } catch (const std::exception& e) {
      fmt::print(stderr, "ordering_comparison: {}: {}\n", path, e.what());
      return 1;
    }
}
