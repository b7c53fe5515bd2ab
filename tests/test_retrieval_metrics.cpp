// Retrieval measures against rankings worked out by hand.
#include <catch2/catch.hpp>
#include <cmath>

#include "retrieval_metrics.hpp"

using namespace isopart::bench;

namespace {

// Ranks 1..6: relevant, no, relevant, no, no, relevant; the class has 3 stored shapes.
RankedRelevance three_found() {
  return {{true, false, true, false, false, true}, 3};
}
// Ranks 1..3: no, relevant, no; the class has 2 shapes, one missing from the list.
RankedRelevance one_missed() {
  return {{false, true, false}, 2};
}

}  // namespace

TEST_CASE("retrieval measures of a ranking with every relevant shape found") {
  const RankedRelevance r = three_found();
  CHECK(nearest_neighbour(r) == 1.0);
  CHECK(tier(r, 1) == Approx(2.0 / 3));  // top 3 hold ranks 1 and 3
  CHECK(tier(r, 2) == Approx(1.0));      // top 6 hold all three
  // DCG = 1 + 1/log2(3) + 1/log2(6); ideal = 1 + 1/log2(2) + 1/log2(3).
  const double dcg = 1 + 1 / std::log2(3.0) + 1 / std::log2(6.0);
  const double ideal = 2 + 1 / std::log2(3.0);
  CHECK(discounted_cumulative_gain(r) == Approx(dcg / ideal));
  CHECK(discounted_cumulative_gain(r) == Approx(0.766948).epsilon(1e-5));
  // AP = (1/1 + 2/3 + 3/6) / 3.
  CHECK(average_precision(r) == Approx((1 + 2.0 / 3 + 0.5) / 3));
  const std::vector<double> levels = {0.0, 0.3, 1.0 / 3, 0.5, 2.0 / 3, 0.9, 1.0};
  const std::vector<double> p = interpolated_precision(r, levels);
  REQUIRE(p.size() == levels.size());
  CHECK(p[0] == Approx(1.0));
  CHECK(p[1] == Approx(1.0));
  CHECK(p[2] == Approx(1.0));
  CHECK(p[3] == Approx(2.0 / 3));
  CHECK(p[4] == Approx(2.0 / 3));
  CHECK(p[5] == Approx(0.5));
  CHECK(p[6] == Approx(0.5));
}

TEST_CASE("retrieval measures count a relevant shape missing from the list as missed") {
  const RankedRelevance r = one_missed();
  CHECK(nearest_neighbour(r) == 0.0);
  CHECK(tier(r, 1) == Approx(0.5));
  CHECK(tier(r, 2) == Approx(0.5));
  CHECK(discounted_cumulative_gain(r) == Approx(1.0 / 2.0));  // (1/log2 2) / (1 + 1)
  CHECK(average_precision(r) == Approx(0.25));                // (1/2) / 2
  const std::vector<double> levels = {0.5, 0.51, 1.0};
  const std::vector<double> p = interpolated_precision(r, levels);
  CHECK(p[0] == Approx(0.5));
  CHECK(p[1] == 0.0);  // recall never exceeds 1/2
  CHECK(p[2] == 0.0);
}

TEST_CASE("mean retrieval scores average over queries with a stored class") {
  const std::vector<RankedRelevance> rankings = {
      three_found(), one_missed(), {{false, false}, 0}};  // class not stored
  const RetrievalScores s = mean_retrieval_scores(rankings);
  CHECK(s.queries == 2);
  CHECK(s.nearest_neighbour == Approx(0.5));
  CHECK(s.first_tier == Approx((2.0 / 3 + 0.5) / 2));
  CHECK(s.second_tier == Approx(0.75));
  CHECK(s.mean_average_precision == Approx(((1 + 2.0 / 3 + 0.5) / 3 + 0.25) / 2));
  REQUIRE(s.recall_levels.size() == 21);
  CHECK(s.recall_levels.front() == 0.0);
  CHECK(s.recall_levels.back() == 1.0);
  CHECK(s.precision.front() == Approx((1.0 + 0.5) / 2));
  CHECK(s.precision.back() == Approx((0.5 + 0.0) / 2));
  // Interpolated precision never rises with recall.
  for (std::size_t l = 1; l < s.precision.size(); ++l) CHECK(s.precision[l] <= s.precision[l - 1]);
}

TEST_CASE("a perfect ranking scores 1 everywhere") {
  const RankedRelevance r = {{true, true, false, false}, 2};
  CHECK(nearest_neighbour(r) == 1.0);
  CHECK(tier(r, 1) == 1.0);
  CHECK(discounted_cumulative_gain(r) == Approx(1.0));
  CHECK(average_precision(r) == Approx(1.0));
}
