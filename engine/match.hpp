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
  // M: first M samples of the source (query) sequence. M = 6 chose 269 right partial maps
  // of 450 against 274 (real-like seeds 1-9, verification_study -M).
  int source_samples = 5;
  // N: first N samples of the target sequence. The paper uses 10 and suggests more for
  // partial queries (§8); 16, the stored extremity block, was better on every synthetic
  // benchmark preset (partial flips and D_grd, P@1 and mAP; complete pairs unchanged).
  int target_extremities = stored_extremity_count;
  // K best sparse maps kept. The paper keeps 5; a right map is far more often among the
  // best hundred, and the verification finds it there. Measured on the real-like preset's
  // 50 partials (isopart bench): K = 40 had a right candidate for 42 and chose 27 right
  // maps, K = 120 46 and 30. With the chord term in the merit, over seeds 1-9
  // (verification_study, 450 partial pairs): K = 120, 160, 200, 300 chose 259, 263, 268,
  // 267 right maps (200: 269 with lengths perturbed by 1e-7, against 261 at 120); complete
  // pairs 270 and 269 of 360 at 120 and 200. Stage 2's matching costs about 1.3 times as
  // much at 200 as at 120 (with the Jonker-Volgenant assignment).
  int candidates = 200;
  DistortionMeasure measure = DistortionMeasure::scale_invariant;
  // Choose among candidates by surface orientation first, and add the best candidate
  // composed with the target's mirror self-map when it is reversing.
  bool use_orientation = true;
  // Refine every candidate's dense map and choose by its verification score; false: the
  // paper's one-shot dense map and least D̂_iso (eq. 7).
  bool verify = true;
  // Refinement rounds of every candidate before the shortlist, and candidates refined
  // fully. On real-like seeds 1-9 (450 partial pairs) 2 screening rounds chose the same
  // 274 right maps and a shortlist of 5 chose 267.
  int screening_rounds = 1;
  int shortlist = 3;
  // Candidates are ordered by verified merit (score times pair consistency) times
  // exp(-w x chord imbalance). Chosen among 0, 5, 10, 15, 25 on the real-like preset
  // (verification_study, seeds 1-9, 450 partial pairs): right maps 232 -> 259 at w = 10
  // (260 at 5, 262 at 15; 234 -> 261 with lengths perturbed by 1e-7), complete pairs
  // 268 -> 270 of 360.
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
  bool refined = false;          // went through the full refinement (the shortlist)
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
