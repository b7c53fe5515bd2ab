// Cut recipes (plane toward an extremity, side plane, limb plus plane, ball at a limb
// root), then holes, remeshing, shuffling and scaling.
#include "partial_recipe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "face_selection.hpp"
#include "mesh_adjacency.hpp"
#include "partial_cut.hpp"
#include "partial_remesh.hpp"

namespace isopart::synth {

namespace {

int nearest_vertex(const Mesh& mesh, const Eigen::Vector3d& point) {
  int nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const double d = (mesh.positions[v] - point).squaredNorm();
    if (d < best) {
      best = d;
      nearest = v;
    }
  }
  return nearest;
}

// Vertex of `allowed` minimising `score`.
template <class Score>
int argmin_vertex(const Mesh& mesh, const std::vector<bool>& allowed, Score score) {
  int best_vertex = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    if (!allowed[v]) continue;
    const double s = score(mesh.positions[v]);
    if (s < best) {
      best = s;
      best_vertex = v;
    }
  }
  return best_vertex;
}

std::vector<bool> vertices_of(const Mesh& mesh, const std::vector<bool>& selected) {
  std::vector<bool> used(mesh.vertex_count(), false);
  for (int f = 0; f < mesh.face_count(); ++f)
    if (selected[f])
      for (const int v : mesh.triangles[f]) used[v] = true;
  return used;
}

struct RecipeContext {
  const ClassModel& model;
  const PosedShape& source;
  const Mesh& mesh;
  const MeshAdjacency& adjacency;
  Eigen::Vector3d torso_center;
  std::vector<bool> all_vertices;
};

Eigen::Vector3d tip_position(const RecipeContext& context, int extremity) {
  return context.mesh.positions[extremity_tip_vertex(context.model, extremity)];
}

struct Attempt {
  FractionCut cut;
  std::string description;
};

// A plane with normal n (through the torso centre, moved along n) on top of `fixed`,
// keeping the piece of the vertex of `allowed` farthest back along n.
FractionCut plane_cut(const RecipeContext& c, const Eigen::Vector3d& n, const Cuts& fixed,
                      const std::vector<bool>& allowed, double target) {
  const int anchor = argmin_vertex(
      c.mesh, allowed, [&](const Eigen::Vector3d& p) { return (p - c.torso_center).dot(n); });
  if (anchor < 0) return {fixed, std::vector<bool>(c.mesh.face_count(), false), 0.0};
  return cut_to_area_fraction(c.mesh, c.adjacency, fixed, plane_family(c.mesh, c.torso_center, n),
                              anchor, target);
}

Attempt plane_toward_extremity(const RecipeContext& c, DeterministicRandom& random, double target) {
  const auto& extremities = c.model.creature.extremities;
  const int e = random.below(static_cast<int>(extremities.size()));
  const Eigen::Vector3d n = (tip_position(c, e) - c.torso_center).normalized();
  return {plane_cut(c, n, {}, c.all_vertices, target), "plane toward " + extremities[e].name};
}

Attempt side_plane(const RecipeContext& c, DeterministicRandom& random, double target) {
  const bool left = random.chance(0.5);
  const Eigen::Vector3d lateral =
      c.source.bone_transforms[c.model.creature.torso_bone].linear() * Eigen::Vector3d::UnitX();
  return {plane_cut(c, left ? lateral : Eigen::Vector3d(-lateral), {}, c.all_vertices, target),
          std::string("side plane removing the ") + (left ? "left" : "right")};
}

LimbCut limb_cut(const RecipeContext& c, int extremity, double along) {
  const Extremity& limb = c.model.creature.extremities[extremity];
  const Bone& root = c.model.creature.bones[limb.root_bone];
  const Eigen::Isometry3d& transform = c.source.bone_transforms[limb.root_bone];
  const Eigen::Vector3d direction = (transform.linear() * (root.tail - root.head)).normalized();
  const Eigen::Vector3d point =
      transform * root.pivot + along * (root.tail - root.head).norm() * direction;
  return {{point, direction}, extremity_tip_vertex(c.model, extremity)};
}

