// Reading a polygon soup (points and faces, as the file lists them) from OFF, OBJ, PLY
// (ASCII and binary) and STL (ASCII and binary), trusting nothing in the file: every
// count is checked against the file size before memory is reserved, every index against
// the point count, and every number is parsed or refused.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace isopart {

// A problem with the file's content; what() is the problem only (the caller names the
// file).
struct SoupError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PolygonSoup {
  std::vector<std::array<double, 3>> points;
  // Face f has corners corners[face_offsets[f]] .. corners[face_offsets[f + 1] - 1];
  // every corner is a valid index into points.
  std::vector<int> face_offsets{0};
  std::vector<int> corners;

  int face_count() const { return static_cast<int>(face_offsets.size()) - 1; }
};

enum class SoupFormat { off, obj, ply, stl };

// Parses `bytes` (a whole file's content) in the given format.
PolygonSoup parse_polygon_soup(std::string_view bytes, SoupFormat format);

}  // namespace isopart
