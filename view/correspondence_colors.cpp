#include "correspondence_colors.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace isopart {

Rgb ColorField::at(const Eigen::Vector3d& position) const {
  Rgb rgb{};
  for (int c = 0; c < 3; ++c) {
    const double extent = std::max(high[c] - low[c], 1e-12);
    const double t = std::clamp((position[c] - low[c]) / extent, 0.0, 1.0);
    rgb[c] = static_cast<unsigned char>(std::lround(30 + 205 * t));
  }
  return rgb;
}

ColorField color_field(const Mesh& mesh) {
  const auto box = bounding_box(mesh);
  return {box[0], box[1]};
}

std::vector<Rgb> carried_colors(const std::vector<Eigen::Vector3d>& points,
                                const std::vector<Eigen::Vector3d>& sample_positions,
                                const std::vector<Rgb>& sample_colors, double sigma,
                                int neighbours) {
  const int samples = static_cast<int>(sample_positions.size());
  const int k = std::min(neighbours, samples);
  std::vector<Rgb> colors(points.size(), Rgb{128, 128, 128});
  if (k == 0) return colors;
  std::vector<int> order(static_cast<std::size_t>(samples));
  std::vector<double> squared(static_cast<std::size_t>(samples));
  for (std::size_t p = 0; p < points.size(); ++p) {
    for (int s = 0; s < samples; ++s) squared[s] = (sample_positions[s] - points[p]).squaredNorm();
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + k, order.end(),
                      [&](int a, int b) { return squared[a] < squared[b]; });
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double weights = 0;
    for (int i = 0; i < k; ++i) {
      const int s = order[i];
      // Relative to the nearest, so that far points keep their nearest samples' colours.
      const double w = std::exp(-(squared[s] - squared[order[0]]) / (2 * sigma * sigma));
      sum += w * Eigen::Vector3d(sample_colors[s][0], sample_colors[s][1], sample_colors[s][2]);
      weights += w;
    }
    for (int c = 0; c < 3; ++c)
      colors[p][c] = static_cast<unsigned char>(std::lround(sum[c] / weights));
  }
  return colors;
}

}  // namespace isopart
