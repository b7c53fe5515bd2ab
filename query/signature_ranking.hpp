// Stage 1 by pair signature: the stored shapes whose pair signature (engine/pair_signature.hpp)
// lies nearest the scan's survive to stage 2. A crop shares its shape's signature wherever
// it is cut, where a crop's five first samples often have no counterpart among its shape's
// extremities, which the paper's stage 1 (ranking.hpp) maps them into
// (docs/experiments/2026-12-24-pair-signature-survivors.md).
#pragma once

#include <span>
#include <vector>

#include "ranking.hpp"

namespace isopart {

// Which score picks stage 1's survivors (and orders the shapes stage 2 does not match).
enum class SurvivorSelection {
  // The two rankings below taken in turn (first by signature, first by distortion, second
  // by signature, ...; a shape once): the signature finds a crop's own model, D_iso finds
  // its class in another pose more often than the signature does (isopart's default).
  both,
  pair_signature,  // least signature distance
  distortion,      // least D_iso of the best sparse map (the paper's stage 1)
};

struct SignatureRanked {
  int block = 0;        // index into the blocks given
  double distance = 0;  // signature_distance to the scan
  SparseMap best;       // the shape's least distorted map, as rank_shapes finds it
};

// The params.top shapes of least signature distance (ties by name), among those with a
// signature and at least M samples, each with its least distorted map (none worse than
// params.max_distortion, or the shape is left out), in that order. The ranking is exact: every
// shape's distance is computed.
std::vector<SignatureRanked> rank_by_signature(const Eigen::MatrixXd& query_geodesics,
                                               std::span<const float> scan_signature,
                                               const std::vector<ExtremityBlock>& blocks,
                                               const RankingParams& params,
                                               RankingStats* stats = nullptr);

// The rank order of signature-ranked hits: lower distance first, ties by name.
bool signature_ranks_before(double distance_a, const std::string& name_a, double distance_b,
                            const std::string& name_b);

}  // namespace isopart
