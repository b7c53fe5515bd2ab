#include "geodesics.hpp"

#include "bisected_cholesky.hpp"
#include "heat_operators.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <CGAL/Heat_method_3/internal/Intrinsic_Delaunay_triangulation_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/exceptions.h>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>
#include <type_traits>
#include <utility>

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

std::vector<std::vector<double>> GeodesicSolver::distances_from_each(
    const std::vector<int>& sources) const {
  std::vector<std::vector<double>> fields(sources.size());
  tbb::parallel_for(std::size_t{0}, sources.size(),
                    [&](std::size_t s) { fields[s] = distances_from(sources[s]); });
  return fields;
}

EdgeGraph edge_graph(const Mesh& mesh) {
  // Every corner's two other corners, with repeats, bucketed by vertex; then each bucket
  // sorted and its repeats dropped.
  const int n = mesh.vertex_count();
  std::vector<int> start(n + 1, 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) start[v + 1] += 2;
  for (int v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<int> bucket(start.back());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      bucket[fill[t[k]]++] = t[(k + 1) % 3];
      bucket[fill[t[k]]++] = t[(k + 2) % 3];
    }
  EdgeGraph graph;
  graph.offsets.assign(n + 1, 0);
  graph.neighbours.reserve(bucket.size() / 2);
  for (int v = 0; v < n; ++v) {
    const auto first = bucket.begin() + start[v], last = bucket.begin() + start[v + 1];
    std::sort(first, last);
    graph.neighbours.insert(graph.neighbours.end(), first, std::unique(first, last));
    graph.offsets[v + 1] = static_cast<int>(graph.neighbours.size());
  }
  return graph;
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

// Shortest paths along mesh edges (an upper bound of the true geodesic), on the edge graph
// in compressed rows.
class DijkstraSolver final : public GeodesicSolver {
 public:
  explicit DijkstraSolver(const Mesh& mesh) : graph_(edge_graph(mesh)) {
    lengths_.reserve(graph_.neighbours.size());
    for (int v = 0; v + 1 < static_cast<int>(graph_.offsets.size()); ++v)
      for (int e = graph_.offsets[v]; e < graph_.offsets[v + 1]; ++e)
        lengths_.push_back((mesh.positions[v] - mesh.positions[graph_.neighbours[e]]).norm());
  }

  std::vector<double> distances_from(int source) const override {
    const std::vector<int>& offsets = graph_.offsets;
    const std::vector<int>& neighbours = graph_.neighbours;
    std::vector<double> distance(offsets.size() - 1, std::numeric_limits<double>::infinity());
    using Entry = std::pair<double, int>;
    std::vector<Entry> storage;
    storage.reserve(distance.size());
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue(std::greater<>{},
                                                                         std::move(storage));
    distance[source] = 0;
    queue.emplace(0.0, source);
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > distance[v]) continue;
      for (int e = offsets[v]; e < offsets[v + 1]; ++e) {
        const double candidate = d + lengths_[e];
        if (candidate < distance[neighbours[e]]) {
          distance[neighbours[e]] = candidate;
          queue.emplace(candidate, neighbours[e]);
        }
      }
    }
    return checked_distances(std::move(distance));
  }

 private:
  EdgeGraph graph_;
  std::vector<double> lengths_;  // per entry of graph_.neighbours
};

using HeatVertex = HeatSurfaceMesh::Vertex_index;
using HeatIdt =
    CGAL::Heat_method_3::Intrinsic_Delaunay_triangulation_3<HeatSurfaceMesh, HeatKernel>;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}
// cot of the angle at q in the triangle (p, q, r).
double cotangent(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
  const Eigen::Vector2d a = r - q, b = p - q;
  const double sine = std::abs(cross(a, b));
  return sine != 0 ? a.dot(b) / sine : 0.0;
}

// The power of two nearest above the largest bounding-box side.
double power_of_two_extent(const Mesh& mesh) {
  const auto box = bounding_box(mesh);
  const double extent = (box[1] - box[0]).maxCoeff();
  if (!(extent > 0)) return 1.0;
  return std::ldexp(1.0, std::ilogb(extent) + 1);
}

