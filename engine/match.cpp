#include "match.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "chord_balance.hpp"
#include "dense_matching.hpp"
#include "distortion.hpp"
#include "mirror_symmetry.hpp"
#include "orientation.hpp"
#include "stopwatch.hpp"

namespace isopart {

MatchParams paper_match_params() {
  MatchParams params;
  params.target_extremities = paper_target_extremities;
  params.candidates = paper_candidates;
  params.use_orientation = false;
  params.verify = false;
  return params;
}

int reached_target_samples(const SampleCorrespondence& pairs, int n) {
  int extent = n;
  for (const auto& [s, t] : pairs) extent = std::max(extent, t + 1);
  return extent;
}

SampleCorrespondence sample_pairs(const SparseMap& map) {
  SampleCorrespondence pairs;
  for (int i = 0; i < static_cast<int>(map.target_of.size()); ++i)
    pairs.emplace_back(i, map.target_of[i]);
  return pairs;
}

FileVertexCorrespondence to_file_vertices(const SampleCorrespondence& pairs,
                                          const ShapeDescriptor& source,
                                          const ShapeDescriptor& target) {
  FileVertexCorrespondence file_pairs;
  for (const auto& [s, t] : pairs)
    file_pairs.emplace_back(source.sample_file_vertex_ids[s], target.sample_file_vertex_ids[t]);
  return file_pairs;
}

// A candidate's merit: verified_merit (score times pair consistency) times
// exp(-w x chord imbalance). Ordering by the score first gave a map that explains all of
// the scan with pairs 0.80 consistent precedence over one that explains 0.98 of it with
// pairs 0.95 consistent (the score saturates at 1 on most candidates); the product weighs
// both (docs/experiments/2026-12-15-merit-score-times-consistency.md). The chord term
// (MatchParams) sees what geodesics between samples cannot: a map whose pairs bend unlike
// the target's is folded, or on the wrong limb of two of one length.
double candidate_merit(const Verification& verification, double chord_imbalance,
                       const MatchParams& params) {
  return verified_merit(verification) * std::exp(-params.chord_imbalance_weight * chord_imbalance);
}

namespace {

struct PairContext {
  const ShapeDescriptor& source;
  const ShapeDescriptor& target;
  const MatchParams& params;
  double radius;  // the target's dense radius; kappa times it on the source
  Eigen::MatrixXd source_chord_ratios, target_chord_ratios;  // log_chord_ratios
};

// The target's symmetric self-maps, found the first time they are needed.
class LazySymmetries {
 public:
  explicit LazySymmetries(const ShapeDescriptor& target) : target_(target) {}
  const SelfSymmetries& get() {
    if (!symmetries_) symmetries_ = self_symmetries(target_);
    return *symmetries_;
  }
  // The left-right mirror; null when the target shows none.
  const MirrorSelfMap* left_right() {
    return get().left_right.mirror_of.empty() ? nullptr : &get().left_right;
  }

