// Everything the matcher needs about one shape, computed once from its mesh: this is
// what the database stores per shape and what a query computes for its scan.
#pragma once

#include <array>
#include <string>

#include "farthest_point_sampling.hpp"
#include "surface_points.hpp"

namespace isopart {

// Bumped whenever a change alters the descriptor computed from the same mesh.
// 2: outward normals, 3: open meshes by local convexity, 4: open meshes' intrinsic lengths
// with their noise's lengthening divided out, 5: meshes above describe_vertex_budget
// described on a decimated copy, 6: surface points (surface_points.hpp).
inline constexpr int descriptor_algorithm_version = 6;

// Vertices above which describe_shape measures a decimated copy (decimation.hpp) of the
// mesh: a bound on the cost of very large meshes (a 655K-vertex sphere takes 52 s whole).
// Not lower: a decimated copy describes several times faster, but its irregular triangles
// make the heat method's errors differ between scan and stored shape, which costs right
// maps (docs/experiments/2026-12-15-decimation-budget.md).
inline constexpr int describe_vertex_budget = 100000;

// The extremities are a shape's first samples; the store keeps the geodesics among the
// first min(U, stored_extremity_count) of them for the ranking scan, and the matcher maps
// into that many by default.
inline constexpr int stored_extremity_count = 16;

struct DescriptorParams {
  GeodesicBackend backend = GeodesicBackend::heat;
  int base_vertices = 32;
  int max_samples = 400;
  // The sequence runs down to dense_radius_factor * sampling_margin * sqrt(A / pi), so
  // that dense sets of radius 0.17 sqrt(A/pi) on this shape, and kappa-scaled radii of
  // any larger shape it is part of, are prefixes of it.
  double dense_radius_factor = 0.17;
  double sampling_margin = 0.8;
  // Measure an open mesh's paths with its boundary notches closed (boundary_notches.hpp).
  // Pair matches do (match_meshes); stores do not, and keep no column for it: a store's
  // shapes and the scans queried against them are described without it.
  bool close_notches = false;

  // Exact, field by field (doubles too): incremental indexing reindexes a shape whose
  // stored parameters differ in any bit from the ones asked for.
  bool operator==(const DescriptorParams&) const = default;
};

// The dense radius factor `isopart match` describes a pair with (the store keeps 0.17, the
// paper's). Denser samples make the screening of the sparse candidates see more of each
// map, so a right one is lost there less often, and on real bodies they see the front-back
// features that tell a half turn from the truth; they cost ranking, about three times the
// bytes per stored shape and several times the query time, and a pair match more time
// than at 0.12; a pair match ranks and stores nothing
// (docs/experiments/2026-12-15-denser-samples.md, 2026-12-25-pair-radius-on-real-pairs.md).
inline constexpr double pair_match_radius_factor = 0.08;

// The radius factor of a pair described for matching alone (`isopart match`, the Python
// module's match): pair_match_radius_factor, or the paper's 0.17 for the paper's pipeline.
inline double pair_radius_factor(bool paper) {
  return paper ? DescriptorParams{}.dense_radius_factor : pair_match_radius_factor;
}

// The intrinsic quantities (area, geodesics, sample radii) of an open mesh (a scan) are the
// surface's, not the mesh's: its depth noise's lengthening (noise_lengthening.hpp) is divided out,
// so that kappa is the scale of the surfaces. A closed mesh is taken as it is.
struct ShapeDescriptor {
  int vertex_count = 0;
  int face_count = 0;
  double area = 0;
  std::array<double, 6> bounding_box{};  // min x,y,z then max x,y,z
  SampleSequence samples;                // geodesics, radii, internal ids
  std::vector<int> sample_file_vertex_ids;
  std::vector<Eigen::Vector3d> sample_positions;
  std::vector<Eigen::Vector3d> sample_normals;
  // The surface as points for extrinsic checks (rigid_fit.hpp), from the input mesh; empty
  // in a record older than schema version 6.
  SurfacePoints surface;
  // Distance of each sample to the mesh boundary (scan_boundary.hpp), computed for a scan
  // and not stored: empty for a stored shape, which is complete.
  std::vector<double> sample_boundary_distances;
  // The lengthening divided out of an open mesh's lengths (1 for a closed mesh); computed,
  // not stored.
  double noise_lengthening = 1;
  // Vertices of the mesh the intrinsic quantities were measured on: the decimated copy's
  // above the budget, else vertex_count; computed, not stored (0 in a record read back).
  int measured_vertex_count = 0;
  // Faces added to close boundary notches before measuring (params.close_notches); computed,
  // not stored.
  int measured_notch_faces = 0;
  DescriptorParams params;
  int algorithm_version = descriptor_algorithm_version;

  double dense_radius() const;  // 0.17 sqrt(A / pi) with the stored factor
  // The sample's boundary distance, +infinity when unknown (a complete shape).
  double boundary_distance(int sample) const;
};

// Samples, geodesics and what a scan needs; a mesh of more than `vertex_budget` vertices is
// measured on a decimated copy. Indexing and queries use the default; another budget is
// for measuring what decimation costs (benchmarks/micro_benchmarks).
ShapeDescriptor describe_shape(const Mesh& mesh, const DescriptorParams& params,
                               int vertex_budget = describe_vertex_budget);

// describe_shape for a mesh error messages call `name` (its path, or "(V, F) arrays"): a
// mesh the geodesics refuse throws std::invalid_argument "NAME: ...".
ShapeDescriptor describe_named_shape(const Mesh& mesh, const std::string& name,
                                     const DescriptorParams& params);

// The size check of every front end: throws std::invalid_argument "NAME: too small, yields
// U samples where SYMBOL = NEEDED are needed" when `shape` has fewer than `needed` samples
// (SYMBOL: M for a source or scan, N for a target).
void require_samples(const ShapeDescriptor& shape, int needed, const std::string& symbol,
                     const std::string& name);

// The same surface measured in another unit: the intrinsic lengths (geodesics, sample
// radii, boundary distances, which stand for geodesic ones) times `factor`, the area times
// its square; samples, positions and normals stay.
void rescale_intrinsic(ShapeDescriptor& shape, double factor);

}  // namespace isopart
