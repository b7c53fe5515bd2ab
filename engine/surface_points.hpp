// A shape's surface as a few hundred points with their normals: what an extrinsic check of
// a map needs (rigid_fit.hpp) without the mesh. Chosen by Euclidean farthest-point
// sampling over the vertices, so that they cover the surface evenly whatever its
// triangulation; stored with each shape.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mesh.hpp"

namespace isopart {

struct SurfacePoints {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3d> normals;  // unit, outward where the mesh's faces are

  int size() const { return static_cast<int>(positions.size()); }
  bool empty() const { return positions.empty(); }
};

// Points a shape keeps (fewer for a mesh with fewer vertices): enough that a point-to-plane
// residual of an exact fit stays well below that of another pose of the same body
// (docs/experiments/2026-12-25-rigid-fit.md).
inline constexpr int surface_point_count = 512;

// `count` vertices (all of them when there are fewer) by farthest-point sampling in space,
// from the vertex farthest from the centroid; their positions and `normals` (the mesh's
// vertex_normals, which describe_shape has at hand).
SurfacePoints surface_points(const Mesh& mesh, const std::vector<Eigen::Vector3d>& normals,
                             int count = surface_point_count);

}  // namespace isopart
