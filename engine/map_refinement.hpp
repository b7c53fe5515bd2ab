// Iterative refinement of a dense correspondence (beyond the paper's §5): the paper
// builds its dense map once, from the M trusted pairs of a sparse map. Here that map is
// only the first round. Each further round takes the inliers of the last map (by the
// verification of verification.hpp) as trusted pairs, re-estimates kappa from them, and
// solves the assignment again with costs
//   c_ij = mean over trusted pairs (a, b) of min(|g_S(ŝ_i, a) / kappa - g_T(t̂_j, b)|, tau),
// in units of the target's maximum geodesic (eq. 5 against many trusted pairs, truncated so
// that the few wrong anchors cannot dominate). A right seed converges to a map consistent
// over the whole scan; a wrong seed stays inconsistent, and the verification score tells
// them apart.
#pragma once

#include <utility>
#include <vector>

#include "shape_descriptor.hpp"
#include "verification.hpp"

namespace isopart {

struct RefinementParams {
  int rounds = 3;                 // rounds after the paper's first dense map
  double cost_truncation = 0.08;  // tau, × target diameter
  // The weight share at which kappa is re-fitted to the inliers' ratios g_T / g_S
  // (robust_scale_factor) for a source with a boundary (a scan or a crop, whose geodesics
  // can only be too long where they detour round its holes); 0.5, the weighted median, for
  // a closed source always.
  double scan_scale_quantile = 0.5;
  VerificationParams verification;
};

struct RefinedMap {
  std::vector<std::pair<int, int>> pairs;  // (source sample, target sample)
  double kappa = 0;
  Verification verification;
  int source_dense_samples = 0;
  int target_dense_samples = 0;
  int rounds = 0;  // rounds run (the first dense map counts as round 0)
};

// `seed` holds (source sample, target sample) pairs (a sparse map); `kappa` its eq. 6 scale.
// The dense sets are the prefixes of radius `target_radius` (target) and kappa times it
// (source, with the current kappa). Returns the best-verified map of all rounds.
RefinedMap refine_dense_map(const ShapeDescriptor& source, const ShapeDescriptor& target,
                            const std::vector<std::pair<int, int>>& seed, double kappa,
                            double target_radius, const RefinementParams& params = {});

}  // namespace isopart
