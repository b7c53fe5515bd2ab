// Stored text (shape names, labels, source paths) as every front end shows it: the CLI's
// tables, its JSON, the HTML pages and the Python module. A name is stored as the bytes it
// was given, which need not be UTF-8 (a file name `bad\xffname.off`); shown, it is always
// valid UTF-8, and the bytes can be read back from it:
//   - a byte that is not part of a valid UTF-8 sequence is written \xHH (a backslash, 'x'
//     and two lower-case hex digits), e.g. "bad\xffname";
//   - a backslash is written \\ (so that a name holding the four characters \xff is not
//     taken for the byte);
//   - everything else (valid UTF-8) is kept.
// For a terminal, control characters (C0, DEL and C1) are written as \xHH bytes too.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace isopart {

enum class TextTarget {
  data,      // JSON, HTML, Python: control characters kept (JSON escapes them itself)
  terminal,  // control characters too as \xHH, so that a name cannot move the cursor
};

std::string escaped_text(std::string_view bytes, TextTarget target = TextTarget::data);

// The bytes that escaped_text wrote `text` for; nullopt when `text` is not such a form
// (a lone backslash, a \x without two hex digits).
std::optional<std::string> unescaped_text(std::string_view text);

}  // namespace isopart
