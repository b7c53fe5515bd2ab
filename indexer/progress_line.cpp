// Formatting of the indexing progress line.
#include "progress_line.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace isopart {

std::string format_duration(double seconds) {
  const auto whole = static_cast<long long>(std::llround(std::max(0.0, seconds)));
  const long long hours = whole / 3600, minutes = whole / 60 % 60, rest = whole % 60;
  if (hours > 0) return fmt::format("{}:{:02}:{:02}", hours, minutes, rest);
  return fmt::format("{}:{:02}", minutes, rest);
}

std::string format_progress_line(const IndexProgress& progress, int bar_width) {
  const double fraction =
      progress.total > 0 ? std::clamp(double(progress.done) / progress.total, 0.0, 1.0) : 1.0;
  const int filled = static_cast<int>(std::floor(fraction * bar_width));
  const std::string bar = std::string(filled, '#') + std::string(bar_width - filled, '.');
  const int digits = static_cast<int>(fmt::formatted_size("{}", progress.total));
  std::string rate = "- shapes/s", eta = "ETA -:--";
  if (progress.done > 0 && progress.elapsed_seconds > 0) {
    const double per_second = progress.done / progress.elapsed_seconds;
    rate = fmt::format("{:.1f} shapes/s", per_second);
    eta = "ETA " + format_duration((progress.total - progress.done) / per_second);
  }
  return fmt::format("[{}] {:>{}}/{}  {}  {}", bar, progress.done, digits, progress.total, rate,
                     eta);
}

}  // namespace isopart