HeatSurfaceMesh to_surface_mesh(const Mesh& mesh, double scale) {
  HeatSurfaceMesh surface;
  surface.reserve(mesh.vertex_count(), 3 * mesh.face_count() / 2 + mesh.vertex_count(),
                  mesh.face_count());
  for (const auto& p : mesh.positions)
    surface.add_vertex(HeatKernel::Point_3(p.x() * scale, p.y() * scale, p.z() * scale));
  for (const auto& t : mesh.triangles)
    if (surface.add_face(HeatVertex(t[0]), HeatVertex(t[1]), HeatVertex(t[2])) ==
        HeatSurfaceMesh::null_face())
      throw std::invalid_argument("heat method: mesh is not an oriented 2-manifold");
  // A generous bound on the Delaunay flipping that the method's constructor runs next.
  delaunay_checks_left = 64 * static_cast<long long>(surface.number_of_edges()) + 1'000'000;
  return surface;
}

// One intrinsic triangle (i, j, k) laid out in its own plane.
struct HeatFace {
  std::array<int, 3> vertex;  // input numbering, then elimination order once factorised
  // Heat gradient (eq. 3): grad u = sum_c u_c (N x e_c) / 2A, e_c the edge opposite
  // corner c; only its direction is used, so the 1 / 2A is dropped.
  std::array<Eigen::Vector2d, 3> rotated_opposite_edge;
};

// The corners at each vertex in compressed rows: corner 3 f + c (face f, its corner c) for
// every c with faces[f].vertex[c] = v, in increasing order, are
// corner[start[v]] .. corner[start[v + 1] - 1].
struct VertexCorners {
  std::vector<int> start, corner;
};
VertexCorners vertex_corners(const std::vector<HeatFace>& faces, int vertex_count) {
  VertexCorners corners;
  corners.start.assign(vertex_count + 1, 0);
  for (const HeatFace& face : faces)
    for (int v : face.vertex) ++corners.start[v + 1];
  for (int v = 0; v < vertex_count; ++v) corners.start[v + 1] += corners.start[v];
  corners.corner.resize(3 * faces.size());
  std::vector<int> fill(corners.start.begin(), corners.start.end() - 1);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int c = 0; c < 3; ++c)
      corners.corner[fill[faces[f].vertex[c]]++] = static_cast<int>(3 * f) + c;
  return corners;
}

// The intrinsic Delaunay triangulation face by face: vertices, planar layout, which edges
// are on the border, and each corner's divergence weight.
struct IntrinsicLayout {
  std::vector<HeatFace> faces;
  std::vector<std::array<Eigen::Vector2d, 3>> positions;
  std::vector<std::array<bool, 3>> border;
  std::vector<std::array<Eigen::Vector2d, 3>> divergence_weights;
  int edge_count = 0;  // of the input mesh
};

// Reads every intrinsic triangle: its vertices (input numbering), its planar layout and
// which of its edges are on the border; then the per-face constants.
IntrinsicLayout intrinsic_layout(const HeatIdt& idt, const HeatSurfaceMesh& surface) {
  const HeatSurfaceMesh& intrinsic = idt.triangle_mesh();
  // The intrinsic mesh is a copy of the input: map its vertices back through CGAL's own
  // correspondence (its distance map writes to the input vertex of an intrinsic one).
  std::vector<int> input_of(intrinsic.number_of_vertices(), -1);
  {
    HeatSurfaceMesh probe = surface;
    auto ids = probe.add_property_map<HeatVertex, double>("v:isopart_id", -1).first;
    auto writer = idt.vertex_distance_map(ids);
    for (auto v : vertices(idt)) put(writer, v, static_cast<double>(target(v.hd, intrinsic).idx()));
    for (HeatVertex v : probe.vertices())
      if (ids[v] >= 0) input_of[static_cast<std::size_t>(ids[v])] = static_cast<int>(v);
  }
  const auto& coordinates = idt.hcmap();
  IntrinsicLayout layout;
  layout.edge_count = static_cast<int>(surface.number_of_edges());
  layout.faces.reserve(intrinsic.number_of_faces());
  layout.positions.reserve(intrinsic.number_of_faces());
  layout.border.reserve(intrinsic.number_of_faces());
  for (auto f : intrinsic.faces()) {
    HeatFace face;
    std::array<Eigen::Vector2d, 3> p;
    std::array<bool, 3> on_border{};
    auto h = intrinsic.halfedge(f);
    for (int c = 0; c < 3; ++c) {
      const int intrinsic_vertex = static_cast<int>(intrinsic.target(h));
      face.vertex[c] = input_of[intrinsic_vertex];
      if (face.vertex[c] < 0) throw std::logic_error("heat method: unmapped intrinsic vertex");
      const auto& xy = get(coordinates, h);
      p[c] = Eigen::Vector2d(xy.first, xy.second);
      h = intrinsic.next(h);
      // Edge (c, c+1) is the halfedge after the one ending at c.
      on_border[c] = intrinsic.is_border(intrinsic.opposite(h));
    }
    const double orientation = cross(p[1] - p[0], p[2] - p[0]) >= 0 ? 1.0 : -1.0;
    const auto rotate = [&](const Eigen::Vector2d& e) {  // N x e, N the face normal
      return Eigen::Vector2d(-orientation * e.y(), orientation * e.x());
    };
    std::array<Eigen::Vector2d, 3> weight;
    for (int c = 0; c < 3; ++c) {
      const int a = (c + 1) % 3, b = (c + 2) % 3;
      face.rotated_opposite_edge[c] = rotate(p[b] - p[a]);
      // Edges leaving c: towards a (opposite angle at b) and towards b (angle at a).
      weight[c] = 0.5 * ((p[a] - p[c]) * cotangent(p[a], p[b], p[c]) +
                         (p[b] - p[c]) * cotangent(p[c], p[a], p[b]));
    }
    layout.faces.push_back(face);
    layout.divergence_weights.push_back(weight);
    layout.positions.push_back(p);
    layout.border.push_back(on_border);
  }
  return layout;
}

