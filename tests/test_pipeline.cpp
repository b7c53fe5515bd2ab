// The whole pipeline against ground truth: the bunny matched into itself at another
// scale and vertex order recovers the identity.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <random>

#include "evaluation.hpp"
#include "match.hpp"
#include "mesh_io.hpp"
#include "primitive_meshes.hpp"

using namespace isopart;

namespace {

const std::string bunny_path = std::string(ISOPART_TEST_DATA) + "/bunny.off";

struct PipelineOutcome {
  double kappa;
  double d_grd_sparse;
  double d_grd_dense;
  double dhat_iso;
  std::size_t dense_size;
};

// Matches `source` into `target`; ground_truth[s] = target file vertex of source file
// vertex s.
PipelineOutcome run(const Mesh& source, const Mesh& target, const std::vector<int>& ground_truth) {
  const DescriptorParams params;
  const ShapeDescriptor s = describe_shape(source, params);
  const ShapeDescriptor t = describe_shape(target, params);
  const MatchResult result = match_shapes(s, t, MatchParams{});
  const auto solver = make_geodesic_solver(target, params.backend);
  const auto sparse = to_file_vertices(sample_pairs(result.sparse()), s, t);
  const auto dense = to_file_vertices(result.dense().pairs, s, t);
  return {result.kappa(),
          ground_truth_distortion(sparse, ground_truth, target, *solver, t.samples.max_geodesic),
          ground_truth_distortion(dense, ground_truth, target, *solver, t.samples.max_geodesic),
          result.dense().dhat_iso, dense.size()};
}

std::vector<int> identity(int n) {
  std::vector<int> ids(n);
  for (int i = 0; i < n; ++i) ids[i] = i;
  return ids;
}

}  // namespace

TEST_CASE("bunny against a copy scaled by 0.37 recovers the identity", "[pipeline]") {
  REQUIRE(std::filesystem::exists(bunny_path));
  const Mesh bunny = load_mesh(bunny_path).mesh;
  const PipelineOutcome outcome = run(scaled(bunny, 0.37), bunny, identity(bunny.vertex_count()));
  INFO("kappa " << outcome.kappa << " D_grd dense " << outcome.d_grd_dense);
  CHECK(outcome.kappa == Approx(0.37).epsilon(0.01));
  CHECK(outcome.d_grd_sparse < 0.01);
  CHECK(outcome.d_grd_dense < 0.01);
  CHECK(outcome.dense_size >= 20);
}

TEST_CASE("bunny against a scaled copy with shuffled vertex order recovers the identity",
          "[pipeline]") {
  REQUIRE(std::filesystem::exists(bunny_path));
  const Mesh bunny = load_mesh(bunny_path).mesh;
  std::vector<int> order = identity(bunny.vertex_count());
  std::shuffle(order.begin(), order.end(), std::mt19937(17));
  Mesh shuffled = permuted_vertices(scaled(bunny, 0.37), order);
  shuffled.file_vertex_ids.clear();  // as if read from its own file: vertex i is number i
  // Source vertex i is bunny vertex order[i] (in the bunny file's numbering).
  std::vector<int> ground_truth(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) ground_truth[i] = bunny.file_vertex_id(order[i]);
  const PipelineOutcome outcome = run(shuffled, bunny, ground_truth);
  INFO("kappa " << outcome.kappa << " D_grd dense " << outcome.d_grd_dense);
  CHECK(outcome.kappa == Approx(0.37).epsilon(0.01));
  CHECK(outcome.d_grd_dense < 0.01);
}

TEST_CASE("a wrong ground truth is detected: the mirror-free sphere map is not the identity",
          "[pipeline]") {
  // D_grd must be able to fail: against a ground truth that sends every vertex to its
  // antipode, the identity-recovering match scores about half the maximal geodesic.
  const Mesh sphere = icosphere(3);
  std::vector<int> antipode(sphere.vertex_count());
  for (int v = 0; v < sphere.vertex_count(); ++v) {
    int best = 0;
    for (int w = 1; w < sphere.vertex_count(); ++w)
      if ((sphere.positions[w] + sphere.positions[v]).norm() <
          (sphere.positions[best] + sphere.positions[v]).norm())
        best = w;
    antipode[v] = best;
  }
  const auto solver = make_geodesic_solver(sphere, GeodesicBackend::heat);
  std::vector<std::pair<int, int>> identity_pairs;
  for (int v = 0; v < sphere.vertex_count(); v += 50) identity_pairs.emplace_back(v, v);
  const double pi = 3.14159265358979;
  CHECK(ground_truth_distortion(identity_pairs, antipode, sphere, *solver, pi) ==
        Approx(1.0).epsilon(0.05));
  CHECK(ground_truth_distortion(identity_pairs, identity(sphere.vertex_count()), sphere, *solver,
                                pi) == Approx(0).margin(1e-9));
}