Attempt limb_and_plane(const RecipeContext& c, DeterministicRandom& random, double target) {
  const auto& extremities = c.model.creature.extremities;
  const int count = static_cast<int>(extremities.size());
  const int removed = random.below(count);
  const int toward = (removed + 1 + random.below(count - 1)) % count;
  Cuts fixed;
  fixed.limbs.push_back(limb_cut(c, removed, random.uniform(0.1, 0.6)));
  const int torso_vertex = nearest_vertex(c.mesh, c.torso_center);
  const std::vector<bool> remaining =
      vertices_of(c.mesh, cut_faces(c.mesh, c.adjacency, fixed, torso_vertex));
  const Eigen::Vector3d n = (tip_position(c, toward) - c.torso_center).normalized();
  return {plane_cut(c, n, fixed, remaining, target),
          extremities[removed].name + " cut off, plane toward " + extremities[toward].name};
}

Attempt ball_at_limb_root(const RecipeContext& c, DeterministicRandom& random, double target) {
  const auto& extremities = c.model.creature.extremities;
  const int e = random.below(static_cast<int>(extremities.size()));
  const Bone& root = c.model.creature.bones[extremities[e].root_bone];
  const Eigen::Vector3d center = c.source.bone_transforms[extremities[e].root_bone] * root.pivot;
  const int anchor = argmin_vertex(c.mesh, c.all_vertices,
                                   [&](const Eigen::Vector3d& p) { return -(p - center).norm(); });
  return {
      cut_to_area_fraction(c.mesh, c.adjacency, {}, ball_family(c.mesh, center), anchor, target),
      "ball removed at the root of " + extremities[e].name};
}

Attempt draw_cut(const RecipeContext& context, DeterministicRandom& random, double target) {
  const double pick = random.uniform();
  if (pick < 0.35) return plane_toward_extremity(context, random, target);
  if (pick < 0.55) return side_plane(context, random, target);
  if (pick < 0.8) return limb_and_plane(context, random, target);
  return ball_at_limb_root(context, random, target);
}

Submesh compose(const Submesh& outer, Submesh inner) {
  for (int& v : inner.original_vertex) v = outer.original_vertex[v];
  return inner;
}

// Returns how many of the holes found room (away from the border).
int punch_holes(Submesh& piece, DeterministicRandom& random, int holes, double radius) {
  for (int h = 0; h < holes; ++h) {
    const MeshAdjacency adjacency = mesh_adjacency(piece.mesh);
    const std::vector<bool> border = border_vertices(piece.mesh, adjacency);
    std::vector<int> border_list;
    for (int v = 0; v < piece.mesh.vertex_count(); ++v)
      if (border[v]) border_list.push_back(v);
    const std::vector<double> from_border = edge_graph_distances(piece.mesh, border_list);
    std::vector<int> candidates;
    for (int v = 0; v < piece.mesh.vertex_count(); ++v)
      if (from_border[v] > 2.5 * radius) candidates.push_back(v);
    if (candidates.empty()) return h;
    const int center = candidates[random.below(static_cast<int>(candidates.size()))];
    const std::vector<double> from_center = edge_graph_distances(piece.mesh, {center});
    const int anchor = static_cast<int>(std::max_element(from_center.begin(), from_center.end()) -
                                        from_center.begin());
    const std::vector<bool> kept =
        punch_hole(piece.mesh, adjacency, std::vector<bool>(piece.mesh.face_count(), true), center,
                   radius, anchor);
    piece = compose(piece, extract_submesh(piece.mesh, kept));
  }
  return holes;
}

}  // namespace