// The two operators of the heat method on the intrinsic layout (CGAL's choices): lumped
// mass M, cotan Laplacian L_c + 1e-8 I, t = mean edge length squared. Assembled column by
// column (a vertex: itself and its intrinsic neighbours, rows in increasing order; a vertex
// on no face has an empty column), each entry summing its terms in the order a triplet
// list of the faces would, so that the operators are those of Eigen's setFromTriplets bit
// for bit, without the list.
HeatOperators heat_operators(const IntrinsicLayout& layout, int vertex_count) {
  using SparseMatrix = Eigen::SparseMatrix<double>;
  const int n = vertex_count;
  const std::size_t face_count = layout.faces.size();
  // Per face: half the cot of the angle at each corner (eq. 5), twice the area.
  std::vector<std::array<double, 3>> half_cot(face_count);
  std::vector<double> twice_area(face_count);
  double edge_sum = 0;
  for (std::size_t f = 0; f < face_count; ++f) {
    const auto& p = layout.positions[f];
    twice_area[f] = std::abs(cross(p[1] - p[0], p[2] - p[0]));
    for (int c = 0; c < 3; ++c) {
      half_cot[f][c] = 0.5 * cotangent(p[(c + 2) % 3], p[c], p[(c + 1) % 3]);
      const double length = (p[(c + 1) % 3] - p[c]).norm();
      edge_sum += layout.border[f][c] ? length : 0.5 * length;
    }
  }
  const double mean_edge = edge_sum / static_cast<double>(layout.edge_count);
  const double time_step = mean_edge * mean_edge;

  const VertexCorners corners = vertex_corners(layout.faces, n);
  std::vector<int> column_start(n + 1, 0), rows;
  std::vector<double> cotan, heat;
  rows.reserve(7 * static_cast<std::size_t>(n));
  cotan.reserve(rows.capacity());
  heat.reserve(rows.capacity());
  std::vector<int> slot_of(n, -1);  // of a row in the current column
  std::vector<double> value;        // of the current column's entries
  std::vector<char> started;
  for (int v = 0; v < n; ++v) {
    const auto first = static_cast<std::ptrdiff_t>(rows.size());
    const int begin = corners.start[v], end = corners.start[v + 1];
    if (begin < end) rows.push_back(v);  // no face, no entry (as before)
    for (int k = begin; k < end; ++k)
      for (int w : layout.faces[corners.corner[k] / 3].vertex)
        if (w != v) rows.push_back(w);
    std::sort(rows.begin() + first, rows.end());
    rows.erase(std::unique(rows.begin() + first, rows.end()), rows.end());
    const auto size = static_cast<std::ptrdiff_t>(rows.size()) - first;
    for (std::ptrdiff_t at = 0; at < size; ++at) slot_of[rows[first + at]] = static_cast<int>(at);
    // The column's terms in the triplet list's order: faces in order, and in each face the
    // corners c with (a, b) the other two: (a, b, -h), (b, a, -h), (a, a, h), (b, b, h),
    // (c, c, 1e-8); the first term of an entry is its value, the others are added.
    value.assign(size, 0.0);
    started.assign(size, 0);
    const auto add = [&](int row, double term) {
      const int at = slot_of[row];
      value[at] = started[at] ? value[at] + term : term;
      started[at] = 1;
    };
    double mass = 0;
    bool mass_started = false;
    for (int k = begin; k < end; ++k) {
      const int f = corners.corner[k] / 3;
      if (k > begin && f == corners.corner[k - 1] / 3) continue;  // v at two of its corners
      const std::array<int, 3>& corner = layout.faces[f].vertex;
      for (int c = 0; c < 3; ++c) {
        const int a = corner[(c + 1) % 3], b = corner[(c + 2) % 3];
        const double h = half_cot[f][c];
        if (b == v) add(a, -h);
        if (a == v) add(b, -h);
        if (a == v) add(a, h);
        if (b == v) add(b, h);
        if (corner[c] == v) {
          add(v, 1e-8);
          mass = mass_started ? mass + twice_area[f] / 6 : twice_area[f] / 6;
          mass_started = true;
        }
      }
    }
    // M + t L_c as Eigen's sum of the two sparse matrices: m + t l on the diagonal, 0 + t l
    // elsewhere.
    for (std::ptrdiff_t at = 0; at < size; ++at) {
      cotan.push_back(value[at]);
      heat.push_back((rows[first + at] == v ? mass : 0.0) + time_step * value[at]);
      slot_of[rows[first + at]] = -1;
    }
    column_start[v + 1] = static_cast<int>(rows.size());
  }
  const auto matrix = [&](const std::vector<double>& values) {
    return SparseMatrix(Eigen::Map<const SparseMatrix>(n, n, static_cast<Eigen::Index>(rows.size()),
                                                       column_start.data(), rows.data(),
                                                       values.data()));
  };
  return {matrix(heat), matrix(cotan)};
}

