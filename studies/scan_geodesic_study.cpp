// scan_geodesic_study: where does a range scan's excess length come from? For a scan cut
// from a mesh in its own triangulation (ground truth = the mesh's vertex of every scan
// vertex) and its true scale, the geodesics between the scan's first K samples are compared
// with the geodesics between the same points on the complete mesh, times the scale:
//   ratio_ij = g_scan(i, j) / (scale * g_mesh(gt(i), gt(j)))   (1 = no excess).
// Printed for the heat method and for Dijkstra, raw and with the descriptor's noise
// lengthening divided out, overall and by pair class: pairs that cannot have detoured
// (g_scan <= bd(i) + bd(j), bd = Euclidean boundary distance), pairs by the nearer sample's
// boundary distance, and the pairs' chords (|p_i - p_j| / (scale |q_i - q_j|), exact for a
// crop of the same pose). A measurement program.
//
// Usage: scan_geodesic_study SCAN MESH GT SCALE [-K 64]
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "boundary_notches.hpp"
#include "evaluation.hpp"
#include "geodesics.hpp"
#include "mesh_io.hpp"
#include "scan_boundary.hpp"
#include "shape_descriptor.hpp"

namespace {

using namespace isopart;

using Kernel = CGAL::Simple_cartesian<double>;
using Surface = CGAL::Surface_mesh<Kernel::Point_3>;
using ShortestPaths =
    CGAL::Surface_mesh_shortest_path<CGAL::Surface_mesh_shortest_path_traits<Kernel, Surface>>;

// Exact polyhedral geodesics (Xin and Wang's algorithm in CGAL) among `vertices`.
std::vector<std::vector<double>> exact_geodesics(const Mesh& mesh,
                                                 const std::vector<int>& vertices) {
  Surface surface;
  std::vector<Surface::Vertex_index> index;
  for (const Eigen::Vector3d& p : mesh.positions)
    index.push_back(surface.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z())));
  for (const auto& t : mesh.triangles) surface.add_face(index[t[0]], index[t[1]], index[t[2]]);
  std::vector<std::vector<double>> result;
  for (int source : vertices) {
    ShortestPaths paths(surface);
    paths.add_source_point(index[source]);
    std::vector<double> row;
    for (int v : vertices) row.push_back(paths.shortest_distance_to_source_points(index[v]).first);
    result.push_back(row);
  }
  return result;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1))];
}

double median(std::vector<double> values) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

struct PairRecord {
  double heat_ratio, dijkstra_ratio, chord_ratio;
  double scan_geodesic;  // heat, raw
  double mesh_geodesic;  // heat
  double nearer_boundary, boundary_sum;
};

