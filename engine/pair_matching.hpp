// One pair of meshes matched as `isopart match` and the Python module's match do it: both
// described more densely than a store's shapes (pair_radius_factor), each checked to have
// the samples the matcher needs (M for the source, N for the target), then match_shapes.
// The matcher's parameters are built here from what a user chooses (MatchChoices), for
// `query` and `bench` too.
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "match.hpp"
#include "vertex_map.hpp"

namespace isopart {

// The most sparse candidates (K) a user may ask to densify (`-K`, Python's `candidates`).
inline constexpr int max_candidates = 1000;

// The matcher as a user chooses it; 0 for N or K is the default (the paper's with `paper`).
struct MatchChoices {
  int source_samples = MatchParams{}.source_samples;  // M
  int target_extremities = 0;                         // N
  int candidates = 0;                                 // K
  DistortionMeasure measure = DistortionMeasure::scale_invariant;
  bool paper = false;  // the paper's pipeline: N = 10, K = 5, least D̂_iso (eq. 7)
  bool verify = true;  // false: isopart's N, K and orientation step, least D̂_iso
  // RefinementParams::scan_scale_quantile; NaN: the default.
  double scan_scale_quantile = std::numeric_limits<double>::quiet_NaN();
};

// The engine's parameters for `choices`; `target_samples` > 0 caps the default N at what a
// small target has.
MatchParams match_params(const MatchChoices& choices, int target_samples = 0);

struct PairMatchOptions {
  MatchChoices match;
  GeodesicBackend backend = GeodesicBackend::heat;
  std::optional<double> radius_factor;  // unset: pair_radius_factor(match.paper)
  // DescriptorParams::close_notches for both meshes: a range scan's ragged silhouette
  // lengthens its paths, and kappa with them, unless its notches are closed
  // (docs/experiments/2026-12-25-boundary-notches.md).
  bool close_notches = true;

  // The dense radius factor both meshes are described with.
  double dense_radius_factor() const;
  // Whether both are described with their notches closed (close_notches, not the paper's).
  bool closes_notches() const { return close_notches && !match.paper; }
};

struct PairMatch {
  ShapeDescriptor source_shape, target_shape;
  MatchParams params;  // match_params(options.match, the target's samples)
  MatchResult result;
  // The chosen dense map extended to every source vertex (vertex_map.hpp): image[v] = the
  // target vertex of source vertex v, internal ids, -1 for none.
  std::vector<int> vertex_image;
  double describe_seconds = 0;    // both descriptors
  double vertex_map_seconds = 0;  // the extension to every vertex
};

// `source_name` and `target_name` (paths, or "(V, F) arrays") name the mesh in the
// std::invalid_argument thrown for a mesh the geodesics refuse or one too small.
PairMatch match_meshes(const Mesh& source, const std::string& source_name, const Mesh& target,
                       const std::string& target_name, const PairMatchOptions& options);

}  // namespace isopart
