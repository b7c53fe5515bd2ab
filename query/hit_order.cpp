#include "hit_order.hpp"

#include <algorithm>
#include <cmath>

namespace isopart {

std::string to_string(OrderTier tier) {
  switch (tier) {
    case OrderTier::rigid_fit:
      return "rigid fit";
    case OrderTier::rerank:
      return "re-rank";
    case OrderTier::stage2:
      return "stage 2";
    case OrderTier::stage1:
      break;
  }
  return "stage 1";
}

double order_score(const HitOrdering& ordering) {
  const double x = std::max(0.0, ordering.tier_score);
  return static_cast<int>(ordering.tier) + x / (1 + x);
}

std::vector<std::pair<std::string, double>> order_parts(const HitOrdering& ordering) {
  std::vector<std::pair<std::string, double>> parts = {{"tier_score", ordering.tier_score}};
  if (ordering.tier == OrderTier::stage1) {
    parts.emplace_back("stage1_distortion", ordering.stage1_distortion);
    parts.emplace_back("stage1_rank", ordering.stage1_rank);
    if (!std::isnan(ordering.signature_distance))
      parts.emplace_back("signature_distance", ordering.signature_distance);
    return parts;
  }
  parts.emplace_back("stage2_score", ordering.stage2_score);
  parts.emplace_back("dhat_iso", ordering.stage2.dhat_iso);
  if (ordering.stage2_weighted) {
    parts.emplace_back("area_imbalance", ordering.stage2.area_imbalance);
    parts.emplace_back("chord_imbalance", ordering.stage2.chord_imbalance);
  }
  if (ordering.tier == OrderTier::rerank) {
    parts.emplace_back("refined_dhat_iso", ordering.refined.dhat_iso);
    parts.emplace_back("refined_area_imbalance", ordering.refined.area_imbalance);
    parts.emplace_back("refined_chord_imbalance", ordering.refined.chord_imbalance);
  }
  if (!std::isnan(ordering.rigid_residual))
    parts.emplace_back("rigid_residual", ordering.rigid_residual);
  return parts;
}

std::string order_score_legend() {
  return "order = the tier that placed the hit (0: the scan fits it rigidly up to scale, a "
         "piece of it as stored, score the fit's residual over its threshold; 1: re-ranked with "
         "its refined map, score s; 2: stage 2, score s2 of the paper's dense map; 3: stage 1 "
         "only, score its stage-1 rank, "
         "the pair signature and D_iso taken in turn, or D_iso under the paper's stage 1) plus "
         "that score x as x/(1+x): hits are listed by it, lowest first "
         "(query/hit_order.hpp)";
}

}  // namespace isopart
