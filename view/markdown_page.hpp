// A Markdown report (as `isopart bench` writes it) as one HTML page: ATX headings, pipe
// tables, images and links, paragraphs with hard breaks, `code`, **bold** and *emphasis*;
// lines that start with an HTML tag (e.g. <details>) pass through. Enough for the
// project's own reports, not a general Markdown implementation.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace isopart {

std::string markdown_to_html(std::string_view markdown);

// The page: `title`, then `links` (text, relative href) as a list under `links_heading`,
// then the report.
std::string markdown_page(const std::string& title, std::string_view markdown,
                          const std::string& links_heading,
                          const std::vector<std::pair<std::string, std::string>>& links);

}  // namespace isopart
