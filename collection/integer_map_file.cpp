// One integer per line, '\n' line ends, no header.
#include "integer_map_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <stdexcept>

namespace isopart::synth {

void write_integer_lines(const std::vector<int>& values, const std::string& path) {
  fmt::memory_buffer text;
  for (const int v : values) fmt::format_to(std::back_inserter(text), "{}\n", v);
  std::ofstream out(path, std::ios::binary);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace isopart::synth