void print_row(const std::string& what, const std::vector<PairRecord>& pairs, double lengthening) {
  std::vector<double> heat, dijkstra, chord;
  for (const PairRecord& p : pairs) {
    heat.push_back(p.heat_ratio);
    dijkstra.push_back(p.dijkstra_ratio);
    chord.push_back(p.chord_ratio);
  }
  fmt::print("{:<34} {:>6} {:>+8.1f} % {:>+8.1f} % {:>+8.1f} % {:>+8.1f} %\n", what, pairs.size(),
             100 * (median(heat) - 1), 100 * (median(heat) / lengthening - 1),
             100 * (median(dijkstra) - 1), 100 * (median(chord) - 1));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Excess length of a scan's geodesics over the complete mesh's"};
  std::string scan_path, mesh_path, gt_path;
  double scale = 1;
  int k = 64, exact = 0;
  app.add_option("SCAN", scan_path)->required();
  app.add_option("MESH", mesh_path)->required();
  app.add_option("GT", gt_path)->required();
  app.add_option("SCALE", scale)->required();
  app.add_option("-K", k, "scan samples compared");
  app.add_option("--exact", exact, "also exact geodesics among the first E of them (slow)");
  bool closed = false;
  app.add_flag("--close-notches", closed,
               "scan paths on the scan with its boundary notches closed (boundary_notches.hpp)");
  NotchParams notches;
  double ear_degrees = notches.largest_ear_angle * 180 / std::numbers::pi;
  double normal_degrees = notches.largest_normal_angle * 180 / std::numbers::pi;
  app.add_option("--ear-angle", ear_degrees, "with --close-notches: largest ear angle (degrees)");
  app.add_option("--ear-edge", notches.longest_new_edge,
                 "with --close-notches: longest new edge (mean edge lengths)");
  app.add_option("--ear-normal", normal_degrees,
                 "with --close-notches: largest ear normal angle (degrees)");
  CLI11_PARSE(app, argc, argv);

  const Mesh scan = load_mesh(scan_path).mesh;
  const Mesh mesh = load_mesh(mesh_path).mesh;
  const std::vector<int> truth = read_ground_truth(gt_path);
  const ShapeDescriptor descriptor = describe_shape(scan, DescriptorParams{});
  const std::vector<int> mesh_vertex = internal_vertex_of_file_vertex(mesh);

  std::vector<int> scan_vertices, mesh_vertices;
  for (int s = 0; s < descriptor.samples.size() && static_cast<int>(scan_vertices.size()) < k;
       ++s) {
    const int v = descriptor.samples.vertices[s];
    const int file = scan.file_vertex_id(v);
    if (file >= static_cast<int>(truth.size()) || truth[file] < 0) continue;
    const int target_file = truth[file];
    if (target_file >= static_cast<int>(mesh_vertex.size()) || mesh_vertex[target_file] < 0)
      continue;
    scan_vertices.push_back(v);
    mesh_vertices.push_back(mesh_vertex[target_file]);
  }
  const std::vector<double> boundary =
      boundary_distances(scan, boundary_vertices(scan), scan_vertices);

  auto fields = [](const Mesh& m, GeodesicBackend backend, const std::vector<int>& sources) {
    return make_geodesic_solver(m, backend)->distances_from_each(sources);
  };
  notches.largest_ear_angle = ear_degrees * std::numbers::pi / 180;
  notches.largest_normal_angle = normal_degrees * std::numbers::pi / 180;
  const Mesh scan_measured = closed ? close_boundary_notches(scan, notches).mesh : scan;
  const auto scan_heat = fields(scan_measured, GeodesicBackend::heat, scan_vertices);
  const auto mesh_heat = fields(mesh, GeodesicBackend::heat, mesh_vertices);
  const auto scan_dijkstra = fields(scan_measured, GeodesicBackend::dijkstra, scan_vertices);
  const auto mesh_dijkstra = fields(mesh, GeodesicBackend::dijkstra, mesh_vertices);

  const double radius = descriptor.dense_radius();
  std::vector<PairRecord> pairs;
  const int n = static_cast<int>(scan_vertices.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const int a = scan_vertices[i], b = scan_vertices[j];
      const int c = mesh_vertices[i], d = mesh_vertices[j];
      const double chord_mesh = (mesh.positions[c] - mesh.positions[d]).norm();
      if (mesh_heat[i][d] <= 0 || chord_mesh <= 0) continue;
      pairs.push_back({scan_heat[i][b] / (scale * mesh_heat[i][d]),
                       scan_dijkstra[i][b] / (scale * mesh_dijkstra[i][d]),
                       (scan.positions[a] - scan.positions[b]).norm() / (scale * chord_mesh),
                       scan_heat[i][b], mesh_heat[i][d], std::min(boundary[i], boundary[j]),
                       boundary[i] + boundary[j]});
    }

  fmt::print("{}: {} samples compared, {} pairs, noise lengthening {:.4f}, dense radius {:.4g}\n",
             scan_path, n, pairs.size(), descriptor.noise_lengthening, radius);
  fmt::print("{:<34} {:>6} {:>10} {:>10} {:>10} {:>10}\n", "median excess over scale", "pairs",
             "heat", "heat/len", "dijkstra", "chord");
  print_row("all pairs", pairs, descriptor.noise_lengthening);
  std::vector<PairRecord> certified, uncertified;
  for (const PairRecord& p : pairs)
    (p.scan_geodesic <= p.boundary_sum ? certified : uncertified).push_back(p);
  print_row("cannot detour (g <= bd_i + bd_j)", certified, descriptor.noise_lengthening);
  print_row("may detour", uncertified, descriptor.noise_lengthening);
  for (double lo : {0.0, 0.5, 1.0, 2.0}) {
    const double hi = lo == 0.0 ? 0.5 : lo == 0.5 ? 1.0 : lo == 1.0 ? 2.0 : 1e300;
    std::vector<PairRecord> band;
    for (const PairRecord& p : pairs)
      if (p.nearer_boundary >= lo * radius && p.nearer_boundary < hi * radius) band.push_back(p);
    print_row(fmt::format("nearer bd in [{}, {}) r", lo, hi > 1e9 ? INFINITY : hi), band,
              descriptor.noise_lengthening);
  }
  double mesh_diameter = 0;
  for (const PairRecord& p : pairs) mesh_diameter = std::max(mesh_diameter, p.mesh_geodesic);
  for (double share : {0.05, 0.1, 0.2, 0.4}) {
    std::vector<PairRecord> band;
    for (const PairRecord& p : pairs)
      if (p.mesh_geodesic < share * mesh_diameter) band.push_back(p);
    print_row(fmt::format("mesh geodesic < {} x largest", share), band,
              descriptor.noise_lengthening);
  }
  std::vector<double> heat_all;
  for (const PairRecord& p : pairs) heat_all.push_back(p.heat_ratio);
  fmt::print("heat ratio quantiles 5/10/25/50/75 %: {:+.1f} {:+.1f} {:+.1f} {:+.1f} {:+.1f}\n",
             100 * (quantile(heat_all, 0.05) - 1), 100 * (quantile(heat_all, 0.10) - 1),
             100 * (quantile(heat_all, 0.25) - 1), 100 * (quantile(heat_all, 0.5) - 1),
             100 * (quantile(heat_all, 0.75) - 1));
  if (exact > 0) {
    const int e = std::min(exact, n);
    const std::vector<int> scan_first(scan_vertices.begin(), scan_vertices.begin() + e);
    const std::vector<int> mesh_first(mesh_vertices.begin(), mesh_vertices.begin() + e);
    const auto scan_exact = exact_geodesics(scan_measured, scan_first);
    const auto mesh_exact = exact_geodesics(mesh, mesh_first);
    std::vector<double> exact_ratio, heat_ratio, heat_scan_error, heat_mesh_error;
    for (int i = 0; i < e; ++i)
      for (int j = i + 1; j < e; ++j) {
        exact_ratio.push_back(scan_exact[i][j] / (scale * mesh_exact[i][j]));
        heat_ratio.push_back(scan_heat[i][scan_first[j]] / (scale * mesh_heat[i][mesh_first[j]]));
        heat_scan_error.push_back(scan_heat[i][scan_first[j]] / scan_exact[i][j]);
        heat_mesh_error.push_back(mesh_heat[i][mesh_first[j]] / mesh_exact[i][j]);
      }
    fmt::print(
        "first {} samples: exact excess {:+.1f} % (heat {:+.1f} %); heat / exact on the scan "
        "{:+.1f} %, on the mesh {:+.1f} %\n",
        e, 100 * (median(exact_ratio) - 1), 100 * (median(heat_ratio) - 1),
        100 * (median(heat_scan_error) - 1), 100 * (median(heat_mesh_error) - 1));
    fmt::print("exact ratio quantiles 5/10/25/50 %: {:+.1f} {:+.1f} {:+.1f} {:+.1f}\n",
               100 * (quantile(exact_ratio, 0.05) - 1), 100 * (quantile(exact_ratio, 0.10) - 1),
               100 * (quantile(exact_ratio, 0.25) - 1), 100 * (quantile(exact_ratio, 0.5) - 1));
  }
  return 0;
}
