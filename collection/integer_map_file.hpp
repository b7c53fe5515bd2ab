// Writing vertex maps (ground truth, mirror maps) as text, one 0-based integer per line;
// engine/evaluation.hpp's read_ground_truth reads them back.
#pragma once

#include <string>
#include <vector>

namespace isopart::synth {

// Throws std::runtime_error when the file cannot be written.
void write_integer_lines(const std::vector<int>& values, const std::string& path);

}  // namespace isopart::synth
