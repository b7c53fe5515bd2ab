// The one-line progress display of an indexing run: bar, done/total, rate and ETA.
#pragma once

#include <string>

#include "index_run.hpp"

namespace isopart {

// "[#######.............]  12/200  3.4 shapes/s  ETA 0:55"
std::string format_progress_line(const IndexProgress& progress, int bar_width = 30);

// "0:07", "12:34", "1:02:03"
std::string format_duration(double seconds);

}  // namespace isopart
