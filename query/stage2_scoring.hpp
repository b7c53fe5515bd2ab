// The scores that order a query's survivors, written once (lower is better):
//
//   stage 2:  s2 = D̂_iso · exp(w_area · a + w_chord · c)
//             of the paper's dense map (K = 5, N = 10) into the stored shape;
//   re-rank:  s  = s2^(1 − α) · D̂'_iso^α · exp(w'_chord · c' + w'_area · a')
//             for the first `rerank_count` survivors by s2, once isopart's matcher has
//             refined their maps (D̂'_iso, c', a' are the refined map's).
//
// D̂_iso is eq. 7 of the paper; a the local area imbalance (area_balance.hpp) and c the
// chord imbalance (chord_balance.hpp) of the map, 0 where they cannot be measured. Eq. 7
// alone sees little of a limb's thickness relative to its length; the area term tells
// apart shapes whose limbs have the scan's lengths but not its thickness where the scan
// has samples far from its boundary, and the chord term sees thickness (and bending) on
// any scan, a range scan too. The re-rank weighs in the refined map, which sees the scan
// better than the paper's five-anchor map does. Under the paper's rule (and --no-verify)
// neither applies: the score is D̂_iso of the match's own map.
#pragma once

namespace isopart {

struct Stage2Scoring {
  // w_area: how much a thickness mismatch around matched pairs outweighs eq. 7. It acts on
  // plane cuts only (a range scan has no sample far enough from its silhouette); chosen
  // among 2 to 8 (docs/experiments/2026-12-15-area-imbalance-stage2.md).
  double stage2_area_weight = 6;
  // w_chord (not MatchParams::chord_imbalance_weight, which orders one pair's candidates):
  // being extrinsic it sees bent joints too, which the clamp and the short pairs keep from
  // dominating; chosen among 10 to 45 with the pair length and clamp, on top of the area
  // term, where 15-35 scored alike (docs/experiments/2026-12-15-chord-imbalance.md).
  double stage2_chord_weight = 25;

  // The re-rank. The default --top 10 matches the first rerank_count anyway; a shorter list
  // still matches them, so that its hits are those of a longer one. More hits re-ranked
  // cost a matcher run each and gained nothing past 5 on held-out seeds; α, w'_chord and
  // w'_area were chosen on a grid (docs/experiments/2026-12-15-refined-map-rerank.md).
  int rerank_count = 5;                  // survivors re-ranked (and at least these matched)
  double rerank_refined_exponent = 0.5;  // α, the refined map's share of the score
  double rerank_chord_weight = 15;       // w'_chord
  double rerank_area_weight = 6;         // w'_area

  // The rigid fit (rigid_fit.hpp) of every survivor's map: the matched survivors the scan
  // fits as stored ahead of all others (hit_order.hpp); off, stage 2 stays intrinsic.
  bool rigid_fit_tier = true;
};

// s2 from the paper's dense map's D̂_iso, area imbalance a and chord imbalance c.
double stage2_score(const Stage2Scoring& scoring, double dhat_iso, double area_imbalance,
                    double chord_imbalance);

// s from the survivor's s2 and its refined map's D̂'_iso, area imbalance a' and chord
// imbalance c'.
double rerank_score(const Stage2Scoring& scoring, double stage2_score, double refined_dhat_iso,
                    double refined_area_imbalance, double refined_chord_imbalance);

}  // namespace isopart
