// Verification of a dense correspondence from a scan into a stored shape: the score that
// tells a right map from a wrong one (choosing among sparse candidates) and a right shape
// from a wrong one (re-ranking stored shapes), where D̂_iso (eq. 7) cannot: a mean is
// dominated by the few bad pairs every map has, while a wrong map is wrong everywhere.
//
// 1. Consistency. For correspondences (s_a, t_a), (s_b, t_b) the pair error is
//      e_ab = g_S(s_a, s_b) / kappa - g_T(t_a, t_b)   (target diameter = 1).
//    On a part of the target a geodesic can only get longer (a detour around a cut or a
//    hole), never shorter: the pair is consistent when -shorter <= e_ab <= longer. A
//    correspondence is an inlier when consistent with `inlier_support` of the others.
// 2. Explanation of the target. A scan sample at distance b from the scan's boundary
//    vouches for the surface within b around it: a target sample within b / kappa of an
//    inlier's image should have a preimage. Target samples farther than `covered` * r
//    from every image, yet within such reach, are unexplained: the stored shape has
//    surface where the scan says there is none (a longer tail, longer limbs).
// Score = inliers / (scan samples + unexplained target samples), in [0, 1]: the
// intersection over union of what the scan and the map's image agree on.
// 3. Fit: the mean over all pairs of min(|e_ab|, truncation), a robust D̂_iso that ranks
//    stored shapes (how well the scan can lie on a shape, whichever way round).
#pragma once

#include <utility>
#include <vector>

#include "shape_descriptor.hpp"

namespace isopart {

struct VerificationParams {
  // Tolerated shortening of a scan geodesic and tolerated lengthening (cuts and holes
  // make detours), × target diameter. They must exceed the sampling's own error: a scan
  // sample and its stored match are up to half a dense radius apart (about 0.04 of the
  // diameter on a body). Tighter tolerances reject right pairs the sampling displaced;
  // looser ones accept wrong maps. Every value on either side chose fewer right maps
  // (docs/experiments/2026-12-14-matcher-verification-tolerances.md).
  double shorter = 0.045;
  double longer = 0.08;
  double inlier_support = 0.6;
  double covered = 1.5;     // × target dense radius: a target sample this near an image is covered
  double truncation = 0.1;  // of the fit's pair errors (× target diameter)
};

struct Verification {
  double pair_consistency = 0;  // fraction of consistent correspondence pairs
  int inliers = 0;
  int unexplained = 0;       // target samples the scan should have covered and did not
  double score = 0;          // inliers / (source samples + unexplained)
  double fit = 1;            // mean truncated pair error, × target diameter (lower is better)
  std::vector<char> inlier;  // per correspondence
};

struct DenseSets {
  int source_samples = 0;  // the scan's dense prefix the map should cover
  int target_samples = 0;  // the target's dense prefix
  double target_radius = 0;
};

// `pairs` are (source sample, target sample) indices into the two sequences.
Verification verify_correspondence(const ShapeDescriptor& source, const ShapeDescriptor& target,
                                   const std::vector<std::pair<int, int>>& pairs, double kappa,
                                   const DenseSets& sets, const VerificationParams& params = {});

// The order of verified maps: score times pair consistency, the share of the scan a map
// explains times the share of its pairs that agree (higher is better).
double verified_merit(const Verification& v);

// The correspondences `v` marks as inliers, in their order (`v` verified `pairs`).
std::vector<std::pair<int, int>> verified_pairs(const std::vector<std::pair<int, int>>& pairs,
                                                const Verification& v);

// A robust kappa (eq. 6 made robust): the scale that minimises the summed absolute pair
// error sum |g_S / kappa - g_T| over all pairs of the given correspondences (a weighted
// median, exact). 0 when no pair has a positive source geodesic. Another `quantile` q
// takes the ratio g_T / g_S at weight share q instead of the median (q > 0.5: a smaller
// kappa, for a source whose geodesics detour and so can only be too long).
double robust_scale_factor(const Eigen::MatrixXd& source_geodesics,
                           const Eigen::MatrixXd& target_geodesics,
                           const std::vector<std::pair<int, int>>& pairs, double quantile = 0.5);

}  // namespace isopart
