// Face classification by centroid, bisection on the cut parameter, geodesic-disk holes.
#include "partial_cut.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace isopart::synth {

namespace {

Eigen::Vector3d centroid(const Mesh& mesh, int f) {
  const auto& t = mesh.triangles[f];
  return (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
}

bool beyond(const CutPlane& plane, const Eigen::Vector3d& point) {
  return (point - plane.point).dot(plane.normal) > 0;
}

// Faces beyond the limb plane connected (through faces beyond it) to the tip vertex.
void remove_limb(const Mesh& mesh, const MeshAdjacency& adjacency, const LimbCut& limb,
                 std::vector<bool>& selected) {
  std::vector<bool> visited(mesh.face_count(), false);
  std::queue<int> queue;
  const int* faces = adjacency.faces_at(limb.tip_vertex);
  for (int i = 0; i < adjacency.face_count_at(limb.tip_vertex); ++i)
    if (beyond(limb.plane, centroid(mesh, faces[i]))) {
      visited[faces[i]] = true;
      queue.push(faces[i]);
    }
  while (!queue.empty()) {
    const int f = queue.front();
    queue.pop();
    selected[f] = false;
    for (const int g : adjacency.across[f])
      if (g >= 0 && !visited[g] && beyond(limb.plane, centroid(mesh, g))) {
        visited[g] = true;
        queue.push(g);
      }
  }
}

}  // namespace

bool keeps(const KeepCut& cut, const Eigen::Vector3d& point) {
  if (const auto* plane = std::get_if<CutPlane>(&cut)) return !beyond(*plane, point);
  const auto& ball = std::get<CutBall>(cut);
  const bool inside = (point - ball.center).norm() <= ball.radius;
  return inside == ball.keep_inside;
}

std::vector<bool> cut_faces(const Mesh& mesh, const MeshAdjacency& adjacency, const Cuts& cuts,
                            int anchor_vertex) {
  std::vector<bool> selected(mesh.face_count(), true);
  for (int f = 0; f < mesh.face_count(); ++f) {
    const Eigen::Vector3d c = centroid(mesh, f);
    for (const auto& cut : cuts.keep)
      if (!keeps(cut, c)) {
        selected[f] = false;
        break;
      }
  }
  for (const auto& limb : cuts.limbs) remove_limb(mesh, adjacency, limb, selected);
  return manifold_piece(mesh, adjacency, std::move(selected), anchor_vertex);
}

FractionCut cut_to_area_fraction(const Mesh& mesh, const MeshAdjacency& adjacency,
                                 const Cuts& fixed, const CutFamily& family, int anchor_vertex,
                                 double target) {
  const double total = surface_area(mesh);
  auto evaluate = [&](double t) {
    FractionCut result{fixed, {}, 0};
    result.cuts.keep.push_back(family.cut_at(t));
    result.selected = cut_faces(mesh, adjacency, result.cuts, anchor_vertex);
    result.area_fraction = selected_area(mesh, result.selected) / total;
    return result;
  };
  double low = family.low, high = family.high;
  FractionCut best = evaluate(high);
  if (best.area_fraction <= target) return best;
  FractionCut below = evaluate(low);
  if (below.area_fraction >= target) return below;
  for (int step = 0; step < 40 && high - low > 1e-9 * (family.high - family.low); ++step) {
    const double middle = 0.5 * (low + high);
    FractionCut trial = evaluate(middle);
    if (trial.area_fraction < target) {
      low = middle;
      below = std::move(trial);
    } else {
      high = middle;
      best = std::move(trial);
    }
  }
  return std::abs(below.area_fraction - target) < std::abs(best.area_fraction - target) ? below
                                                                                        : best;
}

std::vector<bool> punch_hole(const Mesh& mesh, const MeshAdjacency& adjacency,
                             std::vector<bool> selected, int center_vertex, double radius,
                             int anchor_vertex) {
  const std::vector<double> distance = edge_graph_distances(mesh, {center_vertex}, radius);
  for (int f = 0; f < mesh.face_count(); ++f) {
    const auto& t = mesh.triangles[f];
    if (distance[t[0]] <= radius && distance[t[1]] <= radius && distance[t[2]] <= radius)
      selected[f] = false;
  }
  return manifold_piece(mesh, adjacency, std::move(selected), anchor_vertex);
}

CutFamily plane_family(const Mesh& mesh, const Eigen::Vector3d& origin, const Eigen::Vector3d& n) {
  CutFamily family;
  family.low = std::numeric_limits<double>::infinity();
  family.high = -family.low;
  for (const auto& p : mesh.positions) {
    const double offset = (p - origin).dot(n);
    family.low = std::min(family.low, offset);
    family.high = std::max(family.high, offset);
  }
  family.cut_at = [origin, n](double t) { return KeepCut{CutPlane{origin + t * n, n}}; };
  return family;
}

CutFamily ball_family(const Mesh& mesh, const Eigen::Vector3d& center) {
  CutFamily family;
  double farthest = 0;
  for (const auto& p : mesh.positions) farthest = std::max(farthest, (p - center).norm());
  family.low = -farthest;
  family.high = 0;
  family.cut_at = [center](double t) { return KeepCut{CutBall{center, -t, false}}; };
  return family;
}

}  // namespace isopart::synth
