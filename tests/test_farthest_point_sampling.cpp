// Farthest-point sampling against the same traversal done one solve at a time: the batched
// and speculative fields (and the integral-geodesic bases' fields taken again as samples)
// must give exactly the samples, radii and geodesics of the plain definition.
#include <catch2/catch.hpp>
#include <limits>
#include <string>

#include "farthest_point_sampling.hpp"
#include "mesh_io.hpp"
#include "primitive_meshes.hpp"

namespace {

using namespace isopart;

int first_index_of_max(const std::vector<double>& values) {
  int best = 0;
  for (int v = 1; v < static_cast<int>(values.size()); ++v)
    if (values[v] > values[best]) best = v;
  return best;
}

// The definition: bases by farthest-point sampling from the vertex farthest from the
// centroid, the start at the largest sum of their fields, then each sample the vertex
// farthest from the samples before it; one distances_from per field.
SampleSequence one_solve_at_a_time(const Mesh& mesh, const GeodesicSolver& solver,
                                   const SamplingParams& params) {
  const int n = mesh.vertex_count();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : mesh.positions) centroid += p / n;
  std::vector<double> from_centroid(n);
  for (int v = 0; v < n; ++v) from_centroid[v] = (mesh.positions[v] - centroid).squaredNorm();
  int base = first_index_of_max(from_centroid);
  std::vector<double> integral(n, 0.0), nearest(n, std::numeric_limits<double>::infinity());
  for (int k = 0; k < params.base_vertices; ++k) {
    const std::vector<double> field = solver.distances_from(base);
    for (int v = 0; v < n; ++v) {
      integral[v] += field[v];
      nearest[v] = std::min(nearest[v], field[v]);
    }
    base = first_index_of_max(nearest);
  }

  SampleSequence sequence;
  std::vector<std::vector<double>> fields;
  nearest.assign(n, std::numeric_limits<double>::infinity());
  int next = first_index_of_max(integral);
  double radius = 0;
  while (true) {
    fields.push_back(solver.distances_from(next));
    double eccentricity = 0;
    for (int v = 0; v < n; ++v) {
      nearest[v] = std::min(nearest[v], fields.back()[v]);
      eccentricity = std::max(eccentricity, fields.back()[v]);
    }
    sequence.max_geodesic = std::max(sequence.max_geodesic, eccentricity);
    sequence.vertices.push_back(next);
    sequence.insertion_radii.push_back(sequence.size() == 1 ? eccentricity : radius);
    next = first_index_of_max(nearest);
    radius = nearest[next];
    if (sequence.size() >= params.max_samples || radius <= 0 ||
        (sequence.size() >= params.min_samples && radius < params.stop_radius))
      break;
  }
  const int u = sequence.size();
  sequence.geodesics = Eigen::MatrixXd::Zero(u, u);
  for (int j = 0; j < u; ++j)
    for (int i = 0; i < j; ++i)
      sequence.geodesics(i, j) = sequence.geodesics(j, i) = fields[j][sequence.vertices[i]];
  return sequence;
}

}  // namespace

TEST_CASE("farthest-point samples equal those of one solve at a time", "[sampling]") {
  const Mesh bunny = load_mesh(std::string(ISOPART_TEST_DATA) + "/bunny.off").mesh;
  const Mesh ellipsoid = [] {
    Mesh mesh = icosphere(4);
    for (auto& p : mesh.positions) p = p.cwiseProduct(Eigen::Vector3d(2.0, 1.0, 0.6));
    return mesh;
  }();
  for (const Mesh* mesh : {&bunny, &ellipsoid})
    for (GeodesicBackend backend : {GeodesicBackend::heat, GeodesicBackend::dijkstra}) {
      const auto solver = make_geodesic_solver(*mesh, backend);
      SamplingParams params;
      params.max_samples = 120;
      const SampleSequence fast = farthest_point_sequence(*mesh, *solver, params);
      const SampleSequence plain = one_solve_at_a_time(*mesh, *solver, params);
      INFO("vertices " << mesh->vertex_count() << ", backend " << to_string(backend));
      CHECK(fast.vertices == plain.vertices);
      CHECK(fast.insertion_radii == plain.insertion_radii);
      CHECK(fast.geodesics == plain.geodesics);
      CHECK(fast.max_geodesic == plain.max_geodesic);
    }
}
