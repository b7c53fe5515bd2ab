#include "hit_confidence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace isopart {

namespace {

constexpr double tiny = std::numeric_limits<double>::min();

// ln(a / b) within ±margin_cap; scores at or below 0 count as the least positive double.
double log_ratio(double a, double b) {
  const double r = std::log(std::max(a, tiny)) - std::log(std::max(b, tiny));
  return std::clamp(r, -margin_cap, margin_cap);
}

}  // namespace

double confidence_logit(const ConfidenceEvidence& e) {
  const double share = std::clamp(e.label_share, label_share_floor, label_share_ceiling);
  return confidence_intercept + confidence_label_margin_weight * e.label_margin +
         confidence_label_agreement_weight * e.label_agreement +
         confidence_label_share_weight * std::log(share / (1 - share)) +
         confidence_log_dhat_iso_weight * std::log(std::max(e.dhat_iso, tiny)) +
         confidence_rank_weight * e.rank;
}

double hit_confidence(const ConfidenceEvidence& evidence) {
  const double logit = confidence_logit(evidence);
  if (std::isnan(logit)) return 0;
  return 1 / (1 + std::exp(-logit));
}

std::optional<double> best_confidence(const std::vector<std::optional<double>>& confidences) {
  std::optional<double> best;
  for (const std::optional<double>& c : confidences)
    if (c && (!best || *c > *best)) best = c;
  return best;
}

bool is_match(bool has_hits, std::optional<double> best, double min_confidence) {
  if (!has_hits) return false;
  if (min_confidence <= 0) return true;
  return best && *best >= min_confidence;
}

std::string confidence_legend() {
  return "confidence = the probability that the hit is of the scan's class (not that it is the "
         "scan's own model, which a query cannot know), fitted on development queries from its "
         "stage-2 margin over survivors of other labels, the labels of the re-ranked hits, its "
         "label's share of the store, its map's D^_iso and its rank; 0.988 for a hit the "
         "scan fits rigidly (the share of such development hits of the query's class); - for "
         "hits of stage 1 only and under the paper's rule.";
}

ConfidenceEvidence confidence_evidence(const std::string& label, double stage2_score,
                                       double dhat_iso, int rank,
                                       const std::vector<SurvivorScore>& survivors,
                                       const std::vector<std::string>& reranked_labels,
                                       const LabelCounts& stored_labels) {
  ConfidenceEvidence e;
  e.dhat_iso = dhat_iso;
  e.rank = rank;
  double other = std::numeric_limits<double>::infinity();
  for (const SurvivorScore& s : survivors)
    if (s.label != label) other = std::min(other, s.stage2_score);
  e.label_margin = std::isinf(other) ? margin_cap : log_ratio(other, stage2_score);
  int others = 0, agreeing = 0;
  for (std::size_t r = 0; r < reranked_labels.size(); ++r) {
    if (static_cast<int>(r) == rank) continue;
    ++others;
    agreeing += reranked_labels[r] == label;
  }
  e.label_agreement = others == 0 ? 0 : static_cast<double>(agreeing) / others;
  long long total = 0;
  for (const auto& [l, count] : stored_labels) total += count;
  const auto found = stored_labels.find(label);
  const double share =
      total == 0 || found == stored_labels.end() ? 0 : static_cast<double>(found->second) / total;
  e.label_share = std::clamp(share, label_share_floor, label_share_ceiling);
  return e;
}

}  // namespace isopart