 private:
  const ShapeDescriptor& target_;
  std::optional<SelfSymmetries> symmetries_;
};

void set_dense(MatchCandidate& c, const PairContext& pair, SampleCorrespondence pairs,
               const DenseSets& sets) {
  const Eigen::MatrixXd& gs = pair.source.samples.geodesics;
  const Eigen::MatrixXd& gt = pair.target.samples.geodesics;
  c.dense.dhat_iso = dense_distortion(gs, gt, pairs, c.kappa, pair.target.samples.max_geodesic);
  c.verification = verify_correspondence(pair.source, pair.target, pairs, c.kappa, sets,
                                         pair.params.refinement.verification);
  // Orientation from the verified correspondences only: a wrong pair among the nearest
  // neighbours turns its frames at random.
  const SampleCorrespondence inliers = verified_pairs(pairs, c.verification);
  c.orientation =
      orientation_consistency(pair.source, pair.target, inliers.size() >= 3 ? inliers : pairs);
  c.chord_imbalance =
      chord_imbalance(pair.source_chord_ratios, pair.target_chord_ratios, pair.target, pairs)
          .value_or(0);
  c.dense.pairs = std::move(pairs);
}

// The paper's dense map (§5) from the candidate's sparse map.
void densify_once(MatchCandidate& c, const PairContext& pair) {
  DenseMatch dense =
      dense_match(pair.source, pair.target, sample_pairs(c.sparse), c.kappa, pair.radius);
  set_dense(c, pair, std::move(dense.pairs),
            {dense.source_dense_samples, dense.target_dense_samples, pair.radius});
}

// The refined dense map from `seed` (the sparse map, or a composed dense map).
void densify_refined(MatchCandidate& c, const PairContext& pair, const SampleCorrespondence& seed,
                     int rounds) {
  RefinementParams refinement = pair.params.refinement;
  refinement.rounds = rounds;
  RefinedMap map =
      refine_dense_map(pair.source, pair.target, seed, c.kappa, pair.radius, refinement);
  c.kappa = map.kappa;
  set_dense(c, pair, std::move(map.pairs),
            {map.source_dense_samples, map.target_dense_samples, pair.radius});
}

// Index of the best candidate among those accepted by `allowed`; -1 when none.
template <typename Better, typename Allowed>
int best_candidate(const std::vector<MatchCandidate>& candidates, Better better, Allowed allowed) {
  int best = -1;
  for (int c = 0; c < static_cast<int>(candidates.size()); ++c)
    if (allowed(candidates[c]) && (best < 0 || better(candidates[c], candidates[best]))) best = c;
  return best;
}

bool less_dhat(const MatchCandidate& a, const MatchCandidate& b) {
  return a.dense.dhat_iso < b.dense.dhat_iso;
}
// `c`'s sparse map with every target sample replaced by its mirror image (its dense map is
// made afresh from it); nullopt when the mirror of a sparse target is unknown.
std::optional<MatchCandidate> mirror_composed(const MatchCandidate& c,
                                              const MirrorSelfMap& mirror) {
  MatchCandidate composed;
  composed.sparse = c.sparse;
  for (int& t : composed.sparse.target_of) {
    t = t < static_cast<int>(mirror.mirror_of.size()) ? mirror.mirror_of[t] : -1;
    if (t < 0) return std::nullopt;
  }
  composed.mirror_composed = true;
  return composed;
}

// The paper's rule (eq. 7), with isopart's orientation step when asked for.
int choose_by_dhat(std::vector<MatchCandidate>& candidates, const PairContext& pair,
                   const Eigen::MatrixXd& search_source, LazySymmetries& symmetries) {
  const auto any = [](const MatchCandidate&) { return true; };
  const auto preserving = [](const MatchCandidate& c) { return c.orientation > 0; };
  int chosen = best_candidate(candidates, less_dhat, any);  // eq. 7
  if (!pair.params.use_orientation) return chosen;
  const MirrorSelfMap* mirror =
      candidates[chosen].orientation <= 0 ? symmetries.left_right() : nullptr;
  if (mirror) {
    if (auto composed = mirror_composed(candidates[chosen], *mirror)) {
      const SampleCorrespondence sparse = sample_pairs(composed->sparse);
      const int extent = reached_target_samples(sparse, pair.params.target_extremities);
      composed->sparse.distortion =
          distortion(pair.params.measure, search_source,
                     pair.target.samples.geodesics.topLeftCorner(extent, extent), sparse);
      composed->kappa =
          scale_factor(pair.source.samples.geodesics, pair.target.samples.geodesics, sparse);
      densify_once(*composed, pair);
      candidates.push_back(std::move(*composed));
    }
  }
  if (const int p = best_candidate(candidates, less_dhat, preserving); p >= 0) chosen = p;
  return chosen;
}

// The verified correspondences of `c`, each marked when its neighbourhood votes
// orientation-reversing (orientation.hpp, summed over its `smoothing` nearest verified
// correspondences): the regions a mirror self-map should repair.
struct ReversedRegions {
  SampleCorrespondence inliers;
  std::vector<char> reversed;  // per inlier
};
ReversedRegions reversed_regions(const MatchCandidate& c, const PairContext& pair) {
  ReversedRegions regions;
  regions.inliers = verified_pairs(c.dense.pairs, c.verification);
  regions.reversed = reversed_neighbourhoods(pair.source, pair.target, regions.inliers);
  return regions;
}

// The verified correspondences with each reversed one sent to the mirror of its image: a
// wholly mirrored map becomes the mirror-composed map; a map with one mirrored limb or
// half loses only that flip. nullopt when nothing changes.
std::optional<SampleCorrespondence> repaired_through(const ReversedRegions& regions,
                                                     const MirrorSelfMap& mirror) {
  SampleCorrespondence repaired;
  bool changed = false;
  for (std::size_t i = 0; i < regions.inliers.size(); ++i) {
    const auto [s, t] = regions.inliers[i];
    const int image = t < static_cast<int>(mirror.mirror_of.size()) ? mirror.mirror_of[t] : -1;
    if (regions.reversed[i] && image >= 0) {
      repaired.emplace_back(s, image);
      changed = true;
    } else {
      repaired.emplace_back(s, t);
    }
  }
  if (!changed) return std::nullopt;
  return repaired;
}

// isopart's rule: screen every candidate with a short refinement, refine a shortlist
// fully, repair the mirrored regions of each, and choose the best verified among the
// orientation-preserving maps.
int choose_by_verification(std::vector<MatchCandidate>& candidates, const PairContext& pair,
                           LazySymmetries& symmetries) {
  const MatchParams& params = pair.params;
  for (MatchCandidate& c : candidates)
    densify_refined(c, pair, sample_pairs(c.sparse), params.screening_rounds);
  const auto better_verified = [&](const MatchCandidate& a, const MatchCandidate& b) {
    return candidate_merit(a.verification, a.chord_imbalance, params) >
           candidate_merit(b.verification, b.chord_imbalance, params);
  };
  std::vector<int> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return better_verified(candidates[a], candidates[b]); });
  std::vector<SampleCorrespondence> shortlisted;
  std::vector<int> shortlisted_ids;
  for (int c : order) {
    if (static_cast<int>(shortlisted.size()) >= params.shortlist) break;
    MatchCandidate& candidate = candidates[c];
    // Candidates that screened to the same dense map converge to the same result.
    if (std::find(shortlisted.begin(), shortlisted.end(), candidate.dense.pairs) !=
        shortlisted.end())
      continue;
    shortlisted.push_back(candidate.dense.pairs);
    densify_refined(candidate, pair, candidate.dense.pairs, params.refinement.rounds);
    candidate.shortlisted = true;
    shortlisted_ids.push_back(c);
  }
  if (params.use_orientation)
    for (const int c : shortlisted_ids) {
      if (candidates[c].orientation >= 1) continue;
      // Each reversing self-map repairs a different flip: the left-right mirror a map that
      // swapped the sides, the front-back mirror one that swapped front and back.
      const ReversedRegions regions = reversed_regions(candidates[c], pair);
      for (const MirrorSelfMap* mirror : symmetries.get().reversing()) {
        const std::optional<SampleCorrespondence> seed = repaired_through(regions, *mirror);
        if (!seed) continue;
        MatchCandidate repaired = candidates[c];
        densify_refined(repaired, pair, *seed, params.refinement.rounds);
        repaired.mirror_composed = true;
        candidates.push_back(std::move(repaired));
      }
    }
  const auto is_shortlisted = [](const MatchCandidate& c) { return c.shortlisted; };
  int chosen = best_candidate(candidates, better_verified, is_shortlisted);
  if (!params.use_orientation) return chosen;
  const auto shortlisted_preserving = [](const MatchCandidate& c) {
    return c.shortlisted && c.orientation > 0;
  };
  if (const int p = best_candidate(candidates, better_verified, shortlisted_preserving); p >= 0)
    chosen = p;
  return chosen;
}

}  // namespace

