#include "retrieval_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace isopart::bench {

double nearest_neighbour(const RankedRelevance& ranking) {
  return !ranking.relevant.empty() && ranking.relevant.front() ? 1.0 : 0.0;
}

double tier(const RankedRelevance& ranking, int k) {
  if (ranking.relevant_total <= 0) return 0;
  const std::size_t depth =
      std::min(ranking.relevant.size(), static_cast<std::size_t>(k * ranking.relevant_total));
  const auto found = std::count(ranking.relevant.begin(), ranking.relevant.begin() + depth, true);
  return static_cast<double>(found) / ranking.relevant_total;
}

double discounted_cumulative_gain(const RankedRelevance& ranking) {
  auto discount = [](std::size_t rank) { return rank == 1 ? 1.0 : 1.0 / std::log2(rank); };
  double dcg = 0, ideal = 0;
  for (std::size_t i = 0; i < ranking.relevant.size(); ++i)
    if (ranking.relevant[i]) dcg += discount(i + 1);
  for (int i = 0; i < ranking.relevant_total; ++i) ideal += discount(i + 1);
  return ideal > 0 ? dcg / ideal : 0;
}

double average_precision(const RankedRelevance& ranking) {
  if (ranking.relevant_total <= 0) return 0;
  double sum = 0;
  int found = 0;
  for (std::size_t i = 0; i < ranking.relevant.size(); ++i)
    if (ranking.relevant[i]) sum += static_cast<double>(++found) / static_cast<double>(i + 1);
  return sum / ranking.relevant_total;
}

std::vector<double> interpolated_precision(const RankedRelevance& ranking,
                                           std::span<const double> recall_levels) {
  // (recall, precision) at each relevant rank; interpolation takes the best precision
  // at this recall or beyond.
  std::vector<std::pair<double, double>> points;
  int found = 0;
  for (std::size_t i = 0; i < ranking.relevant.size() && ranking.relevant_total > 0; ++i)
    if (ranking.relevant[i]) {
      ++found;
      points.emplace_back(static_cast<double>(found) / ranking.relevant_total,
                          static_cast<double>(found) / static_cast<double>(i + 1));
    }
  std::vector<double> precision;
  for (const double level : recall_levels) {
    double best = 0;
    for (const auto& [recall, p] : points)
      if (recall >= level - 1e-12) best = std::max(best, p);
    precision.push_back(best);
  }
  return precision;
}

std::vector<double> standard_recall_levels() {
  std::vector<double> levels;
  for (int i = 0; i <= 20; ++i) levels.push_back(i / 20.0);
  return levels;
}

RetrievalScores mean_retrieval_scores(std::span<const RankedRelevance> rankings) {
  RetrievalScores scores;
  scores.recall_levels = standard_recall_levels();
  scores.precision.assign(scores.recall_levels.size(), 0.0);
  for (const RankedRelevance& ranking : rankings) {
    if (ranking.relevant_total <= 0) continue;
    ++scores.queries;
    scores.nearest_neighbour += nearest_neighbour(ranking);
    scores.first_tier += tier(ranking, 1);
    scores.second_tier += tier(ranking, 2);
    scores.dcg += discounted_cumulative_gain(ranking);
    scores.mean_average_precision += average_precision(ranking);
    const std::vector<double> p = interpolated_precision(ranking, scores.recall_levels);
    for (std::size_t l = 0; l < p.size(); ++l) scores.precision[l] += p[l];
  }
  if (scores.queries == 0) return scores;
  const double n = scores.queries;
  for (double* value : {&scores.nearest_neighbour, &scores.first_tier, &scores.second_tier,
                        &scores.dcg, &scores.mean_average_precision})
    *value /= n;
  for (double& p : scores.precision) p /= n;
  return scores;
}

}  // namespace isopart::bench
