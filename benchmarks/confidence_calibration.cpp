#include "confidence_calibration.hpp"

#include <algorithm>
#include <cmath>

namespace isopart::bench {

double roc_auc(const std::vector<ScoredOutcome>& outcomes) {
  double pairs = 0, wins = 0;
  for (const ScoredOutcome& right : outcomes) {
    if (!right.right) continue;
    for (const ScoredOutcome& wrong : outcomes) {
      if (wrong.right) continue;
      pairs += 1;
      wins += right.confidence > wrong.confidence    ? 1.0
              : right.confidence == wrong.confidence ? 0.5
                                                     : 0.0;
    }
  }
  return pairs > 0 ? wins / pairs : NAN;
}

std::vector<ReliabilityBin> reliability_table(const std::vector<ScoredOutcome>& outcomes,
                                              int bins) {
  bins = std::max(bins, 1);
  std::vector<ReliabilityBin> table(static_cast<std::size_t>(bins));
  std::vector<double> confidence_sum(table.size(), 0), right_sum(table.size(), 0);
  for (int b = 0; b < bins; ++b) {
    table[b].low = static_cast<double>(b) / bins;
    table[b].high = static_cast<double>(b + 1) / bins;
  }
  for (const ScoredOutcome& o : outcomes) {
    const int b = std::clamp(static_cast<int>(std::floor(o.confidence * bins)), 0, bins - 1);
    ++table[b].count;
    confidence_sum[b] += o.confidence;
    right_sum[b] += o.right ? 1 : 0;
  }
  for (std::size_t b = 0; b < table.size(); ++b) {
    table[b].mean_confidence = table[b].count > 0 ? confidence_sum[b] / table[b].count : NAN;
    table[b].observed = table[b].count > 0 ? right_sum[b] / table[b].count : NAN;
  }
  return table;
}

}  // namespace isopart::bench
