// Cutting a partial scan out of a complete shape: half-spaces and balls that keep part
// of the surface, limb cuts that remove what lies beyond a plane on one limb, a search
// for the cut position that keeps a requested fraction of the area, and holes.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <variant>
#include <vector>

#include "face_selection.hpp"
#include "mesh.hpp"
#include "mesh_adjacency.hpp"

namespace isopart::synth {

// Keeps the points with (p - point) . normal <= 0.
struct CutPlane {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;
};

// Keeps the points inside (or outside) the ball.
struct CutBall {
  Eigen::Vector3d center;
  double radius = 0;
  bool keep_inside = true;
};

using KeepCut = std::variant<CutPlane, CutBall>;
bool keeps(const KeepCut& cut, const Eigen::Vector3d& point);

// Removes the region beyond `plane` (the side a CutPlane would drop) that is connected to
// `tip_vertex`, and nothing else: one limb, not everything past an infinite plane.
struct LimbCut {
  CutPlane plane;
  int tip_vertex = 0;
};

struct Cuts {
  std::vector<KeepCut> keep;
  std::vector<LimbCut> limbs;
};

// Faces whose centroid every keep cut keeps and no limb cut removes, reduced to the
// manifold piece containing `anchor_vertex`.
std::vector<bool> cut_faces(const Mesh& mesh, const MeshAdjacency& adjacency, const Cuts& cuts,
                            int anchor_vertex);

// One keep cut moving with a parameter t in [low, high]; the kept area must not shrink
// as t grows (e.g. a plane's offset along its normal, a ball's radius).
struct CutFamily {
  std::function<KeepCut(double)> cut_at;
  double low = 0;
  double high = 1;
};

// Planes with normal n moving from the lowest to the highest vertex along n (keeping
// more as t grows).
CutFamily plane_family(const Mesh& mesh, const Eigen::Vector3d& origin, const Eigen::Vector3d& n);

// Outside a ball around `center` shrinking from the farthest vertex to nothing.
CutFamily ball_family(const Mesh& mesh, const Eigen::Vector3d& center);

struct FractionCut {
  Cuts cuts;                   // the fixed cuts plus the family member chosen
  std::vector<bool> selected;  // kept faces
  double area_fraction = 0;    // kept area / whole area
};

// Bisection on the family parameter for the kept area fraction closest to `target`
// (given the fixed cuts). The fraction is exact up to one face where the kept area is
// continuous in t; where a part falls off at once it is the closest side of the jump.
FractionCut cut_to_area_fraction(const Mesh& mesh, const MeshAdjacency& adjacency,
                                 const Cuts& fixed, const CutFamily& family, int anchor_vertex,
                                 double target);

// Removes the faces whose three vertices lie within `radius` (edge-graph distance) of
// `center_vertex`, then keeps the manifold piece containing `anchor_vertex`.
std::vector<bool> punch_hole(const Mesh& mesh, const MeshAdjacency& adjacency,
                             std::vector<bool> selected, int center_vertex, double radius,
                             int anchor_vertex);

}  // namespace isopart::synth
