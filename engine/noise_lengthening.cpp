#include "noise_lengthening.hpp"

#include <algorithm>
#include <cmath>

#include "geodesics.hpp"

namespace isopart {

namespace {

// One umbrella step p_v += factor (mean of the neighbours - p_v), boundary vertices fixed.
void umbrella_step(const EdgeGraph& graph, const std::vector<char>& fixed, double factor,
                   std::vector<Eigen::Vector3d>& positions) {
  std::vector<Eigen::Vector3d> next = positions;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const int begin = graph.offsets[v], end = graph.offsets[v + 1];
    if (fixed[v] || begin == end) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int e = begin; e < end; ++e) mean += positions[graph.neighbours[e]];
    mean /= end - begin;
    next[v] = positions[v] + factor * (mean - positions[v]);
  }
  positions = std::move(next);
}

}  // namespace

double noise_lengthening(const Mesh& mesh, const std::vector<int>& boundary, int smoothing_steps) {
  if (mesh.face_count() == 0) return 1;
  const EdgeGraph graph = edge_graph(mesh);
  std::vector<char> fixed(mesh.vertex_count(), 0);
  for (int v : boundary) fixed[v] = 1;

  // Taubin's lambda|mu pair for the umbrella operator (pass-band about 0.1).
  constexpr double lambda = 0.5, mu = -0.53;
  Mesh smoothed = mesh;
  for (int step = 0; step < smoothing_steps; ++step) {
    umbrella_step(graph, fixed, lambda, smoothed.positions);
    umbrella_step(graph, fixed, mu, smoothed.positions);
  }
  const std::vector<Eigen::Vector3d> normals = vertex_normals(smoothed);
  std::vector<double> rise(mesh.vertex_count());
  for (int v = 0; v < mesh.vertex_count(); ++v)
    rise[v] = (mesh.positions[v] - smoothed.positions[v]).dot(normals[v]);

  double measured = 0, along = 0;
  for (int v = 0; v < mesh.vertex_count(); ++v)
    for (int e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e) {
      const int u = graph.neighbours[e];
      if (u < v) continue;  // each edge once
      const double length = (mesh.positions[v] - mesh.positions[u]).norm();
      const double across = rise[v] - rise[u];
      measured += length;
      along += std::sqrt(std::max(length * length - across * across, 0.0));
    }
  return along > 0 ? std::max(1.0, measured / along) : 1.0;
}

}  // namespace isopart
