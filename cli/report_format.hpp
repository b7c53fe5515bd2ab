// Plain-text tables and escaped text for the terminal.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace isopart_cli {

// `text` safe to print on a terminal, in the escaped form of engine/text_escape.hpp: bytes
// that are not UTF-8 and control characters (C0, DEL, and C1 as UTF-8) become \xNN escapes
// (so that a stored name cannot move the cursor or change colours), a backslash \\.
std::string printable(std::string_view text);

// Prints `value` on stdout as indented JSON, every string escaped (view/json_text.hpp).
void print_json(const nlohmann::json& value);

class Table {
 public:
  explicit Table(std::vector<std::string> header);
  // Cells are escaped with printable().
  void add(std::vector<std::string> row);
  void print() const;

 private:
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace isopart_cli
