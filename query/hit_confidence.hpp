// A hit's confidence: the probability that a matched hit is of the query's class (class, not
// instance: whether the store holds the scan's own model cannot be known at query time),
// from terms stage 2 measured for it and for the other survivors. A logistic model over a
// few of them, fitted outside the product on development queries (scripts/fit-hit-confidence;
// the fit and its check: docs/experiments/2026-12-25-hit-confidence.md).
//
// Margins say more than raw scores: a right hit's s2 (stage2_scoring.hpp) stands apart from
// the s2 of the survivors of other classes, and the other re-ranked hits share its label. A
// label that most stored shapes have is shared by chance, so its share of the store counts
// against it. Hits of stage 1 only, and hits under the paper's rule (whose scores are on
// another scale), have no confidence.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace isopart {

// The terms of one matched hit the confidence is computed from.
struct ConfidenceEvidence {
  // ln(s2 of the best compared survivor of another label / s2 of this hit), within
  // ±margin_cap (margin_cap when every compared survivor has this hit's label).
  double label_margin = 0;
  // The fraction of the other re-ranked hits (the first Stage2Scoring::rerank_count of the
  // list) that have this hit's label; 0 when there are none.
  double label_agreement = 0;
  // The fraction of the stored shapes that have this hit's label, within the range the fit
  // saw, [label_share_floor, label_share_ceiling].
  double label_share = 0;
  double dhat_iso = 0;  // D̂_iso (eq. 7) of the reported map
  int rank = 0;         // 0-based place in the list
};

// The survivors a hit is compared with: the first this many by s2 (all when fewer).
inline constexpr int confidence_survivors = 10;
// How far a margin counts, in natural-log units (a factor of e^3, about 20, in s2).
inline constexpr double margin_cap = 3;
inline constexpr double label_share_floor = 0.01;
inline constexpr double label_share_ceiling = 0.7;

// The fitted model: logit = intercept + w_margin label_margin + w_agreement label_agreement
// + w_share ln(label_share / (1 - label_share)) + w_dhat ln D̂_iso + w_rank rank, fitted by
// scripts/fit-hit-confidence on the development queries of
// docs/experiments/2026-12-25-hit-confidence.md.
inline constexpr double confidence_intercept = -13.5196;
inline constexpr double confidence_label_margin_weight = 0.2974;
inline constexpr double confidence_label_agreement_weight = 5.7105;
inline constexpr double confidence_label_share_weight = -1.2175;
inline constexpr double confidence_log_dhat_iso_weight = -2.3203;
inline constexpr double confidence_rank_weight = -0.0131;

// The confidence of a hit the scan fits rigidly (rigid_fit.hpp, the tier "rigid fit"):
// (k + 1) / (n + 2) over the development queries' hits so placed, all n = 83 of which
// (query seed 1 on SHREC'07 and TOSCA/SCAPE, seed 4 on TOSCA/SCAPE) were of the query's
// class (docs/experiments/2026-12-25-rigid-fit.md); the logistic model gave them 0.43 on
// average on TOSCA/SCAPE.
inline constexpr double rigid_fit_confidence = 84.0 / 85.0;

// The model's logit and its probability 1 / (1 + e^-logit), in [0, 1] (0 for a NaN term).
double confidence_logit(const ConfidenceEvidence& evidence);
double hit_confidence(const ConfidenceEvidence& evidence);

// The highest confidence among `confidences` (empty ones skipped); empty when none has one.
std::optional<double> best_confidence(const std::vector<std::optional<double>>& confidences);

// Whether a query's answer is a match at threshold `min_confidence`: some hit reaches it
// (`best` is best_confidence of the hits; `has_hits` false: nothing matches). A threshold
// at or below 0 is off: any hit matches.
bool is_match(bool has_hits, std::optional<double> best, double min_confidence);

// The table legend's sentence.
std::string confidence_legend();

// A survivor as stage 2 scored it.
struct SurvivorScore {
  std::string label;
  double stage2_score = 0;  // s2
};

// How many stored shapes have each label (every stored shape, whatever a query's --label).
using LabelCounts = std::map<std::string, int>;

// The terms of the hit at `rank` with `label`, s2 `stage2_score` and reported map's
// `dhat_iso`, against the compared survivors (the first confidence_survivors by s2), the
// labels of the list's first rerank_count hits and the stored label counts.
ConfidenceEvidence confidence_evidence(const std::string& label, double stage2_score,
                                       double dhat_iso, int rank,
                                       const std::vector<SurvivorScore>& survivors,
                                       const std::vector<std::string>& reranked_labels,
                                       const LabelCounts& stored_labels);

}  // namespace isopart
