// Evaluation against ground truth (§7).
#pragma once

#include <utility>
#include <vector>

#include "geodesics.hpp"
#include "mesh.hpp"

namespace isopart {

// Ground truth: ground_truth[s] = target file vertex of source file vertex s (-1: none).
std::vector<int> read_ground_truth(const std::string& path);

// eq. 8: mean over (source, target) file-vertex pairs of the target geodesic between the
// true image of the source vertex and its match, divided by target_max_geodesic. Pairs
// whose source has no ground truth are skipped; returns NaN when none is left.
// The terms of eq. 8, one per counted pair, in pair order: the target geodesic between
// the true image and the match divided by target_max_geodesic (the dense error curve).
std::vector<double> ground_truth_errors(const std::vector<std::pair<int, int>>& file_pairs,
                                        const std::vector<int>& ground_truth, const Mesh& target,
                                        const GeodesicSolver& target_solver,
                                        double target_max_geodesic);
double ground_truth_distortion(const std::vector<std::pair<int, int>>& file_pairs,
                               const std::vector<int>& ground_truth, const Mesh& target,
                               const GeodesicSolver& target_solver, double target_max_geodesic);

// A per-vertex map scored as the partial-matching benchmarks score it (SHREC'16, Cosmo et
// al.): for every source file vertex with a truth, the target geodesic between its image
// and its true image over sqrt(area) of the target (at its own scale). Geodesics are
// measured along the target's edges (an upper bound), each search ending once it reaches
// the true images it is asked for.
struct VertexMapErrors {
  std::vector<double> errors;  // one per mapped vertex with a truth, in source file order
  int with_truth = 0;          // source vertices whose truth is a target vertex
  int mapped = 0;              // of those, the ones with an image (errors.size())
};
// `file_map[f]` = target file vertex of source file vertex f (-1: none).
VertexMapErrors vertex_map_errors(const std::vector<int>& file_map,
                                  const std::vector<int>& ground_truth, const Mesh& target);

// The figures reported: mean error x 100 over the mapped vertices, and the fractions of the
// vertices with a truth whose image lies within 0.05, 0.1 and 0.25 (a vertex without an
// image is within none); NaN and zeros when no vertex has a truth.
struct VertexMapScore {
  double mean_error_x100 = 0;
  double within_005 = 0, within_01 = 0, within_025 = 0;
  double mapped_fraction = 0;
  int with_truth = 0;
};
VertexMapScore vertex_map_score(const VertexMapErrors& errors);

// The error curve: fraction of the vertices with a truth within each of `thresholds`.
std::vector<double> fraction_within(const VertexMapErrors& errors,
                                    const std::vector<double>& thresholds);

}  // namespace isopart
