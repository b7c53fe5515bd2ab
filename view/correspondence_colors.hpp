// Correspondences as matching colours: a smooth colour field on the stored shape, carried
// to the scan through a dense map (each scan vertex takes the colours its nearest mapped
// scan samples were sent to).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "mesh.hpp"

namespace isopart {

using Rgb = std::array<unsigned char, 3>;

// Position in the bounding box as red, green and blue (kept off black and white).
struct ColorField {
  Eigen::Vector3d low, high;
  Rgb at(const Eigen::Vector3d& position) const;
};

ColorField color_field(const Mesh& mesh);

// For every point, the colours of its `neighbours` nearest samples weighted by a Gaussian
// of width `sigma`: sample_colors[i] belongs to sample_positions[i].
std::vector<Rgb> carried_colors(const std::vector<Eigen::Vector3d>& points,
                                const std::vector<Eigen::Vector3d>& sample_positions,
                                const std::vector<Rgb>& sample_colors, double sigma,
                                int neighbours = 4);

}  // namespace isopart
