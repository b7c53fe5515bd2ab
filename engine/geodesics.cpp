#include "geodesics.hpp"

#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/exceptions.h>

#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

namespace isopart {
namespace {

using HeatKernel = CGAL::Simple_cartesian<double>;
using HeatSurfaceMesh = CGAL::Surface_mesh<HeatKernel::Point_3>;

// Edge checks left to CGAL's intrinsic Delaunay flipping on this thread. Flipping ends in
// exact arithmetic, but round-off on nearly degenerate input can make it cycle forever;
// the budget turns that into an error.
thread_local long long delaunay_checks_left = 0;

}  // namespace
}  // namespace isopart

// Each flip step of CGAL's intrinsic Delaunay loop asks this test once: counting it bounds
// the loop without changing its result (the test itself is CGAL's: cotangent weight >= 0).
template <>
bool CGAL::Heat_method_3::Intrinsic_Delaunay_triangulation_3<
    isopart::HeatSurfaceMesh, isopart::HeatKernel>::is_edge_locally_delaunay(edge_descriptor ed) {
  if (--isopart::delaunay_checks_left < 0)
    throw std::invalid_argument(
        "heat method: intrinsic Delaunay flips do not settle (nearly degenerate triangles)");
  return get_cotan_weight(ed) >= 0;
}

namespace isopart {

GeodesicBackend parse_geodesic_backend(const std::string& name) {
  if (name == "dijkstra") return GeodesicBackend::dijkstra;
  if (name == "heat") return GeodesicBackend::heat;
  throw std::invalid_argument("unknown geodesic backend '" + name + "' (dijkstra or heat)");
}

std::string to_string(GeodesicBackend backend) {
  return backend == GeodesicBackend::dijkstra ? "dijkstra" : "heat";
}

namespace {

// Distances that cannot be geodesics (round-off on nearly degenerate triangles) would
// make everything downstream misbehave (the assignment never converges): refused here.
std::vector<double> checked_distances(std::vector<double> distance) {
  for (const double d : distance)
    if (!std::isfinite(d))
      throw std::invalid_argument(
          "geodesics: non-finite distance (too coarse a mesh, or nearly degenerate triangles)");
  return distance;
}

// Shortest paths along mesh edges (an upper bound of the true geodesic).
class DijkstraSolver final : public GeodesicSolver {
 public:
  explicit DijkstraSolver(const Mesh& mesh) : offsets_(mesh.vertex_count() + 1, 0) {
    std::vector<std::pair<int, int>> edges;
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        edges.emplace_back(t[k], t[(k + 1) % 3]);
        edges.emplace_back(t[(k + 1) % 3], t[k]);
      }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (const auto& [from, to] : edges) {
      ++offsets_[from + 1];
      neighbours_.push_back(to);
      lengths_.push_back((mesh.positions[from] - mesh.positions[to]).norm());
    }
    for (std::size_t v = 1; v < offsets_.size(); ++v) offsets_[v] += offsets_[v - 1];
  }

  std::vector<double> distances_from(int source) const override {
    std::vector<double> distance(offsets_.size() - 1, std::numeric_limits<double>::infinity());
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    distance[source] = 0;
    queue.emplace(0.0, source);
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > distance[v]) continue;
      for (int e = offsets_[v]; e < offsets_[v + 1]; ++e) {
        const double candidate = d + lengths_[e];
        if (candidate < distance[neighbours_[e]]) {
          distance[neighbours_[e]] = candidate;
          queue.emplace(candidate, neighbours_[e]);
        }
      }
    }
    return checked_distances(std::move(distance));
  }

 private:
  std::vector<int> offsets_;
  std::vector<int> neighbours_;
  std::vector<double> lengths_;
};

// CGAL's heat method (Crane et al.) on the intrinsic Delaunay triangulation.
class HeatSolver final : public GeodesicSolver {
  using Kernel = HeatKernel;
  using SurfaceMesh = HeatSurfaceMesh;
  using VertexIndex = SurfaceMesh::Vertex_index;
  using Method = CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<
      SurfaceMesh, CGAL::Heat_method_3::Intrinsic_Delaunay>;

 public:
  // CGAL reports a failed factorisation or solve (a badly conditioned mesh) with its own
  // assertion exception; it becomes the std::invalid_argument the interface promises.
  explicit HeatSolver(const Mesh& mesh) try
      : unit_(power_of_two_extent(mesh)),
        surface_(to_surface_mesh(mesh, 1.0 / unit_)),
        method_(surface_),
        distance_map_(surface_.add_property_map<VertexIndex, double>("v:distance", 0).first) {
  } catch (const CGAL::Failure_exception& e) {
    throw std::invalid_argument(std::string("heat method: ") + e.message() +
                                " (badly conditioned mesh)");
  }

  std::vector<double> distances_from(int source) const override {
    try {
      method_.clear_sources();
      method_.add_source(VertexIndex(source));
      method_.estimate_geodesic_distances(distance_map_);
    } catch (const CGAL::Failure_exception& e) {
      throw std::invalid_argument(std::string("heat method: ") + e.message() +
                                  " (badly conditioned mesh)");
    }
    std::vector<double> distance(surface_.number_of_vertices());
    // The heat method can return tiny negative values next to the source.
    for (VertexIndex v : surface_.vertices())
      distance[v.idx()] = std::max(0.0, distance_map_[v]) * unit_;
    return checked_distances(std::move(distance));
  }

 private:
  // The power of two nearest above the largest bounding-box side: dividing by it brings
  // the mesh to unit size exactly (no rounding), so distances scale back exactly too.
  static double power_of_two_extent(const Mesh& mesh) {
    const auto box = bounding_box(mesh);
    const double extent = (box[1] - box[0]).maxCoeff();
    if (!(extent > 0)) return 1.0;
    return std::ldexp(1.0, std::ilogb(extent) + 1);
  }

  static SurfaceMesh to_surface_mesh(const Mesh& mesh, double scale) {
    SurfaceMesh surface;
    for (const auto& p : mesh.positions)
      surface.add_vertex(Kernel::Point_3(p.x() * scale, p.y() * scale, p.z() * scale));
    for (const auto& t : mesh.triangles)
      if (surface.add_face(VertexIndex(t[0]), VertexIndex(t[1]), VertexIndex(t[2])) ==
          SurfaceMesh::null_face())
        throw std::invalid_argument("heat method: mesh is not an oriented 2-manifold");
    // A generous bound on the Delaunay flipping that the method's constructor runs next.
    delaunay_checks_left = 64 * static_cast<long long>(surface.number_of_edges()) + 1'000'000;
    return surface;
  }

  double unit_;
  SurfaceMesh surface_;
  mutable Method method_;
  SurfaceMesh::Property_map<VertexIndex, double> distance_map_;
};

}  // namespace

std::unique_ptr<GeodesicSolver> make_geodesic_solver(const Mesh& mesh, GeodesicBackend backend) {
  if (mesh.vertex_count() == 0 || mesh.face_count() == 0)
    throw std::invalid_argument("geodesics: empty mesh");
  for (const auto& p : mesh.positions)
    if (!p.allFinite()) throw std::invalid_argument("geodesics: non-finite vertex position");
  if (backend == GeodesicBackend::dijkstra) return std::make_unique<DijkstraSolver>(mesh);
  return std::make_unique<HeatSolver>(mesh);
}

}  // namespace isopart
