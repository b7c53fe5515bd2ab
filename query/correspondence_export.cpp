#include "correspondence_export.hpp"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>

#include "mesh_io.hpp"
#include "whole_file.hpp"

namespace isopart {

std::vector<std::array<unsigned char, 3>> correspondence_palette(int count) {
  std::vector<std::array<unsigned char, 3>> colors;
  for (int i = 0; i < count; ++i) {
    const double hue = std::fmod(i * 0.618033988749895, 1.0) * 6.0;  // HSV, s = 0.8, v = 0.95
    const double v = 0.95, s = 0.8, f = hue - std::floor(hue);
    const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    const double rgb[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
    const auto& c = rgb[static_cast<int>(hue) % 6];
    colors.push_back({static_cast<unsigned char>(255 * c[0]),
                      static_cast<unsigned char>(255 * c[1]),
                      static_cast<unsigned char>(255 * c[2])});
  }
  return colors;
}

std::vector<std::array<unsigned char, 3>> color_by_nearest_sample(
    const Mesh& mesh, const std::vector<Eigen::Vector3d>& sample_positions, double reach) {
  const auto palette = correspondence_palette(static_cast<int>(sample_positions.size()));
  std::vector<std::array<unsigned char, 3>> colors(mesh.vertex_count(), {160, 160, 160});
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t p = 0; p < sample_positions.size(); ++p) {
      const double d = (mesh.positions[v] - sample_positions[p]).norm();
      if (d < nearest && d <= reach) nearest = d, colors[v] = palette[p];
    }
  }
  return colors;
}

std::string safe_file_stem(std::string_view name) {
  std::string stem;
  for (const unsigned char c : name.substr(0, 100)) {
    const bool kept = std::isalnum(c) || c == '-' || c == '_' || (c == '.' && !stem.empty());
    stem += kept ? static_cast<char>(c) : '_';
  }
  return stem.empty() ? "shape" : stem;
}

void export_correspondence(const std::string& directory, const std::string& stem, const Mesh& query,
                           const ShapeDescriptor& query_shape, const Mesh& target,
                           const ShapeDescriptor& target_shape,
                           const std::vector<std::pair<int, int>>& pairs, double kappa) {
  std::filesystem::create_directories(directory);
  std::vector<Eigen::Vector3d> on_query, on_target;
  for (const auto& [q, t] : pairs) {
    on_query.push_back(query_shape.sample_positions[q]);
    on_target.push_back(target_shape.sample_positions[t]);
  }
  // Patches of the dense radius: about the spacing of the dense samples on each shape.
  const double radius = target_shape.dense_radius();
  const std::string safe = safe_file_stem(stem);
  const auto folder = std::filesystem::path(directory);
  write_colored_ply(query, color_by_nearest_sample(query, on_query, 2 * kappa * radius),
                    (folder / (safe + "_query.ply")).string());
  write_colored_ply(target, color_by_nearest_sample(target, on_target, 2 * radius),
                    (folder / (safe + "_target.ply")).string());
}

std::string vertex_map_text(const std::vector<int>& file_map) {
  std::string text;
  text.reserve(file_map.size() * 7);
  for (const int target : file_map) text += std::to_string(target) + "\n";
  return text;
}

void export_vertex_map(const std::string& directory, const std::string& stem,
                       const std::vector<int>& file_map) {
  std::filesystem::create_directories(directory);
  const auto path = std::filesystem::path(directory) / (safe_file_stem(stem) + "_vertex_map.txt");
  write_whole_file(path.string(), vertex_map_text(file_map));
}

}  // namespace isopart
