// Retrieval quality of ranked lists (the Princeton Shape Benchmark's measures): nearest
// neighbour (P@1), first and second tier, normalised DCG, average precision, and
// interpolated precision at fixed recall levels. A query's relevant shapes are the stored
// shapes of its class; relevant shapes missing from a (truncated) list count as missed.
#pragma once

#include <span>
#include <vector>

namespace isopart::bench {

struct RankedRelevance {
  std::vector<bool> relevant;  // relevant[i]: the hit at rank i + 1 is of the query's class
  int relevant_total = 0;      // |C|: stored shapes of the query's class
};

double nearest_neighbour(const RankedRelevance& ranking);  // 1 when rank 1 is relevant
// Recall within the first k·|C| ranks: k = 1 first tier, k = 2 second tier.
double tier(const RankedRelevance& ranking, int k);
// DCG_1 = G_1, DCG_i = DCG_(i-1) + G_i / log2(i), divided by the ideal list's DCG.
double discounted_cumulative_gain(const RankedRelevance& ranking);
// Mean over the |C| relevant shapes of the precision at their rank (0 when missed).
double average_precision(const RankedRelevance& ranking);
// p(r) = the greatest precision at any rank whose recall is >= r (0 when none is).
std::vector<double> interpolated_precision(const RankedRelevance& ranking,
                                           std::span<const double> recall_levels);

// 0, 0.05, ..., 1.
std::vector<double> standard_recall_levels();

struct RetrievalScores {
  int queries = 0;  // queries with at least one relevant stored shape
  double nearest_neighbour = 0, first_tier = 0, second_tier = 0, dcg = 0,
         mean_average_precision = 0;
  std::vector<double> recall_levels;
  std::vector<double> precision;  // mean interpolated precision at each recall level
};

// Means over the queries; those with relevant_total == 0 are left out.
RetrievalScores mean_retrieval_scores(std::span<const RankedRelevance> rankings);

}  // namespace isopart::bench
