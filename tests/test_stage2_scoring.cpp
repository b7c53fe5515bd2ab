// The stage-2 score and the re-rank (query/stage2_scoring.hpp) on hand-computed cases: the
// default weights are the ones queries have always used, each weight scales its own term
// only, and the re-rank's exponent moves the score from s2 (α = 0) to the refined map's
// D̂_iso (α = 1).
#include <catch2/catch.hpp>
#include <cmath>

#include "stage2_scoring.hpp"

using namespace isopart;

TEST_CASE("stage 2 scoring: the default weights", "[stage2_scoring]") {
  const Stage2Scoring scoring;
  CHECK(scoring.stage2_area_weight == 6);
  CHECK(scoring.stage2_chord_weight == 25);
  CHECK(scoring.rerank_count == 5);
  CHECK(scoring.rerank_refined_exponent == 0.5);
  CHECK(scoring.rerank_chord_weight == 15);
  CHECK(scoring.rerank_area_weight == 6);
}

TEST_CASE("stage 2 scoring: s2 = D̂_iso exp(w_area a + w_chord c)", "[stage2_scoring]") {
  const Stage2Scoring scoring;
  // No imbalance: the paper's D̂_iso itself.
  CHECK(stage2_score(scoring, 0.1, 0, 0) == 0.1);
  // 0.2 exp(6 x 0.1 + 25 x 0.02) = 0.2 exp(1.1) = 0.600833204789...
  CHECK(stage2_score(scoring, 0.2, 0.1, 0.02) == Approx(0.6008332047892867).epsilon(1e-14));
  // Each weight scales its own term: w_area = 0 leaves exp(25 x 0.02) = e^0.5.
  Stage2Scoring chord_only = scoring;
  chord_only.stage2_area_weight = 0;
  CHECK(stage2_score(chord_only, 0.2, 0.1, 0.02) == Approx(0.2 * std::exp(0.5)).epsilon(1e-14));
  Stage2Scoring area_only = scoring;
  area_only.stage2_chord_weight = 0;
  CHECK(stage2_score(area_only, 0.2, 0.1, 0.02) == Approx(0.2 * std::exp(0.6)).epsilon(1e-14));
  // A thinner limb (larger chord imbalance) scores worse at the same D̂_iso.
  CHECK(stage2_score(scoring, 0.2, 0, 0.03) > stage2_score(scoring, 0.2, 0, 0.02));
}

TEST_CASE("stage 2 scoring: the re-rank s = s2^(1-α) D̂'^α exp(w'_chord c' + w'_area a')",
          "[stage2_scoring]") {
  const Stage2Scoring scoring;
  // α = 0.5: sqrt(0.04) sqrt(0.09) = 0.2 x 0.3 = 0.06.
  CHECK(rerank_score(scoring, 0.04, 0.09, 0, 0) == Approx(0.06).epsilon(1e-14));
  // 0.06 exp(15 x 0.1 + 6 x 0.05) = 0.06 exp(1.8) = 0.362978847864...
  CHECK(rerank_score(scoring, 0.04, 0.09, 0.05, 0.1) == Approx(0.3629788478647768).epsilon(1e-14));
  // α = 0 keeps s2, α = 1 takes the refined map's D̂_iso (no imbalance).
  Stage2Scoring first = scoring;
  first.rerank_refined_exponent = 0;
  CHECK(rerank_score(first, 0.04, 0.09, 0, 0) == 0.04);
  Stage2Scoring refined = scoring;
  refined.rerank_refined_exponent = 1;
  CHECK(rerank_score(refined, 0.04, 0.09, 0, 0) == 0.09);
}
