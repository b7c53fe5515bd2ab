// Text inside HTML: the five characters that could end or open markup, escaped.
#pragma once

#include <string>
#include <string_view>

namespace isopart {

// & < > " as entities; everything else as it is.
std::string escaped_html(std::string_view text);

}  // namespace isopart
