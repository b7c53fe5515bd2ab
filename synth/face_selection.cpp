// Fan repair by label propagation around each vertex; components by breadth-first search.
#include "face_selection.hpp"

#include <algorithm>
#include <queue>

namespace isopart::synth {

namespace {

double face_area(const Mesh& mesh, int f) {
  const auto& t = mesh.triangles[f];
  const Eigen::Vector3d& a = mesh.positions[t[0]];
  return 0.5 * (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a).norm();
}

// Around vertex v, unselects every fan of selected faces but the largest. Returns
// whether it changed anything.
bool keep_one_fan(const Mesh& mesh, const MeshAdjacency& adjacency, int v,
                  std::vector<bool>& selected) {
  const int* faces = adjacency.faces_at(v);
  const int count = adjacency.face_count_at(v);
  std::vector<int> fan(count, -1);
  int fans = 0;
  for (int start = 0; start < count; ++start) {
    if (!selected[faces[start]] || fan[start] >= 0) continue;
    std::vector<int> stack{start};
    fan[start] = fans;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int f = faces[i];
      const auto& t = mesh.triangles[f];
      for (int side = 0; side < 3; ++side) {
        if (t[side] != v && t[(side + 1) % 3] != v) continue;  // edge not at v
        const int g = adjacency.across[f][side];
        if (g < 0 || !selected[g]) continue;
        for (int j = 0; j < count; ++j)
          if (faces[j] == g && fan[j] < 0) {
            fan[j] = fans;
            stack.push_back(j);
          }
      }
    }
    ++fans;
  }
  if (fans <= 1) return false;
  std::vector<int> size(fans, 0);
  for (int i = 0; i < count; ++i)
    if (fan[i] >= 0) ++size[fan[i]];
  const int largest = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  for (int i = 0; i < count; ++i)
    if (fan[i] >= 0 && fan[i] != largest) selected[faces[i]] = false;
  return true;
}

}  // namespace

std::vector<bool> manifold_piece(const Mesh& mesh, const MeshAdjacency& adjacency,
                                 std::vector<bool> selected, int anchor_vertex) {
  for (bool changed = true; changed;) {
    changed = false;
    for (int v = 0; v < mesh.vertex_count(); ++v)
      changed = keep_one_fan(mesh, adjacency, v, selected) || changed;

    std::vector<bool> piece(selected.size(), false);
    std::queue<int> queue;
    const int* faces = adjacency.faces_at(anchor_vertex);
    for (int i = 0; i < adjacency.face_count_at(anchor_vertex); ++i)
      if (selected[faces[i]]) {
        piece[faces[i]] = true;
        queue.push(faces[i]);
        break;
      }
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop();
      for (const int g : adjacency.across[f])
        if (g >= 0 && selected[g] && !piece[g]) {
          piece[g] = true;
          queue.push(g);
        }
    }
    selected = std::move(piece);
  }
  return selected;
}

double selected_area(const Mesh& mesh, const std::vector<bool>& selected) {
  double area = 0;
  for (int f = 0; f < mesh.face_count(); ++f)
    if (selected[f]) area += face_area(mesh, f);
  return area;
}

Submesh extract_submesh(const Mesh& mesh, const std::vector<bool>& selected) {
  std::vector<int> index(mesh.vertex_count(), -1);
  for (int f = 0; f < mesh.face_count(); ++f)
    if (selected[f])
      for (const int v : mesh.triangles[f]) index[v] = 0;
  Submesh sub;
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    if (index[v] < 0) continue;
    index[v] = static_cast<int>(sub.original_vertex.size());
    sub.original_vertex.push_back(v);
    sub.mesh.positions.push_back(mesh.positions[v]);
  }
  for (int f = 0; f < mesh.face_count(); ++f)
    if (selected[f])
      sub.mesh.triangles.push_back(
          {index[mesh.triangles[f][0]], index[mesh.triangles[f][1]], index[mesh.triangles[f][2]]});
  return sub;
}

}  // namespace isopart::synth