// The intrinsic layout of `mesh` divided by `unit`. CGAL reports a failed construction (a
// badly conditioned mesh) with its own assertion exception; it becomes the
// std::invalid_argument the interface promises.
IntrinsicLayout intrinsic_layout(const Mesh& mesh, double unit) {
  const HeatSurfaceMesh surface = to_surface_mesh(mesh, 1.0 / unit);
  try {
    const HeatIdt idt(surface);
    return intrinsic_layout(idt, surface);
  } catch (const CGAL::Failure_exception& e) {
    throw std::invalid_argument(std::string("heat method: ") + e.message() +
                                " (badly conditioned mesh)");
  }
}

// The heat method (Crane, Weischedel & Wardetzky 2013) on the intrinsic Delaunay
// triangulation built by CGAL's Heat_method_3, with the operators of heat_operators,
// factorised once (in an order whose back-substitutions run on two threads); each source
// then costs two back-substitutions, a pass over the faces and one over the vertices.
// Every per-face constant of the gradient and divergence is precomputed at build time.
class HeatSolver final : public GeodesicSolver {
  using Face = HeatFace;

 public:
  // The mesh is brought to unit size by a power of two (exact: distances scale back
  // exactly).
  explicit HeatSolver(const Mesh& mesh)
      : vertex_count_(mesh.vertex_count()), unit_(power_of_two_extent(mesh)) {
    IntrinsicLayout layout = intrinsic_layout(mesh, unit_);
    const HeatOperators operators = heat_operators(layout, vertex_count_);
    const BisectionOrder order = bisection_order(operators.laplacian, mesh.positions);
    try {
      tbb::parallel_invoke([&] { heat_.emplace(operators.heat, order); },
                           [&] { poisson_.emplace(operators.laplacian, order); });
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument("heat method: the Laplacian could not be factorised");
    }
    // From here on every vertex is numbered by its place in the factors' elimination order,
    // the layout their solves read and write.
    faces_ = std::move(layout.faces);
    for (Face& face : faces_)
      for (int& v : face.vertex) v = order.new_index[v];
    build_corners(layout.divergence_weights);
    store_faces_in_elimination_order();
  }

