// How well a confidence tells right answers from wrong ones: the area under the ROC curve
// and a reliability table (mean predicted against observed fraction right, per bin of the
// predicted value).
#pragma once

#include <vector>

namespace isopart::bench {

// One prediction: its confidence in [0, 1] and whether it was right.
struct ScoredOutcome {
  double confidence = 0;
  bool right = false;
};

// The probability that a right outcome has a higher confidence than a wrong one (ties
// count half): 1 separates them, 0.5 is chance. NaN without both right and wrong outcomes.
double roc_auc(const std::vector<ScoredOutcome>& outcomes);

struct ReliabilityBin {
  double low = 0, high = 0;  // confidence in [low, high), the last bin [low, 1]
  int count = 0;
  double mean_confidence = 0;  // NaN when empty
  double observed = 0;         // fraction right; NaN when empty
};

// `bins` equal-width bins of [0, 1].
std::vector<ReliabilityBin> reliability_table(const std::vector<ScoredOutcome>& outcomes,
                                              int bins = 5);

}  // namespace isopart::bench
