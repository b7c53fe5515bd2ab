// Spindles (closed spheroids along z) of one length and other girths, and a map between
// two by direction: the fixture of the stage-2 balance tests (area_balance, chord_balance).
#pragma once

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "mesh.hpp"
#include "shape_descriptor.hpp"

namespace isopart::testing {

// A closed spindle along z: the spheroid of semi-axes (a, a, c) as `rings` rings of
// `segments` vertices between two poles, rings evenly spaced in the polar angle.
inline Mesh spindle(double a, double c, int rings, int segments) {
  Mesh mesh;
  mesh.positions.emplace_back(0, 0, c);
  for (int k = 1; k < rings; ++k) {
    const double theta = std::numbers::pi * k / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * std::numbers::pi * s / segments;
      mesh.positions.emplace_back(a * std::sin(theta) * std::cos(phi),
                                  a * std::sin(theta) * std::sin(phi), c * std::cos(theta));
    }
  }
  mesh.positions.emplace_back(0, 0, -c);
  const int south = mesh.vertex_count() - 1;
  const auto ring = [&](int k, int s) { return 1 + (k - 1) * segments + s % segments; };
  for (int s = 0; s < segments; ++s) {
    mesh.triangles.push_back({0, ring(1, s), ring(1, s + 1)});
    for (int k = 1; k + 1 < rings; ++k) {
      mesh.triangles.push_back({ring(k, s), ring(k + 1, s), ring(k + 1, s + 1)});
      mesh.triangles.push_back({ring(k, s), ring(k + 1, s + 1), ring(k, s + 1)});
    }
    mesh.triangles.push_back({ring(rings - 1, s), south, ring(rings - 1, s + 1)});
  }
  return mesh;
}

inline Mesh spindle_of_girth(double a) {
  return spindle(a, 1.0, 160, 24);
}

// Each of the source's first `count` samples to the target sample nearest to it once both
// are brought to the unit sphere (positions divided by the semi-axes).
inline std::vector<std::pair<int, int>> pairs_by_direction(const ShapeDescriptor& source,
                                                           const Eigen::Vector3d& source_axes,
                                                           const ShapeDescriptor& target,
                                                           const Eigen::Vector3d& target_axes,
                                                           int count) {
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d u = source.sample_positions[i].cwiseQuotient(source_axes);
    int best = 0;
    for (int j = 1; j < target.samples.size(); ++j)
      if ((target.sample_positions[j].cwiseQuotient(target_axes) - u).norm() <
          (target.sample_positions[best].cwiseQuotient(target_axes) - u).norm())
        best = j;
    pairs.emplace_back(i, best);
  }
  return pairs;
}

inline const Eigen::Vector3d thin_axes(0.05, 0.05, 1.0), thick_axes(0.1, 0.1, 1.0);

// The thin spindle as the scan of the thick one, at the scale of their length (pole to
// pole, the longest geodesic on both), each scan sample of the dense set to its image.
struct ThinOnThick {
  ShapeDescriptor scan = describe_shape(spindle_of_girth(thin_axes.x()), {});
  ShapeDescriptor target = describe_shape(spindle_of_girth(thick_axes.x()), {});
  double kappa = scan.samples.max_geodesic / target.samples.max_geodesic;
  std::vector<std::pair<int, int>> pairs =
      pairs_by_direction(scan, thin_axes, target, thick_axes,
                         scan.samples.prefix_with_radius(kappa* target.dense_radius()));
};

}  // namespace isopart::testing
