// The matching pipeline on one pair of shape descriptors: the paper's K best sparse maps
// between extremities (§4) and scale kappa (eq. 6), then one dense map per candidate.
// isopart's default refines each candidate's dense map (map_refinement.hpp) and chooses
// the candidate whose refined map verifies best (verification.hpp), orientation-preserving
// first (orientation.hpp), composing a reversing one with the target's mirror self-map.
// The paper's rule (verify = false, use_orientation = false): least D̂_iso (eq. 7).
#pragma once

#include <utility>
#include <vector>

#include "combinatorial_search.hpp"
#include "map_refinement.hpp"
#include "shape_descriptor.hpp"
#include "verification.hpp"

namespace isopart {

// Pairs of sample indices (source sample i, target sample j) into the two sequences.
using SampleCorrespondence = std::vector<std::pair<int, int>>;
// Pairs of vertex numbers of the two input files.
using FileVertexCorrespondence = std::vector<std::pair<int, int>>;

inline constexpr int paper_target_extremities = 10;
inline constexpr int paper_candidates = 5;

struct MatchParams {
  // M: first M samples of the source (query) sequence. More samples make each sparse map
  // more specific and the search costlier; 6 chose fewer right maps than 5
  // (docs/experiments/2026-12-14-matcher-verification-tolerances.md).
  int source_samples = 5;
  // N: first N samples of the target sequence. The paper uses 10 and suggests more for
  // partial queries (§8); 16, the stored extremity block, was better on every synthetic
  // benchmark preset (partial flips and D_grd, P@1 and mAP; complete pairs unchanged).
  int target_extremities = stored_extremity_count;
  // K best sparse maps kept. The paper keeps 5; a right map is far more often among the
  // best hundred, and the verification finds it there. More candidates make a right one
  // likelier to be kept but cost stage 2's matching time in proportion; past 200 they
  // gained nothing (docs/experiments/2026-12-15-sparse-candidates-k.md).
  int candidates = 200;
  DistortionMeasure measure = DistortionMeasure::scale_invariant;
  // Choose among candidates by surface orientation first, and add the best candidate
  // composed with the target's mirror self-map when it is reversing.
  bool use_orientation = true;
  // Refine every candidate's dense map and choose by its verification score; false: the
  // paper's one-shot dense map and least D̂_iso (eq. 7).
  bool verify = true;
  // Refinement rounds of every candidate before the shortlist, and candidates refined
  // fully. More of either costs time; neither chose more right maps
  // (docs/experiments/2026-12-14-matcher-verification-tolerances.md).
  int screening_rounds = 1;
  int shortlist = 3;
  // Candidates are ordered by verified merit (score times pair consistency) times
  // exp(-w x chord imbalance). A larger w trusts how the pairs bend over how consistent
  // they are; 0 leaves the merit geodesic only. Chosen among 0 to 25
  // (docs/experiments/2026-12-15-chord-imbalance.md).
  double chord_imbalance_weight = 10;
  RefinementParams refinement;
};

// The paper's pipeline: N = 10, K = 5, least D̂_iso, no orientation step, no verification.
MatchParams paper_match_params();

struct DenseMap {
  SampleCorrespondence pairs;
  double dhat_iso = 0;  // eq. 7
};

struct MatchCandidate {
  SparseMap sparse;  // its target samples may lie beyond N when mirror-composed
  double kappa = 0;  // eq. 6 on the sparse map, or re-estimated by the refinement
  DenseMap dense;
  double orientation = 0;        // orientation consistency of the dense map (+1 preserving)
  Verification verification;     // of the dense map
  bool mirror_composed = false;  // a reversing candidate composed with the target's mirror
  bool shortlisted = false;      // on the shortlist: refined fully
  // Chord imbalance of the dense map (chord_balance.hpp): how far its bending between
  // matched samples differs from the target's; 0 when it cannot be measured.
  double chord_imbalance = 0;
};

struct MatchResult {
  std::vector<MatchCandidate> candidates;  // the K best sparse maps first, best first
  int chosen = 0;
  double seconds_combinatorial = 0;
  double seconds_dense = 0;

  const MatchCandidate& best() const { return candidates[chosen]; }
  const SparseMap& sparse() const { return best().sparse; }
  const DenseMap& dense() const { return best().dense; }
  double kappa() const { return best().kappa; }
  double score() const { return best().verification.score; }
};

// What isopart's rule orders candidates by: verified_merit (verification.hpp) times
// exp(-params.chord_imbalance_weight x chord_imbalance).
double candidate_merit(const Verification& verification, double chord_imbalance,
                       const MatchParams& params);

// Throws std::invalid_argument when a sequence is shorter than M or N.
MatchResult match_shapes(const ShapeDescriptor& source, const ShapeDescriptor& target,
                         const MatchParams& params);

// Sample-index pairs -> pairs of vertex numbers in the two input files.
FileVertexCorrespondence to_file_vertices(const SampleCorrespondence& pairs,
                                          const ShapeDescriptor& source,
                                          const ShapeDescriptor& target);
// The sparse map as sample-index pairs (i, target_of[i]).
SampleCorrespondence sample_pairs(const SparseMap& map);

// The target samples a map's distortion is measured among: the first N, and as many more
// as the map reaches (a mirror-composed map's targets may lie beyond N).
int reached_target_samples(const SampleCorrespondence& pairs, int n);

}  // namespace isopart
