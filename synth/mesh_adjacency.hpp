// Adjacency of a triangle mesh for cutting and growing regions: faces across edges,
// faces around vertices, border vertices, and multi-source distances on the edge graph.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include "mesh.hpp"

namespace isopart::synth {

struct MeshAdjacency {
  // across[f][i] = face sharing edge (t[i], t[i+1 mod 3]) of face f, -1 on the border
  // (or where an edge has more than two faces).
  std::vector<std::array<int, 3>> across;
  // faces around vertex v: faces_of_vertex[offsets[v] .. offsets[v+1]).
  std::vector<int> offsets;
  std::vector<int> faces_of_vertex;

  int face_count_at(int v) const { return offsets[v + 1] - offsets[v]; }
  const int* faces_at(int v) const { return faces_of_vertex.data() + offsets[v]; }
};

MeshAdjacency mesh_adjacency(const Mesh& mesh);

// Vertices on an edge with a single face.
std::vector<bool> border_vertices(const Mesh& mesh, const MeshAdjacency& adjacency);

// Shortest edge-graph paths from the nearest of `sources`; +inf beyond `max_distance`.
std::vector<double> edge_graph_distances(
    const Mesh& mesh, const std::vector<int>& sources,
    double max_distance = std::numeric_limits<double>::infinity());

}  // namespace isopart::synth