  std::vector<double> distances_from(int source) const override {
    return std::move(distances_from_each({source})[0]);
  }

  int shared_batch_size() const override { return BisectedCholesky::max_block; }

  std::vector<std::vector<double>> distances_from_each(
      const std::vector<int>& sources) const override {
    const int count = static_cast<int>(sources.size());
    const std::vector<int>& position = heat_->order().new_index;  // the same for both
    std::vector<std::vector<double>> fields(count);
    for (int first = 0; first < count; first += BisectedCholesky::max_block) {
      const int k = std::min(BisectedCholesky::max_block, count - first);
      const auto at = [k](int position, int c) {
        return static_cast<std::size_t>(position) * k + c;
      };
      // Heat flow for time t from each source (eq. 1): (M + t L) u = delta_source; k
      // right-hand sides side by side in elimination order.
      std::vector<double> heat(static_cast<std::size_t>(vertex_count_) * k, 0.0);
      for (int c = 0; c < k; ++c) heat[at(position[sources[first + c]], c)] = 1;
      heat_->solve(k, heat);
      // Poisson equation L phi = div X (eq. 2), then shifted to zero at the source.
      std::vector<double> phi = normalized_gradient_divergence(k, heat);
      poisson_->solve(k, phi);
      tbb::parallel_for(0, k, [&](int c) {
        std::vector<double>& field = fields[first + c];
        field.resize(vertex_count_);
        const double at_source = phi[at(position[sources[first + c]], c)];
        for (int v = 0; v < vertex_count_; ++v) {
          const double value = phi[at(position[v], c)];
          field[v] = value == at_source ? 0.0 : std::abs(value - at_source) * unit_;
        }
        field = checked_distances(std::move(field));
      });
    }
    return fields;
  }

