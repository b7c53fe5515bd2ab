#include "farthest_point_sampling.hpp"

#include <algorithm>
#include <stdexcept>

namespace isopart {

int SampleSequence::prefix_with_radius(double r, int min_count) const {
  int count = 0;
  while (count < size() && insertion_radii[count] >= r) ++count;
  return std::min(size(), std::max(count, min_count));
}

namespace {

int index_of_max(const std::vector<double>& values) {
  return static_cast<int>(std::max_element(values.begin(), values.end()) - values.begin());
}

// Lowers `nearest` to the new field; returns the field's maximum.
double absorb_field(const std::vector<double>& field, std::vector<double>& nearest) {
  double largest = 0;
  for (std::size_t v = 0; v < field.size(); ++v) {
    nearest[v] = std::min(nearest[v], field[v]);
    largest = std::max(largest, field[v]);
  }
  return largest;
}

}  // namespace

int integral_geodesic_maximum(const Mesh& mesh, const GeodesicSolver& solver, int base_vertices) {
  const int n = mesh.vertex_count();
  std::vector<double> integral(n, 0.0), nearest(n, std::numeric_limits<double>::infinity());
  // Evenly spread bases: farthest-point sampling from the vertex farthest from the
  // centroid, a start that does not depend on the vertex order or the scale.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : mesh.positions) centroid += p / n;
  int base = 0;
  for (int v = 1; v < n; ++v)
    if ((mesh.positions[v] - centroid).squaredNorm() >
        (mesh.positions[base] - centroid).squaredNorm())
      base = v;
  for (int k = 0; k < std::min(base_vertices, n); ++k) {
    const std::vector<double> field = solver.distances_from(base);
    for (int v = 0; v < n; ++v) integral[v] += field[v];
    absorb_field(field, nearest);
    base = index_of_max(nearest);
  }
  return index_of_max(integral);
}

SampleSequence farthest_point_sequence(const Mesh& mesh, const GeodesicSolver& solver,
                                       const SamplingParams& params) {
  if (mesh.vertex_count() == 0) throw std::invalid_argument("sampling: empty mesh");
  const int n = mesh.vertex_count();
  const int cap = std::min(params.max_samples, n);
  SampleSequence sequence;
  std::vector<std::vector<double>> columns;  // columns[j][i] = g(sample i, sample j), i < j
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());

  int next = integral_geodesic_maximum(mesh, solver, params.base_vertices);
  double radius = 0;
  while (true) {
    const std::vector<double> field = solver.distances_from(next);
    std::vector<double> to_earlier(sequence.vertices.size());
    for (std::size_t i = 0; i < sequence.vertices.size(); ++i)
      to_earlier[i] = field[sequence.vertices[i]];
    const double eccentricity = absorb_field(field, nearest);
    sequence.max_geodesic = std::max(sequence.max_geodesic, eccentricity);
    sequence.vertices.push_back(next);
    sequence.insertion_radii.push_back(sequence.vertices.size() == 1 ? eccentricity : radius);
    columns.push_back(std::move(to_earlier));

    next = index_of_max(nearest);
    radius = nearest[next];
    const bool enough = sequence.size() >= params.min_samples && radius < params.stop_radius;
    if (sequence.size() >= cap || radius <= 0 || enough) break;
  }

  const int u = sequence.size();
  sequence.geodesics = Eigen::MatrixXd::Zero(u, u);
  for (int j = 0; j < u; ++j)
    for (int i = 0; i < j; ++i) sequence.geodesics(i, j) = sequence.geodesics(j, i) = columns[j][i];
  return sequence;
}

}  // namespace isopart