Submesh shuffled(const Submesh& piece, DeterministicRandom& random) {
  const int n = piece.mesh.vertex_count();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[random.below(i + 1)]);
  std::vector<int> new_index(n);
  Submesh result;
  for (int i = 0; i < n; ++i) {
    new_index[order[i]] = i;
    result.mesh.positions.push_back(piece.mesh.positions[order[i]]);
    result.original_vertex.push_back(piece.original_vertex[order[i]]);
  }
  for (const auto& t : piece.mesh.triangles)
    result.mesh.triangles.push_back({new_index[t[0]], new_index[t[1]], new_index[t[2]]});
  return result;
}

Submesh remeshed(const Submesh& piece, DeterministicRandom& random) {
  const double edge = mean_edge_length(piece.mesh) * random.uniform(0.8, 1.25);
  RemeshedPiece remeshed = remesh_piece(piece.mesh, edge, 3);
  Submesh result{std::move(remeshed.mesh), {}};
  for (const int v : remeshed.nearest_input_vertex)
    result.original_vertex.push_back(piece.original_vertex[v]);
  return result;
}

double random_scale(DeterministicRandom& random, double min_scale, double max_scale) {
  return std::exp(random.uniform(std::log(min_scale), std::log(max_scale)));
}

int extremity_tip_vertex(const ClassModel& model, int extremity) {
  const Bone& tip = model.creature.bones[model.creature.extremities[extremity].tip_bone];
  const Eigen::Vector3d direction = (tip.tail - tip.head).normalized();
  return nearest_vertex(model.rest, tip.tail + tip.tail_radius * direction);
}

PartialScan make_partial_scan(const ClassModel& model, const PosedShape& source,
                              DeterministicRandom& random, const PartialOptions& options) {
  const Mesh& mesh = source.mesh;
  const MeshAdjacency adjacency = mesh_adjacency(mesh);
  const Bone& torso = model.creature.bones[model.creature.torso_bone];
  const RecipeContext context{
      model,
      source,
      mesh,
      adjacency,
      source.bone_transforms[model.creature.torso_bone] * (0.5 * (torso.head + torso.tail)),
      std::vector<bool>(mesh.vertex_count(), true)};

  Attempt chosen;
  double chosen_error = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < 12; ++attempt) {
    const double target = random.uniform(options.min_fraction, options.max_fraction);
    Attempt trial = draw_cut(context, random, target);
    const double error = std::abs(trial.cut.area_fraction - target);
    const bool in_range = trial.cut.area_fraction >= options.min_fraction - 0.02 &&
                          trial.cut.area_fraction <= options.max_fraction + 0.02;
    if (in_range && error < chosen_error) {
      chosen_error = error;
      chosen = std::move(trial);
    }
    if (chosen_error <= 0.03) break;
  }
  if (chosen.cut.selected.empty()) throw std::runtime_error("no partial cut fits the area range");

  PartialScan scan = finished_partial(extract_submesh(mesh, chosen.cut.selected),
                                      surface_area(mesh), random, options);
  scan.cut = chosen.description;
  return scan;
}

PartialScan finished_partial(Submesh piece, double complete_area, DeterministicRandom& random,
                             const PartialOptions& options) {
  PartialScan scan;
  if (random.chance(options.hole_probability)) {
    const int holes = 1 + random.below(2);
    const double radius = random.uniform(0.04, 0.08) * std::sqrt(complete_area / std::numbers::pi);
    scan.holes = punch_holes(piece, random, holes, radius);
  }
  if (random.chance(options.remesh_probability)) {
    piece = remeshed(piece, random);
    scan.remeshed = true;
  }
  piece = shuffled(piece, random);
  scan.area_fraction = surface_area(piece.mesh) / complete_area;
  scan.scale = random_scale(random, options.min_scale, options.max_scale);
  scan.mesh = scaled(piece.mesh, scan.scale);
  scan.ground_truth = std::move(piece.original_vertex);
  return scan;
}

}  // namespace isopart::synth
