// Evaluation against ground truth (§7).
#pragma once

#include <utility>
#include <vector>

#include "geodesics.hpp"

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

}  // namespace isopart
