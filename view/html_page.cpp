#include "html_page.hpp"

#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "html_text.hpp"
#include "json_text.hpp"
#include "page_assets.hpp"
#include "text_escape.hpp"
#include "whole_file.hpp"

namespace isopart {

namespace {

std::string base64(const void* data, std::size_t bytes) {
  static constexpr char alphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* in = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes; i += 3) {
    const unsigned value = unsigned(in[i]) << 16 | (i + 1 < bytes ? unsigned(in[i + 1]) << 8 : 0u) |
                           (i + 2 < bytes ? unsigned(in[i + 2]) : 0u);
    out += alphabet[value >> 18 & 63];
    out += alphabet[value >> 12 & 63];
    out += i + 1 < bytes ? alphabet[value >> 6 & 63] : '=';
    out += i + 2 < bytes ? alphabet[value & 63] : '=';
  }
  return out;
}

// Typed arrays for the page (float32, uint32, int32, uint8; little-endian as the browser).
template <typename T>
std::string typed_array(const std::vector<T>& values) {
  return base64(values.data(), values.size() * sizeof(T));
}

nlohmann::json mesh_json(const PageMesh& mesh) {
  std::vector<float> positions;
  positions.reserve(mesh.mesh.positions.size() * 3);
  for (const Eigen::Vector3d& p : mesh.mesh.positions)
    for (int c = 0; c < 3; ++c) positions.push_back(static_cast<float>(p[c]));
  std::vector<std::uint32_t> triangles;
  triangles.reserve(mesh.mesh.triangles.size() * 3);
  for (const auto& t : mesh.mesh.triangles)
    for (const int v : t) triangles.push_back(static_cast<std::uint32_t>(v));
  return {{"positions", typed_array(positions)},
          {"triangles", typed_array(triangles)},
          {"ids", typed_array(mesh.file_vertex_ids)},
          {"shown_vertices", mesh.mesh.positions.size()},
          {"shown_faces", mesh.mesh.triangles.size()},
          {"vertices", mesh.full_vertices},
          {"faces", mesh.full_faces}};
}

std::string colors_base64(const std::vector<Rgb>& colors) {
  std::vector<unsigned char> bytes;
  bytes.reserve(colors.size() * 3);
  for (const Rgb& rgb : colors) bytes.insert(bytes.end(), rgb.begin(), rgb.end());
  return typed_array(bytes);
}

nlohmann::json point_json(const Eigen::Vector3d& p) {
  return {p.x(), p.y(), p.z()};
}

const char* swatch_name(LegendEntry::Swatch swatch) {
  switch (swatch) {
    case LegendEntry::Swatch::position_field:
      return "position_field";
    case LegendEntry::Swatch::no_image:
      return "no_image";
    case LegendEntry::Swatch::marker:
      return "marker";
    case LegendEntry::Swatch::scale_bar:
      return "scale_bar";
    case LegendEntry::Swatch::none:
      break;
  }
  return "none";
}

nlohmann::json page_json(const Page& page) {
  nlohmann::json hits = nlohmann::json::array();
  for (const PageHit& hit : page.hits) {
    nlohmann::json markers = nlohmann::json::array();
    for (const PageMarker& m : hit.markers)
      markers.push_back({{"number", m.number},
                         {"scan", point_json(m.scan_position)},
                         {"hit", point_json(m.hit_position)},
                         {"scan_vertex", m.scan_vertex},
                         {"hit_vertex", m.hit_vertex}});
    nlohmann::json facts = nlohmann::json::array();
    for (const auto& [key, value] : hit.facts) facts.push_back({key, value});
    nlohmann::json turn = nlohmann::json::array();  // row by row
    for (int row = 0; row < 3; ++row)
      for (int column = 0; column < 3; ++column) turn.push_back(hit.scan_turn(row, column));
    hits.push_back({{"title", hit.title},
                    {"facts", facts},
                    {"mesh", mesh_json(hit.mesh)},
                    {"colors", colors_base64(hit.colors)},
                    {"scan_colors", colors_base64(hit.scan_colors)},
                    {"markers", markers},
                    {"scan_turn", turn},
                    {"kappa", hit.kappa}});
  }
  nlohmann::json legend = nlohmann::json::array();
  for (const LegendEntry& entry : page.legend)
    legend.push_back({{"swatch", swatch_name(entry.swatch)}, {"text", entry.text}});
  return {{"title", page.title},         {"notes", page.notes},          {"legend", legend},
          {"scan_name", page.scan_name}, {"scan", mesh_json(page.scan)}, {"hits", hits}};
}

// JSON inside <script>: no '<', '>' or '&' may reach the HTML parser ("</script" ends the
// element, "<!--" and "<script" switch it into its double-escaped state, which then
// swallows the elements after it), nor U+2028/U+2029 (line ends to older JavaScript). They
// can only stand inside JSON strings, where \u003c, \u003e, \u0026, \u2028 and \u2029 are
// the same characters.
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (c == '<') {
      out += "\\u003c";
    } else if (c == '>') {
      out += "\\u003e";
    } else if (c == '&') {
      out += "\\u0026";
    } else if (c == '\xe2' && json.compare(i + 1, 2, "\x80\xa8") == 0) {
      out += "\\u2028";
      i += 2;
    } else if (c == '\xe2' && json.compare(i + 1, 2, "\x80\xa9") == 0) {
      out += "\\u2029";
      i += 2;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string html_page(const Page& page) {
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>";
  html += escaped_html(escaped_text(page.title));
  html += "</title>\n<style>\n";
  html += page_assets::viewer_css;
  html += "</style>\n</head>\n<body>\n";
  html +=
      "<header><h1 id=\"title\"></h1><div id=\"notes\"></div></header>\n"
      "<table id=\"hits\"></table>\n"
      "<ul id=\"legend\"></ul>\n"
      "<div id=\"views\">\n"
      "<figure class=\"view\"><canvas id=\"scan-canvas\"></canvas><div class=\"labels\"></div>"
      "<div class=\"scale-bar\" id=\"scan-scale\"><div class=\"bar\"></div>"
      "<span class=\"length\"></span></div>"
      "<figcaption id=\"scan-caption\"></figcaption></figure>\n"
      "<figure class=\"view\"><canvas id=\"hit-canvas\"></canvas><div class=\"labels\"></div>"
      "<div class=\"scale-bar\" id=\"hit-scale\"><div class=\"bar\"></div>"
      "<span class=\"length\"></span></div>"
      "<figcaption id=\"hit-caption\"></figcaption></figure>\n"
      "</div>\n"
      "<div id=\"controls\"><button id=\"reset\" type=\"button\">reset views</button> "
      "<span id=\"readout\">drag: rotate, wheel: zoom, right drag: pan; point at a surface "
      "for its file vertex id</span></div>\n";
  html += "<script>\n";
  html += page_assets::three_js;
  html += "\n</script>\n<script>\n";
  html += page_assets::orbit_controls_js;
  html += "\n</script>\n<script type=\"application/json\" id=\"isopart-data\">\n";
  html += script_safe(json_text(page_json(page)));
  html += "\n</script>\n<script>\n";
  html += page_assets::viewer_js;
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

void write_html_page(const Page& page, const std::string& path) {
  write_whole_file(path, html_page(page));
}

}  // namespace isopart
