#include "boundary_notches.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace isopart {

namespace {

std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The faces' directed edges, and how far the faces at each vertex turn round it.
class FaceGraph {
 public:
  explicit FaceGraph(const Mesh& mesh) : positions_(mesh.positions), turn_(mesh.vertex_count()) {
    for (const auto& t : mesh.triangles) add(t);
  }

  void add(const std::array<int, 3>& t) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      ++directed_[edge_key(a, b)];
      turn_[a] += angle_between(positions_[b] - positions_[a], positions_[c] - positions_[a]);
    }
  }
  bool has(int a, int b) const { return directed_.contains(edge_key(a, b)); }
  // An edge used by a face in one direction only.
  bool on_boundary(int a, int b) const { return has(a, b) && !has(b, a); }
  double turn(int v) const { return turn_[v]; }
  const std::unordered_map<std::uint64_t, int>& directed() const { return directed_; }

 private:
  const std::vector<Eigen::Vector3d>& positions_;
  std::unordered_map<std::uint64_t, int> directed_;
  std::vector<double> turn_;
};

struct Ear {
  double angle;
  int u, v, w;  // boundary edges u -> v -> w (face direction); the ear is the face (v, u, w)
};

}  // namespace

ClosedNotches close_boundary_notches(const Mesh& mesh, const NotchParams& params) {
  ClosedNotches closed{mesh, 0};
  Mesh& out = closed.mesh;
  FaceGraph faces(out);
  double edge_sum = 0;
  int edge_count = 0;
  for (const auto& [key, count] : faces.directed()) {
    const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    if (a < b || faces.on_boundary(a, b)) {
      edge_sum += (out.positions[a] - out.positions[b]).norm();
      ++edge_count;
    }
  }
  if (edge_count == 0) return closed;
  const double longest_new_edge = params.longest_new_edge * edge_sum / edge_count;
  const std::vector<Eigen::Vector3d> normals = vertex_normals(mesh);
  const double least_normal_cos = std::cos(params.largest_normal_angle);

  for (;;) {
    // The boundary's next and previous vertices; a vertex the boundary passes more than
    // once (where two pieces touch) has none and takes no ear.
    std::vector<int> next(out.vertex_count(), -1), previous(out.vertex_count(), -1);
    std::vector<char> pinched(out.vertex_count(), 0);
    for (const auto& [key, count] : faces.directed()) {
      const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
      if (!faces.on_boundary(a, b)) continue;
      if (next[a] >= 0) pinched[a] = 1;
      if (previous[b] >= 0) pinched[b] = 1;
      next[a] = b;
      previous[b] = a;
    }
    std::vector<Ear> ears;
    for (int v = 0; v < out.vertex_count(); ++v) {
      const int u = previous[v], w = next[v];
      if (u < 0 || w < 0 || pinched[v] || u == w) continue;
      const Eigen::Vector3d& p = out.positions[v];
      const double angle = angle_between(out.positions[u] - p, out.positions[w] - p);
      if (angle > params.largest_ear_angle ||
          faces.turn(v) < 2 * std::numbers::pi - params.largest_ear_angle)
        continue;
      if ((out.positions[u] - out.positions[w]).norm() > longest_new_edge) continue;
      // The ear's edge u -> w must be new; w -> u may be a boundary edge (the ear then
      // closes a three-edge hole) but not an edge between two faces.
      if (faces.has(u, w) || (faces.has(w, u) && !faces.on_boundary(w, u))) continue;
      const Eigen::Vector3d n = (out.positions[u] - p).cross(out.positions[w] - p).normalized();
      if (n.dot(normals[u]) < least_normal_cos || n.dot(normals[v]) < least_normal_cos ||
          n.dot(normals[w]) < least_normal_cos)
        continue;
      ears.push_back({angle, u, v, w});
    }
    if (ears.empty()) break;
    // Sharpest first; an ear touching a vertex an ear of this round already changed waits
    // for the next round, whose boundary is up to date.
    std::sort(ears.begin(), ears.end(), [](const Ear& a, const Ear& b) {
      return std::tie(a.angle, a.v) < std::tie(b.angle, b.v);
    });
    std::vector<char> touched(out.vertex_count(), 0);
    for (const Ear& ear : ears) {
      if (touched[ear.u] || touched[ear.v] || touched[ear.w]) continue;
      touched[ear.u] = touched[ear.v] = touched[ear.w] = 1;
      const std::array<int, 3> face{ear.v, ear.u, ear.w};
      out.triangles.push_back(face);
      faces.add(face);
      ++closed.ears_added;
    }
  }
  return closed;
}

}  // namespace isopart
