// Wall-clock seconds since a start point, for per-stage timings.
#pragma once

#include <chrono>

namespace isopart {

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace isopart
