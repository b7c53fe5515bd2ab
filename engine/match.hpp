// The paper's pipeline on one pair of shape descriptors (§4, §5): K best sparse maps
// between extremities, scale kappa, one dense map per candidate, choice by D̂_iso.
#pragma once

#include <utility>
#include <vector>

#include "combinatorial_search.hpp"
#include "shape_descriptor.hpp"

namespace isopart {

struct MatchParams {
  int source_samples = 5;  // M: first M samples of the source (query) sequence
  // N: first N samples of the target sequence. The paper uses 10 and suggests more for
  // partial queries (§8); 16, the stored extremity block, was better on every synthetic
  // benchmark preset (partial flips and D_grd, P@1 and mAP; complete pairs unchanged).
  int target_extremities = 16;
  int candidates = 5;  // K best sparse maps kept and densified
  DistortionMeasure measure = DistortionMeasure::scale_invariant;
  double dense_radius_factor = 0.17;  // r = factor * sqrt(A_target / pi)
  // Choose among candidates by surface orientation first (orientation.hpp), and add the
  // best candidate composed with the target's mirror self-map when it is reversing.
  // false: the paper's rule, least D̂_iso only (eq. 7).
  bool use_orientation = true;
};

// Pairs of sample indices (source sample i, target sample j) into the two sequences.
using SampleCorrespondence = std::vector<std::pair<int, int>>;

struct DenseMap {
  SampleCorrespondence pairs;
  double dhat_iso = 0;  // eq. 7
};

struct MatchResult {
  std::vector<SparseMap> candidates;  // the K best sparse maps, best first (eq. 1 or 4)
  std::vector<double> kappas;         // eq. 6 for each candidate
  std::vector<DenseMap> dense_maps;   // one per candidate
  std::vector<double> orientations;   // orientation consistency of each dense map
  // With use_orientation, a last candidate may be added: candidate `mirrored_from`
  // composed with the target's mirror self-map (its target samples may lie beyond N).
  int mirrored_from = -1;
  int chosen = 0;  // least D̂_iso (eq. 7), among orientation-preserving ones if any
  double seconds_combinatorial = 0;
  double seconds_dense = 0;

  const SparseMap& sparse() const { return candidates[chosen]; }
  const DenseMap& dense() const { return dense_maps[chosen]; }
  double kappa() const { return kappas[chosen]; }
};

constexpr int paper_target_extremities = 10;

// N for a run: `requested` when > 0, else the paper's 10 with its rule, else the default.
int target_extremities_for(int requested, bool paper_rule);

// Throws std::invalid_argument when a sequence is shorter than M or N.
MatchResult match_shapes(const ShapeDescriptor& source, const ShapeDescriptor& target,
                         const MatchParams& params);

// Sample-index pairs -> pairs of vertex numbers in the two input files.
std::vector<std::pair<int, int>> to_file_vertices(const SampleCorrespondence& pairs,
                                                  const ShapeDescriptor& source,
                                                  const ShapeDescriptor& target);
// The sparse map as sample-index pairs (i, target_of[i]).
SampleCorrespondence sample_pairs(const SparseMap& map);

}  // namespace isopart
