// Plain-text tables and escaped text for the terminal.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace isopart_cli {

// `text` safe to print on a terminal: control characters (C0, DEL, and C1 as UTF-8) become
// \xNN escapes, so that a stored name cannot move the cursor or change colours.
std::string printable(std::string_view text);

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
