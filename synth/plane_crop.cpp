// Random plane directions, the area bisection of partial_cut, the shared finishing steps.
#include "plane_crop.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "face_selection.hpp"
#include "mesh_adjacency.hpp"
#include "partial_cut.hpp"

namespace isopart::synth {

namespace {

Eigen::Vector3d random_direction(DeterministicRandom& random) {
  const double z = random.uniform(-1, 1);
  const double phi = random.uniform(0, 2 * std::numbers::pi);
  const double r = std::sqrt(std::max(0.0, 1 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

Eigen::Vector3d vertex_centroid(const Mesh& mesh) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : mesh.positions) sum += p;
  return sum / static_cast<double>(mesh.vertex_count());
}

int farthest_back_vertex(const Mesh& mesh, const Eigen::Vector3d& n) {
  int best_vertex = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int v = 0; v < mesh.vertex_count(); ++v)
    if (const double s = mesh.positions[v].dot(n); s < best) {
      best = s;
      best_vertex = v;
    }
  return best_vertex;
}

}  // namespace

PartialScan make_plane_crop(const Mesh& mesh, DeterministicRandom& random,
                            const PartialOptions& options) {
  const MeshAdjacency adjacency = mesh_adjacency(mesh);
  const Eigen::Vector3d origin = vertex_centroid(mesh);
  FractionCut chosen;
  Eigen::Vector3d chosen_normal = Eigen::Vector3d::Zero();
  double chosen_error = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < 24 && chosen_error > 0.03; ++attempt) {
    const double target = random.uniform(options.min_fraction, options.max_fraction);
    const Eigen::Vector3d n = random_direction(random);
    FractionCut trial = cut_to_area_fraction(mesh, adjacency, {}, plane_family(mesh, origin, n),
                                             farthest_back_vertex(mesh, n), target);
    const double error = std::abs(trial.area_fraction - target);
    const bool in_range = trial.area_fraction >= options.min_fraction - 0.02 &&
                          trial.area_fraction <= options.max_fraction + 0.02;
    if (in_range && error < chosen_error) {
      chosen_error = error;
      chosen = std::move(trial);
      chosen_normal = n;
    }
  }
  if (chosen.selected.empty())
    throw std::runtime_error(fmt::format("no plane keeps {:.0f}-{:.0f} % of the area in one piece",
                                         100 * options.min_fraction, 100 * options.max_fraction));
  PartialScan scan =
      finished_partial(extract_submesh(mesh, chosen.selected), surface_area(mesh), random, options);
  scan.cut = fmt::format("plane with normal ({:.3f}, {:.3f}, {:.3f})", chosen_normal.x(),
                         chosen_normal.y(), chosen_normal.z());
  return scan;
}

}  // namespace isopart::synth
