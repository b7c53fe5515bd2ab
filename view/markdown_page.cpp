#include "markdown_page.hpp"

#include <sstream>

#include "html_text.hpp"

namespace isopart {

namespace {

// `code`, **bold**, *emphasis*, ![alt](src) and [text](href) within one line.
std::string inline_html(std::string_view text) {
  std::string out;
  std::size_t i = 0;
  const auto closing = [&](std::string_view mark, std::size_t from) {
    return text.find(mark, from);
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '`') {
      const std::size_t end = closing("`", i + 1);
      if (end != std::string_view::npos) {
        out += "<code>" + escaped_html(text.substr(i + 1, end - i - 1)) + "</code>";
        i = end + 1;
        continue;
      }
    } else if (text.substr(i, 2) == "**") {
      const std::size_t end = closing("**", i + 2);
      if (end != std::string_view::npos) {
        out += "<strong>" + inline_html(text.substr(i + 2, end - i - 2)) + "</strong>";
        i = end + 2;
        continue;
      }
    } else if (c == '*' && i + 1 < text.size() && text[i + 1] != ' ') {
      const std::size_t end = closing("*", i + 1);
      if (end != std::string_view::npos) {
        out += "<em>" + inline_html(text.substr(i + 1, end - i - 1)) + "</em>";
        i = end + 1;
        continue;
      }
    } else if (c == '[' || (c == '!' && i + 1 < text.size() && text[i + 1] == '[')) {
      const bool image = c == '!';
      const std::size_t open = i + (image ? 2 : 1);
      const std::size_t middle = closing("](", open);
      const std::size_t end = middle == std::string_view::npos ? middle : closing(")", middle);
      if (end != std::string_view::npos) {
        const std::string label(text.substr(open, middle - open));
        const std::string href(text.substr(middle + 2, end - middle - 2));
        out += image
                   ? "<img src=\"" + escaped_html(href) + "\" alt=\"" + escaped_html(label) + "\">"
                   : "<a href=\"" + escaped_html(href) + "\">" + inline_html(label) + "</a>";
        i = end + 1;
        continue;
      }
    }
    out += escaped_html(text.substr(i, 1));
    ++i;
  }
  return out;
}

std::vector<std::string> table_cells(std::string_view line) {
  std::vector<std::string> cells;
  std::string_view row = line.substr(1);  // after the leading '|'
  if (!row.empty() && row.back() == '|') row.remove_suffix(1);
  std::size_t start = 0;
  for (std::size_t i = 0; i <= row.size(); ++i) {
    if (i == row.size() || row[i] == '|') {
      std::string_view cell = row.substr(start, i - start);
      while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
      while (!cell.empty() && cell.back() == ' ') cell.remove_suffix(1);
      cells.emplace_back(cell);
      start = i + 1;
    }
  }
  return cells;
}

}  // namespace

std::string markdown_to_html(std::string_view markdown) {
  std::vector<std::string> lines;
  std::istringstream in{std::string(markdown)};
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string out, paragraph;
  const auto end_paragraph = [&] {
    if (!paragraph.empty()) out += "<p>" + paragraph + "</p>\n";
    paragraph.clear();
  };
  for (std::size_t n = 0; n < lines.size(); ++n) {
    const std::string& line = lines[n];
    if (line.empty()) {
      end_paragraph();
    } else if (line[0] == '#') {
      end_paragraph();
      const std::size_t level = std::min(line.find_first_not_of('#'), line.size());
      const std::string tag = std::to_string(std::min<std::size_t>(level, 6));
      const std::string_view text = std::string_view(line).substr(std::min(level + 1, line.size()));
      out.append("<h").append(tag).append(">").append(inline_html(text));
      out.append("</h").append(tag).append(">\n");
    } else if (line[0] == '|') {
      end_paragraph();
      const bool header = n + 1 < lines.size() && lines[n + 1].rfind("| ---", 0) == 0;
      out += "<table>\n";
      if (header) {
        out += "<thead><tr>";
        for (const std::string& cell : table_cells(line))
          out += "<th>" + inline_html(cell) + "</th>";
        out += "</tr></thead>\n";
        n += 2;
      }
      out += "<tbody>\n";
      for (; n < lines.size() && !lines[n].empty() && lines[n][0] == '|'; ++n) {
        out += "<tr>";
        for (const std::string& cell : table_cells(lines[n]))
          out += "<td>" + inline_html(cell) + "</td>";
        out += "</tr>\n";
      }
      out += "</tbody></table>\n";
      --n;
    } else if (line[0] == '<') {
      end_paragraph();
      out += line + "\n";
    } else {
      const bool hard_break = line.size() >= 2 && line.compare(line.size() - 2, 2, "  ") == 0;
      if (!paragraph.empty()) paragraph += "\n";
      std::string_view text = line;
      while (hard_break && !text.empty() && text.back() == ' ') text.remove_suffix(1);
      paragraph += inline_html(text);
      if (hard_break) paragraph += "<br>";
    }
  }
  end_paragraph();
  return out;
}

std::string markdown_page(const std::string& title, std::string_view markdown,
                          const std::string& links_heading,
                          const std::vector<std::pair<std::string, std::string>>& links) {
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
      escaped_html(title) +
      "</title>\n<style>\n"
      "body { font: 14px/1.45 system-ui, sans-serif; margin: 20px auto; max-width: 1200px; "
      "color: #222; padding: 0 16px; }\n"
      "table { border-collapse: collapse; margin: 8px 0 16px; }\n"
      "th, td { border-bottom: 1px solid #ddd; padding: 3px 8px; text-align: left; }\n"
      "th { background: #f4f4f4; }\n"
      "img { max-width: 100%; }\n"
      "code { background: #f2f2f2; padding: 0 3px; }\n"
      "#views { background: #eef3ff; padding: 8px 16px; border-radius: 4px; }\n"
      "</style>\n</head>\n<body>\n";
  std::string body = markdown_to_html(markdown);
  if (!links.empty()) {  // after the title and its first paragraph
    std::string block = "<div id=\"views\"><h2>" + escaped_html(links_heading) + "</h2>\n<ul>\n";
    for (const auto& [text, href] : links)
      block += "<li><a href=\"" + escaped_html(href) + "\">" + escaped_html(text) + "</a></li>\n";
    block += "</ul></div>\n";
    const std::size_t title = body.find("</h1>");
    const std::size_t paragraph = body.find("</p>\n", title == std::string::npos ? 0 : title);
    body.insert(paragraph == std::string::npos ? 0 : paragraph + 5, block);
  }
  html += body;
  html += "</body>\n</html>\n";
  return html;
}

}  // namespace isopart
