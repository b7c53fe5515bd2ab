// Kuhn (six-tetrahedra) marching, orientation decided on edge midpoints so that it is
// consistent even where interpolated triangles degenerate.
#include "marching_tetrahedra.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace isopart::synth {

namespace {

// Corners of a cube by bits (1: +x, 2: +y, 4: +z); six tetrahedra along 0 -> 7.
constexpr std::array<std::array<int, 4>, 6> kuhn_tetrahedra{
    {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}}};

struct Grid {
  Eigen::Vector3d lower;
  double cell_size;
  std::array<long long, 3> nodes;  // per axis
  long long index(long long i, long long j, long long k) const {
    return i + nodes[0] * (j + nodes[1] * k);
  }
  Eigen::Vector3d position(long long node) const {
    const long long i = node % nodes[0], j = (node / nodes[0]) % nodes[1],
                    k = node / (nodes[0] * nodes[1]);
    return lower + cell_size * Eigen::Vector3d(double(i), double(j), double(k));
  }
};

class Extractor {
 public:
  Extractor(const Grid& grid, const std::vector<double>& values) : grid_(grid), values_(values) {}

  void tetrahedron(const std::array<long long, 4>& corner) {
    std::array<long long, 4> inside{}, outside{};
    int inside_count = 0, outside_count = 0;
    for (const long long c : corner) {
      if (values_[c] < 0)
        inside[inside_count++] = c;
      else
        outside[outside_count++] = c;
    }
    if (inside_count == 0 || outside_count == 0) return;
    Eigen::Vector3d toward_outside = Eigen::Vector3d::Zero();
    for (int o = 0; o < outside_count; ++o)
      toward_outside += grid_.position(outside[o]) / outside_count;
    for (int i = 0; i < inside_count; ++i)
      toward_outside -= grid_.position(inside[i]) / inside_count;
    if (inside_count == 1 || outside_count == 1) {
      const bool one_inside = inside_count == 1;
      const long long apex = one_inside ? inside[0] : outside[0];
      const auto& others = one_inside ? outside : inside;
      emit({{{apex, others[0]}, {apex, others[1]}, {apex, others[2]}}}, toward_outside);
    } else {
      const std::array<std::array<long long, 2>, 4> cycle{{{inside[0], outside[0]},
                                                           {inside[0], outside[1]},
                                                           {inside[1], outside[1]},
                                                           {inside[1], outside[0]}}};
      emit_quad(cycle, toward_outside);
    }
  }

  Mesh take() { return std::move(mesh_); }

 private:
  using Edge = std::array<long long, 2>;

  Eigen::Vector3d midpoint(const Edge& e) const {
    return 0.5 * (grid_.position(e[0]) + grid_.position(e[1]));
  }

  int vertex_on(const Edge& e) {
    const long long a = std::min(e[0], e[1]), b = std::max(e[0], e[1]);
    const std::uint64_t key =
        static_cast<std::uint64_t>(a) * 0x100000000ULL + static_cast<std::uint64_t>(b);
    const auto [it, inserted] = vertex_of_edge_.try_emplace(key, mesh_.vertex_count());
    if (inserted) {
      const double fa = values_[a], fb = values_[b];
      const double t = std::clamp(fa / (fa - fb), 0.02, 0.98);
      mesh_.positions.push_back((1 - t) * grid_.position(a) + t * grid_.position(b));
    }
    return it->second;
  }

  // Orients by the midpoint triangle, which never degenerates.
  bool reversed(const Edge& e0, const Edge& e1, const Edge& e2,
                const Eigen::Vector3d& toward_outside) const {
    const Eigen::Vector3d m0 = midpoint(e0);
    return (midpoint(e1) - m0).cross(midpoint(e2) - m0).dot(toward_outside) < 0;
  }

  void emit(const std::array<Edge, 3>& e, const Eigen::Vector3d& toward_outside) {
    const int a = vertex_on(e[0]), b = vertex_on(e[1]), c = vertex_on(e[2]);
    if (reversed(e[0], e[1], e[2], toward_outside))
      mesh_.triangles.push_back({a, c, b});
    else
      mesh_.triangles.push_back({a, b, c});
  }

  void emit_quad(const std::array<Edge, 4>& e, const Eigen::Vector3d& toward_outside) {
    std::array<int, 4> v{vertex_on(e[0]), vertex_on(e[1]), vertex_on(e[2]), vertex_on(e[3])};
    if (reversed(e[0], e[1], e[2], toward_outside)) std::swap(v[1], v[3]);
    mesh_.triangles.push_back({v[0], v[1], v[2]});
    mesh_.triangles.push_back({v[0], v[2], v[3]});
  }

  const Grid& grid_;
  const std::vector<double>& values_;
  Mesh mesh_;
  std::unordered_map<std::uint64_t, int> vertex_of_edge_;
};

}  // namespace

Mesh marching_tetrahedra(const ScalarField& field, const Eigen::Vector3d& lower,
                         const Eigen::Vector3d& upper, double cell_size) {
  Grid grid{lower, cell_size, {}};
  for (int axis = 0; axis < 3; ++axis)
    grid.nodes[axis] =
        2 + static_cast<long long>(std::ceil((upper[axis] - lower[axis]) / cell_size));
  const long long node_count = grid.nodes[0] * grid.nodes[1] * grid.nodes[2];
  std::vector<double> values(node_count);
  tbb::parallel_for(0LL, node_count,
                    [&](long long node) { values[node] = field(grid.position(node)); });

  Extractor extractor(grid, values);
  for (long long k = 0; k + 1 < grid.nodes[2]; ++k)
    for (long long j = 0; j + 1 < grid.nodes[1]; ++j)
      for (long long i = 0; i + 1 < grid.nodes[0]; ++i) {
        std::array<long long, 8> cube;
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          cube[c] = grid.index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          inside += values[cube[c]] < 0;
        }
        if (inside == 0 || inside == 8) continue;
        for (const auto& tet : kuhn_tetrahedra)
          extractor.tetrahedron({cube[tet[0]], cube[tet[1]], cube[tet[2]], cube[tet[3]]});
      }
  return extractor.take();
}

}  // namespace isopart::synth
