// Summary statistics of measured values for the benchmark programs and reports. NaN
// values (a figure that could not be measured) are left out; an empty set gives NaN.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace isopart::bench {

inline std::vector<double> measured(std::vector<double> values) {
  std::erase_if(values, [](double v) { return std::isnan(v); });
  return values;
}

inline double mean_of(const std::vector<double>& values) {
  const std::vector<double> kept = measured(values);
  if (kept.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (const double v : kept) sum += v;
  return sum / static_cast<double>(kept.size());
}

// Linear interpolation between order statistics: p = 0.5 is the median.
inline double percentile_of(const std::vector<double>& values, double p) {
  std::vector<double> kept = measured(values);
  if (kept.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(kept.begin(), kept.end());
  const double position = p * static_cast<double>(kept.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, kept.size() - 1);
  return kept[below] + (position - static_cast<double>(below)) * (kept[above] - kept[below]);
}

inline double median_of(const std::vector<double>& values) {
  return percentile_of(values, 0.5);
}

}  // namespace isopart::bench