MatchResult match_shapes(const ShapeDescriptor& source, const ShapeDescriptor& target,
                         const MatchParams& params) {
  const int m = params.source_samples, n = params.target_extremities;
  if (source.samples.size() < m)
    throw std::invalid_argument("source has " + std::to_string(source.samples.size()) +
                                " samples, fewer than M = " + std::to_string(m));
  if (target.samples.size() < n)
    throw std::invalid_argument("target has " + std::to_string(target.samples.size()) +
                                " samples, fewer than N = " + std::to_string(n));

  MatchResult result;
  auto start = std::chrono::steady_clock::now();
  SearchProblem problem;
  problem.source_geodesics = source.samples.geodesics.topLeftCorner(m, m);
  problem.target_geodesics = target.samples.geodesics.topLeftCorner(n, n);
  problem.measure = params.measure;
  problem.k = params.candidates;
  for (SparseMap& map : k_best_maps_branch_and_bound(problem)) {
    MatchCandidate c;
    c.kappa = scale_factor(source.samples.geodesics, target.samples.geodesics, sample_pairs(map));
    c.sparse = std::move(map);
    result.candidates.push_back(std::move(c));
  }
  result.seconds_combinatorial = seconds_since(start);

  start = std::chrono::steady_clock::now();
  const PairContext pair{source,
                         target,
                         params,
                         target.dense_radius(),
                         log_chord_ratios(source),
                         log_chord_ratios(target)};
  LazySymmetries symmetries(target);
  if (params.verify) {
    result.chosen = choose_by_verification(result.candidates, pair, symmetries);
  } else {
    for (MatchCandidate& c : result.candidates) densify_once(c, pair);
    result.chosen = choose_by_dhat(result.candidates, pair, problem.source_geodesics, symmetries);
  }
  result.seconds_dense = seconds_since(start);
  return result;
}

}  // namespace isopart
