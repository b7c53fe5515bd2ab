#include "report_format.hpp"

#include <fmt/core.h>

#include <algorithm>

#include "json_text.hpp"
#include "text_escape.hpp"

namespace isopart_cli {

std::string printable(std::string_view text) {
  return isopart::escaped_text(text, isopart::TextTarget::terminal);
}

void print_json(const nlohmann::json& value) {
  fmt::print("{}\n", isopart::json_text(value, 2));
}

Table::Table(std::vector<std::string> header) {
  add(std::move(header));
}

void Table::add(std::vector<std::string> row) {
  for (std::string& cell : row) cell = printable(cell);
  rows_.push_back(std::move(row));
}

void Table::print() const {
  std::vector<std::size_t> width;
  for (const auto& row : rows_) {
    width.resize(std::max(width.size(), row.size()), 0);
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    std::string line;
    for (std::size_t c = 0; c < rows_[r].size(); ++c)
      line += fmt::format("{:<{}}  ", rows_[r][c], width[c]);
    while (!line.empty() && line.back() == ' ') line.pop_back();
    fmt::print("{}\n", line);
    if (r == 0) {
      std::size_t total = 0;
      for (std::size_t w : width) total += w + 2;
      fmt::print("{}\n", std::string(total > 2 ? total - 2 : 0, '-'));
    }
  }
}

}  // namespace isopart_cli
