#include "primitive_meshes.hpp"

#include <cmath>
#include <map>
#include <numbers>

namespace isopart {
namespace {

// Refines each triangle into four; `midpoint` makes (or finds) the vertex of an edge.
template <typename MakeMidpoint>
std::vector<std::array<int, 3>> split_triangles(const std::vector<std::array<int, 3>>& triangles,
                                                MakeMidpoint midpoint) {
  std::vector<std::array<int, 3>> refined;
  refined.reserve(4 * triangles.size());
  for (const auto& [a, b, c] : triangles) {
    const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    refined.push_back({a, ab, ca});
    refined.push_back({b, bc, ab});
    refined.push_back({c, ca, bc});
    refined.push_back({ab, bc, ca});
  }
  return refined;
}

}  // namespace

Mesh midpoint_subdivision(const Mesh& mesh) {
  Mesh result = mesh;
  if (result.file_vertex_ids.empty())
    for (int v = 0; v < mesh.vertex_count(); ++v) result.file_vertex_ids.push_back(v);
  int next_file_id = 0;
  for (int id : result.file_vertex_ids) next_file_id = std::max(next_file_id, id + 1);
  std::map<std::pair<int, int>, int> vertex_of_edge;
  result.triangles = split_triangles(mesh.triangles, [&](int a, int b) {
    const auto key = std::minmax(a, b);
    auto [it, inserted] = vertex_of_edge.emplace(key, result.vertex_count());
    if (inserted) {
      result.positions.push_back(0.5 * (mesh.positions[a] + mesh.positions[b]));
      result.file_vertex_ids.push_back(next_file_id++);
    }
    return it->second;
  });
  return result;
}

Mesh icosphere(int subdivisions) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh mesh;
  for (const auto& p : std::vector<Eigen::Vector3d>{{-1, t, 0},
                                                    {1, t, 0},
                                                    {-1, -t, 0},
                                                    {1, -t, 0},
                                                    {0, -1, t},
                                                    {0, 1, t},
                                                    {0, -1, -t},
                                                    {0, 1, -t},
                                                    {t, 0, -1},
                                                    {t, 0, 1},
                                                    {-t, 0, -1},
                                                    {-t, 0, 1}})
    mesh.positions.push_back(p.normalized());
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) mesh = midpoint_subdivision(mesh);
  for (auto& p : mesh.positions) p.normalize();
  mesh.file_vertex_ids.clear();
  return mesh;
}

Mesh flat_disc(double radius, int rings) {
  Mesh mesh;
  mesh.positions.push_back(Eigen::Vector3d::Zero());
  std::vector<int> ring_start{0, 1};
  for (int k = 1; k <= rings; ++k) {
    for (int i = 0; i < 6 * k; ++i) {
      const double angle = 2 * std::numbers::pi * i / (6 * k);
      const double r = radius * k / rings;
      mesh.positions.emplace_back(r * std::cos(angle), r * std::sin(angle), 0);
    }
    ring_start.push_back(mesh.vertex_count());
  }
  // A fan around the centre, then ring k-1 (inner) stitched to ring k (outer) by angle.
  for (int o = 0; o < 6; ++o) mesh.triangles.push_back({0, 1 + o, 1 + (o + 1) % 6});
  for (int k = 2; k <= rings; ++k) {
    const int inner_count = 6 * (k - 1), outer_count = 6 * k;
    const int inner = ring_start[k - 1], outer = ring_start[k];
    int i = 0, o = 0;
    while (i < inner_count || o < outer_count) {
      const double next_inner = double(i + 1) / inner_count;
      const double next_outer = double(o + 1) / outer_count;
      const int a = inner + i % inner_count, b = outer + o % outer_count;
      if (o < outer_count && (next_outer <= next_inner || i >= inner_count)) {
        mesh.triangles.push_back({a, b, outer + (o + 1) % outer_count});
        ++o;
      } else {
        mesh.triangles.push_back({a, b, inner + (i + 1) % inner_count});
        ++i;
      }
    }
  }
  return mesh;
}

Mesh permuted_vertices(const Mesh& mesh, const std::vector<int>& order) {
  Mesh result;
  std::vector<int> new_of_old(mesh.vertex_count());
  for (int i = 0; i < static_cast<int>(order.size()); ++i) {
    new_of_old[order[i]] = i;
    result.positions.push_back(mesh.positions[order[i]]);
    if (!mesh.file_vertex_ids.empty())
      result.file_vertex_ids.push_back(mesh.file_vertex_ids[order[i]]);
  }
  for (const auto& t : mesh.triangles)
    result.triangles.push_back({new_of_old[t[0]], new_of_old[t[1]], new_of_old[t[2]]});
  return result;
}

}  // namespace isopart
