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
  // w_area, chosen among 2 to 8 on real-like seeds 1-3 (verification_study --retrieval, 150
  // partials per three seeds): P@1 69 -> 86 there, 67 -> 78 on seeds 4-6 and 79 -> 87 on
  // seeds 7-9, all of it on the plane cuts (38 -> 55, 40 -> 51, 45 -> 53 of 90); range
  // scans keep their ranking.
  double stage2_area_weight = 6;
  // w_chord (not MatchParams::chord_imbalance_weight, which orders one pair's candidates),
  // chosen among 10 to 45 with the pair length (4 to all pairs) and clamp (0.15 to 0.6) on
  // real-like seeds 1-3 on top of the area term: P@1 86 -> 94 there, 78 -> 83 on seeds 4-6
  // and 87 -> 92 on seeds 7-9, no seed lower; range scans 92 -> 101 of 180, plane cuts 159
  // -> 168 of 270. Any weight 15-35 at pair lengths 6-9 r scored 266-270 of 450 against 251.
  double stage2_chord_weight = 25;

  // The re-rank. The default --top 10 matches the first rerank_count anyway; a shorter list
  // still matches them, so that its hits are those of a longer one. The chord term alone
  // (the first 3, α = 0, w'_area = 0, w'_chord = 10) gave P@1 269 -> 276 of 450 on real-like
  // seeds 1-9 (verification_study --retrieval). The first 3, 5 or 10 and α 0.2-0.5,
  // w'_chord 5-25, w'_area 3-9 were chosen on seeds 1-9 (from 278 of 450: 286 at best for
  // 3, 292 for 5, 294 for 10) and checked on six seeds never used for choosing (10-15: 178
  // of 300 -> 192, 198, 198).
  int rerank_count = 5;                  // survivors re-ranked (and at least these matched)
  double rerank_refined_exponent = 0.5;  // α, the refined map's share of the score
  double rerank_chord_weight = 15;       // w'_chord
  double rerank_area_weight = 6;         // w'_area
};

// s2 from the paper's dense map's D̂_iso, area imbalance a and chord imbalance c.
double stage2_score(const Stage2Scoring& scoring, double dhat_iso, double area_imbalance,
                    double chord_imbalance);

// s from the survivor's s2 and its refined map's D̂'_iso, area imbalance a' and chord
// imbalance c'.
double rerank_score(const Stage2Scoring& scoring, double stage2_score, double refined_dhat_iso,
                    double refined_area_imbalance, double refined_chord_imbalance);

}  // namespace isopart
