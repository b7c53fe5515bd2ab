// Single-view range scans of a posed creature: what a depth camera at a random viewpoint
// sees. A face is kept when it faces the camera and the first surface point on the ray
// from the camera to its centroid is on it, so self-occlusion leaves holes (an arm in
// front of the torso cuts its shadow out of the torso); the largest visible piece is
// kept, then optional remeshing, depth noise along the view rays, a random uniform scale
// and a shuffled vertex order, with ground truth to the class' vertex ids.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "deterministic_random.hpp"
#include "face_selection.hpp"
#include "mesh.hpp"
#include "partial_recipe.hpp"

namespace isopart::synth {

struct RangeScanOptions {
  // Camera distance from the bounding-box centre, in bounding radii (half diagonals),
  // drawn uniformly in [min, max] (a person of 1.8 m seen from 1.4-2.8 m); the direction
  // is uniform over the band of the sphere between two elevations above the horizontal
  // plane (y up, as the creatures stand): -90 to 90 is the whole sphere; a camera on a
  // tripod sees from a little below to well above.
  double min_distance = 1.5;
  double max_distance = 3;
  double min_elevation_degrees = -90;
  double max_elevation_degrees = 90;
  // Viewpoints whose largest visible piece keeps less area than this are redrawn.
  double min_area_fraction = 0.25;
  // Faces seen at a grazing angle (|cos| of the incidence angle below this) are dropped,
  // as a depth sensor gets no return from them (0.25: beyond about 75 degrees); 0 keeps
  // every front-facing face.
  double min_incidence_cosine = 0.25;
  // Standard deviation of the displacement along each vertex's view ray, as a fraction
  // of the bounding-box diagonal.
  double depth_noise = 0.002;
  double remesh_probability = 0.5;
  double min_scale = 0.3;  // log-uniform in [min, max], as the plane cuts
  double max_scale = 3.0;
};

// The faces of `mesh` visible from `viewpoint` (front-facing, not occluded, not grazing).
std::vector<bool> visible_faces(const Mesh& mesh, const Eigen::Vector3d& viewpoint,
                                double min_incidence_cosine);

// The largest (by area) edge-connected piece of the selected faces, made manifold.
std::vector<bool> largest_piece(const Mesh& mesh, const MeshAdjacency& adjacency,
                                const std::vector<bool>& selected);

struct RangeScan {
  PartialScan scan;           // area_fraction: visible piece before noise / area of the posed mesh
  Eigen::Vector3d viewpoint;  // in the posed (unscaled) frame
};

// Throws std::runtime_error when no viewpoint among many shows enough of the shape.
RangeScan make_range_scan(const Mesh& posed, DeterministicRandom& random,
                          const RangeScanOptions& options);

}  // namespace isopart::synth
