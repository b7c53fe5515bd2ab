// The one number a query's hits are listed by (lower first), and the parts it is made of.
//
// The list has up to four tiers, in this order, each sorted by its own score
// (stage2_scoring.hpp): the matched survivors the scan fits rigidly up to scale
// (rigid_fit.hpp: a residual below rigid_fit_threshold, a piece of the stored shape as it
// is), by that residual over the threshold; the first Stage2Scoring::rerank_count survivors by the
// re-rank's s (their refined maps weighed in), the other survivors by stage 2's s2 (the paper's
// dense map; D̂_iso of the match's map under the paper's rule and --no-verify), and the
// shapes stage 2 did not match, by stage 1's order (its rank when the pair signature and D_iso were
// taken in turn; D_iso under the paper's stage 1; the signature distance alone). The scores of two
// tiers are not on one scale, so the order score is the tier (0 to 3) plus the tier's score x
// squashed into [0, 1) as x / (1 + x): non-decreasing down every list, and the same for the same
// tier and score in any query.
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace isopart {

enum class OrderTier { rigid_fit = 0, rerank = 1, stage2 = 2, stage1 = 3 };

// "rigid fit", "re-rank", "stage 2" or "stage 1".
std::string to_string(OrderTier tier);

// The terms of a stage-2 or re-rank score: D̂_iso of the map, its local area imbalance and
// chord imbalance (0 where not measured or not used).
struct Stage2Terms {
  double dhat_iso = 0;
  double area_imbalance = 0;
  double chord_imbalance = 0;
};

// How a hit was placed, filled by stage 1 and match_survivors (query_run.hpp).
struct HitOrdering {
  OrderTier tier = OrderTier::stage1;
  double tier_score = 0;         // the score the tier sorts by (s, s2 or D_iso)
  double stage1_distortion = 0;  // D_iso^(1) (or ^(2)) of stage 1
  // The pair signature's distance (NaN when not computed) and the place in stage 1's order
  // (signature_ranking.hpp), the stage-1 tier's score where both rankings were taken in turn.
  double signature_distance = std::numeric_limits<double>::quiet_NaN();
  int stage1_rank = 0;
  // Stage 2's s2 and its terms (the paper's dense map), for the tiers rerank and stage2.
  double stage2_score = 0;
  Stage2Terms stage2;
  bool stage2_weighted = true;  // false under the paper's rule: s2 is D̂_iso alone
  // The refined map's terms, for the tier rerank.
  Stage2Terms refined;
  // The least residual of the scan's rigid fit onto the shape (rigid_fit.hpp) from the paper's
  // dense map and, for a matched hit, from the reported map; NaN where not measured.
  double rigid_residual = std::numeric_limits<double>::quiet_NaN();
};

// tier + x / (1 + x), x = the tier's score (clamped at 0).
double order_score(const HitOrdering& ordering);

// The named figures the order score is made of, in a fixed order: "tier_score", then the
// tier's terms: "stage1_distortion", "stage1_rank" and (where computed)
// "signature_distance" for stage 1; "stage2_score", "dhat_iso" and (unless
// under the paper's rule) "area_imbalance", "chord_imbalance" for stage 2; and for the
// re-rank also "refined_dhat_iso", "refined_area_imbalance", "refined_chord_imbalance"; then
// "rigid_residual" wherever it was measured.
std::vector<std::pair<std::string, double>> order_parts(const HitOrdering& ordering);

// The table legend's sentence.
std::string order_score_legend();

}  // namespace isopart