 private:
  // Divergence of the normalised gradient of the heat per vertex (eqs. 3 and 4) for k heat
  // fields side by side (u[v k + c]: field c at vertex v, in elimination order), in the
  // same layout: the direction per face (zero where no heat arrived), then gathered over
  // each vertex's corners in a fixed order. Each field goes through the operations of a
  // pass of its own; the fields of a face or corner are computed together (vectorised).
  std::vector<double> normalized_gradient_divergence(int k, const std::vector<double>& u) const {
    std::vector<double> divergence(u.size());
    with_block_size(k, [&](auto block) {
      constexpr int K = decltype(block)::value;
      using Field = Eigen::Array<double, K, 1>;  // one value per heat field
      using FieldsAt = Eigen::Map<const Field>;
      using FieldsTo = Eigen::Map<Field>;
      // direction[2 K f + c] and direction[2 K f + K + c]: the x and y of field c on face f.
      // Every entry is written below, so the buffer is not zeroed first.
      const auto direction = std::make_unique_for_overwrite<double[]>(2 * K * faces_.size());
      const auto face_directions = [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t f = range.begin(); f != range.end(); ++f) {
          const Face& face = faces_[f];
          const auto heat_at = [&](int c) {
            return FieldsAt(&u[static_cast<std::size_t>(face.vertex[c]) * K]).abs();
          };
          Field a = heat_at(0), b = heat_at(1), d = heat_at(2);
          // Heat values of roughly unit size (they decay by orders of magnitude); a
          // division by 1 where no heat arrived leaves them as they are.
          Field largest = a.max(b).max(d);
          largest = (largest > 0).select(largest, 1.0);
          a /= largest;
          b /= largest;
          d /= largest;
          const auto& e = face.rotated_opposite_edge;
          const Field gx = a * e[0].x() + b * e[1].x() + d * e[2].x();
          const Field gy = a * e[0].y() + b * e[1].y() + d * e[2].y();
          const Field magnitude = (gx * gx + gy * gy).sqrt();
          const Field divisor = (magnitude > 0).select(magnitude, 1.0);
          double* x = &direction[2 * K * f];
          FieldsTo{x} = (magnitude > 0).select(gx / divisor, 0.0);
          FieldsTo{x + K} = (magnitude > 0).select(gy / divisor, 0.0);
        }
      };
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, faces_.size(), 4096), face_directions);
      tbb::parallel_for(tbb::blocked_range<int>(0, vertex_count_, 4096), [&](const auto& range) {
        for (int v = range.begin(); v != range.end(); ++v) {
          Field sum = Field::Zero();
          for (int corner = corner_start_[v]; corner < corner_start_[v + 1]; ++corner) {
            const double* x = &direction[2 * K * static_cast<std::size_t>(corner_face_[corner])];
            const Eigen::Vector2d& w = corner_weight_[corner];
            sum += FieldsAt(x) * w.x() + FieldsAt(x + K) * w.y();
          }
          FieldsTo{&divergence[static_cast<std::size_t>(v) * K]} = sum;
        }
      });
    });
    return divergence;
  }

  // Calls f(std::integral_constant<int, k>) for k in [1, BisectedCholesky::max_block].
  template <int K = BisectedCholesky::max_block, typename F>
  static void with_block_size(int k, F&& f) {
    if constexpr (K > 1)
      if (k < K) return with_block_size<K - 1>(k, std::forward<F>(f));
    f(std::integral_constant<int, K>{});
  }

  // The corners at vertex v are [corner_start_[v], corner_start_[v + 1]), in face order:
  // the face of each and its divergence weight (eq. 4): div X at corner c = 1/2 sum of
  // cot(opposite angle) (e . X) over the two edges e leaving c, as one vector w with
  // div X = w . X.
  void build_corners(const std::vector<std::array<Eigen::Vector2d, 3>>& weights) {
    VertexCorners corners = vertex_corners(faces_, vertex_count_);
    corner_start_ = std::move(corners.start);
    corner_face_.resize(corners.corner.size());
    corner_weight_.resize(corners.corner.size());
    for (std::size_t slot = 0; slot < corners.corner.size(); ++slot) {
      const int corner = corners.corner[slot];
      corner_face_[slot] = corner / 3;
      corner_weight_[slot] = weights[corner / 3][corner % 3];
    }
  }

  // Reorders faces_ by their first vertex in elimination order, so that the pass over the
  // faces reads the heat of nearby vertices together; each vertex keeps its corners in
  // the order of build_corners (the sums of the divergence do not change).
  void store_faces_in_elimination_order() {
    std::vector<int> stored(faces_.size());
    for (std::size_t f = 0; f < faces_.size(); ++f) stored[f] = static_cast<int>(f);
    const auto first_vertex = [&](int f) {
      return std::min({faces_[f].vertex[0], faces_[f].vertex[1], faces_[f].vertex[2]});
    };
    std::stable_sort(stored.begin(), stored.end(),
                     [&](int a, int b) { return first_vertex(a) < first_vertex(b); });
    std::vector<int> place(faces_.size());
    std::vector<Face> faces(faces_.size());
    for (std::size_t p = 0; p < stored.size(); ++p) {
      place[stored[p]] = static_cast<int>(p);
      faces[p] = faces_[stored[p]];
    }
    faces_ = std::move(faces);
    for (int& f : corner_face_) f = place[f];
  }

  int vertex_count_;
  double unit_;  // positions were divided by it; distances are multiplied back
  std::vector<Face> faces_;
  std::vector<int> corner_start_, corner_face_;
  std::vector<Eigen::Vector2d> corner_weight_;
  std::optional<BisectedCholesky> heat_, poisson_;
};

// What every geodesic computation refuses: an empty mesh, a non-finite position.
void check_geodesic_input(const Mesh& mesh) {
  if (mesh.vertex_count() == 0 || mesh.face_count() == 0)
    throw std::invalid_argument("geodesics: empty mesh");
  for (const auto& p : mesh.positions)
    if (!p.allFinite()) throw std::invalid_argument("geodesics: non-finite vertex position");
}

}  // namespace

HeatOperators heat_method_operators(const Mesh& mesh) {
  check_geodesic_input(mesh);
  return heat_operators(intrinsic_layout(mesh, power_of_two_extent(mesh)), mesh.vertex_count());
}

std::unique_ptr<GeodesicSolver> make_geodesic_solver(const Mesh& mesh, GeodesicBackend backend) {
  check_geodesic_input(mesh);
  if (backend == GeodesicBackend::dijkstra) return std::make_unique<DijkstraSolver>(mesh);
  return std::make_unique<HeatSolver>(mesh);
}

}  // namespace isopart
