// Geodesic distances on a mesh, behind one interface with two backends: Dijkstra on the
// edge graph (fast, overestimates) and the heat method (Crane et al. 2013) on the
// intrinsic Delaunay triangulation (accurate).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mesh.hpp"

namespace isopart {

enum class GeodesicBackend { dijkstra, heat };

GeodesicBackend parse_geodesic_backend(const std::string& name);  // "dijkstra" | "heat"
std::string to_string(GeodesicBackend backend);

// The mesh's edge graph in compressed rows: the neighbours of vertex v, in increasing
// order, are neighbours[offsets[v]] .. neighbours[offsets[v + 1] - 1].
struct EdgeGraph {
  std::vector<int> offsets;
  std::vector<int> neighbours;
};
EdgeGraph edge_graph(const Mesh& mesh);

class GeodesicSolver {
 public:
  virtual ~GeodesicSolver() = default;
  // Distance from `source` to every vertex (internal ids). Thread-safe: the solver is
  // read-only once made, so threads may share one.
  virtual std::vector<double> distances_from(int source) const = 0;

  // One distance field per source, in the order given, each equal to distances_from of
  // that source: solved concurrently (TBB), the heat method's in shared passes over its
  // factorisations.
  virtual std::vector<std::vector<double>> distances_from_each(
      const std::vector<int>& sources) const;

  // How many sources distances_from_each solves for about the cost of one (1: each source
  // costs a solve of its own).
  virtual int shared_batch_size() const { return 1; }
};

// Precomputes what the backend needs (the edge graph in compressed rows, or the intrinsic
// Delaunay triangulation and the two factorised heat-method operators).
// Throws std::invalid_argument for an empty mesh.
std::unique_ptr<GeodesicSolver> make_geodesic_solver(const Mesh& mesh, GeodesicBackend backend);

}  // namespace isopart
