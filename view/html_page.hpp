// One self-contained HTML page: the scan beside each hit in 3D (three.js, inlined, with
// orbit controls: rotate, zoom, reset; the two views turn together), correspondences as
// matching colours and numbered marker pairs, a legend, a scale bar in each view, and a
// table of each hit's facts. Nothing is fetched when it is viewed.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "correspondence_colors.hpp"
#include "display_mesh.hpp"

namespace isopart {

struct PageMesh {
  DisplayMesh mesh;
  std::vector<int> file_vertex_ids;  // per display vertex: its number in the mesh's file
  int full_vertices = 0, full_faces = 0;
};

// Sparse pair `number`: a scan point and the hit point it maps to, with file vertex ids.
struct PageMarker {
  int number = 0;
  Eigen::Vector3d scan_position, hit_position;
  int scan_vertex = 0, hit_vertex = 0;
};

struct PageHit {
  std::string title;
  std::vector<std::pair<std::string, std::string>> facts;  // shown in this order
  PageMesh mesh;
  std::vector<Rgb> colors;       // per display vertex of `mesh`
  std::vector<Rgb> scan_colors;  // per display vertex of the page's scan
  std::vector<PageMarker> markers;
  // The rotation the scan is shown turned by beside this hit (both cameras then look
  // alike), and the scan's scale over the hit's (its scale bar's length on the hit).
  Eigen::Matrix3d scan_turn = Eigen::Matrix3d::Identity();
  double kappa = 1;
};

// One line of the page's legend and the sample drawn before it.
struct LegendEntry {
  enum class Swatch { none, position_field, no_image, marker, scale_bar };
  Swatch swatch = Swatch::none;
  std::string text;
};

struct Page {
  std::string title;
  std::vector<std::string> notes;  // lines under the title
  std::vector<LegendEntry> legend;
  std::string scan_name;
  PageMesh scan;
  std::vector<PageHit> hits;
};

std::string html_page(const Page& page);

// Written whole or not at all, never through a symbolic link (engine/whole_file.hpp); throws
// std::runtime_error naming the file when it cannot be written.
void write_html_page(const Page& page, const std::string& path);

}  // namespace isopart
