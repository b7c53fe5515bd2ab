// Single-source geodesic distances on a mesh, behind one interface with two backends:
// Dijkstra on the edge graph (fast, overestimates) and CGAL's heat method on the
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

class GeodesicSolver {
 public:
  virtual ~GeodesicSolver() = default;
  // Distance from `source` to every vertex (internal ids). Not thread-safe: one solver
  // per thread.
  virtual std::vector<double> distances_from(int source) const = 0;
};

// Precomputes what the backend needs (graph, or factorised heat operators).
// Throws MeshError-free std::invalid_argument for an empty mesh.
std::unique_ptr<GeodesicSolver> make_geodesic_solver(const Mesh& mesh, GeodesicBackend backend);

}  // namespace isopart
