// Text embedded at build time (embed_text.cmake): three.js and its orbit controls from
// Debian's libjs-three, and the page's own viewer script and style.
#pragma once

#include <string_view>

namespace isopart::page_assets {

extern const std::string_view three_js;
extern const std::string_view orbit_controls_js;
extern const std::string_view viewer_js;
extern const std::string_view viewer_css;

}  // namespace isopart::page_assets
