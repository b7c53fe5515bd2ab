// Loading: repair, orientation, largest component, file numbering, clear errors.
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "geodesics.hpp"
#include "mesh_io.hpp"
#include "primitive_meshes.hpp"

using namespace isopart;
namespace fs = std::filesystem;

namespace {

fs::path scratch_dir() {
  const fs::path dir = fs::temp_directory_path() / "isopart_test_mesh_io";
  fs::create_directories(dir);
  return dir;
}

std::string write_text(const std::string& name, const std::string& text) {
  const fs::path path = scratch_dir() / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of(const std::string& path) {
  try {
    load_mesh(path);
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("an icosphere round-trips through OFF unchanged", "[mesh_io]") {
  const Mesh sphere = icosphere(2);
  const std::string path = (scratch_dir() / "sphere.off").string();
  write_off(sphere, path);
  const LoadedMesh loaded = load_mesh(path);
  CHECK(loaded.mesh.vertex_count() == sphere.vertex_count());
  CHECK(loaded.mesh.face_count() == sphere.face_count());
  CHECK(loaded.report.components == 1);
  CHECK(surface_area(loaded.mesh) == Approx(surface_area(sphere)).epsilon(1e-9));
  for (int v = 0; v < loaded.mesh.vertex_count(); ++v) {
    const int file_vertex = loaded.mesh.file_vertex_id(v);
    CHECK((loaded.mesh.positions[v] - sphere.positions[file_vertex]).norm() < 1e-12);
  }
}

TEST_CASE("the largest component is kept and file numbers survive", "[mesh_io]") {
  // A lone vertex 0 (unreferenced), a small triangle (vertices 1-3), and a tetrahedron
  // surface (vertices 4-7) with one duplicated point (8 == 7) used by one face, and a
  // degenerate face.
  const std::string path = write_text("components.off",
                                      "OFF\n9 7 0\n"
                                      "9 9 9\n"
                                      "5 5 5\n6 5 5\n5 6 5\n"
                                      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 0 1\n"
                                      "3 1 2 3\n"
                                      "3 4 6 5\n3 4 5 7\n3 4 7 6\n3 5 6 8\n"
                                      "3 4 5 5\n3 4 4 4\n");
  const LoadedMesh loaded = load_mesh(path);
  CHECK(loaded.report.components == 2);
  CHECK(loaded.mesh.vertex_count() == 4);
  CHECK(loaded.mesh.face_count() == 4);
  for (int v = 0; v < loaded.mesh.vertex_count(); ++v) {
    const int file_vertex = loaded.mesh.file_vertex_id(v);
    CHECK(file_vertex >= 4);
    CHECK(file_vertex <= 7);  // the duplicate 8 maps to the first of its position, 7
  }
  // Oriented consistently: the closed tetrahedron's signed volume is non-zero and all
  // faces agree (volume magnitude 1/6).
  double volume = 0;
  for (const auto& t : loaded.mesh.triangles)
    volume += loaded.mesh.positions[t[0]].dot(
                  loaded.mesh.positions[t[1]].cross(loaded.mesh.positions[t[2]])) /
              6.0;
  CHECK(std::abs(volume) == Approx(1.0 / 6.0));
}

TEST_CASE("inconsistently wound faces are re-oriented", "[mesh_io]") {
  Mesh sphere = icosphere(1);
  for (std::size_t f = 0; f < sphere.triangles.size(); f += 3)
    std::swap(sphere.triangles[f][1], sphere.triangles[f][2]);
  const std::string path = (scratch_dir() / "flipped.off").string();
  write_off(sphere, path);
  const LoadedMesh loaded = load_mesh(path);
  // Every edge is used once in each direction by a consistently oriented closed mesh.
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : loaded.mesh.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    CHECK(count == 1);
    CHECK(directed.count({edge.second, edge.first}) == 1);
  }
}

TEST_CASE("bad input gives one line naming the file and the problem", "[mesh_io]") {
  const std::string empty = write_text("empty.off", "");
  CHECK_THAT(error_of(empty), Catch::Contains("empty.off") && Catch::Contains("empty"));
  const std::string garbage = write_text("garbage.off", "this is not a mesh\n1 2 3\n");
  CHECK_THAT(error_of(garbage), Catch::Contains("garbage.off") && Catch::Contains("unreadable"));
  const std::string text = write_text("notes.txt", "hello");
  CHECK_THAT(error_of(text), Catch::Contains("notes.txt") && Catch::Contains("unsupported"));
  CHECK_THAT(error_of((scratch_dir() / "missing.off").string()), Catch::Contains("no such file"));
  const std::string flat =
      write_text("degenerate.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n");
  CHECK_THAT(error_of(flat), Catch::Contains("degenerate"));
  for (const std::string& path : {empty, garbage, text, flat})
    CHECK(error_of(path).find('\n') == std::string::npos);
}

TEST_CASE("OBJ, PLY and STL are read too", "[mesh_io]") {
  const std::string obj = write_text("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4 3\n");
  const LoadedMesh quad = load_mesh(obj);
  CHECK(quad.mesh.face_count() == 2);  // the quad is fanned
  CHECK(quad.report.triangulated_polygons == 1);
  const std::string ply = write_text("tri.ply",
                                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                     "property float y\nproperty float z\nelement face 1\n"
                                     "property list uchar int vertex_indices\nend_header\n"
                                     "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  CHECK(load_mesh(ply).mesh.face_count() == 1);
  const std::string stl = write_text("tri.stl",
                                     "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                     "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  CHECK(load_mesh(stl).mesh.face_count() == 1);
}

namespace {

std::string write_bytes(const std::string& name, const std::string& bytes) {
  const fs::path path = scratch_dir() / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path.string();
}

template <typename T>
void append_binary(std::string& out, T value, bool big_endian = false) {
  char raw[sizeof value];
  std::memcpy(raw, &value, sizeof value);
  if (big_endian) std::reverse(raw, raw + sizeof value);
  out.append(raw, sizeof value);
}

// The regular tetrahedron on (0,0,0), (10,0,0), (0,10,0), (0,0,10), outward faces.
const std::vector<std::array<int, 3>> tetrahedron_faces = {
    {0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
const std::vector<std::array<double, 3>> tetrahedron_points = {
    {0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}};

void check_tetrahedron(const LoadedMesh& loaded) {
  REQUIRE(loaded.mesh.vertex_count() == 4);
  REQUIRE(loaded.mesh.face_count() == 4);
  for (int v = 0; v < 4; ++v) {
    const auto& expected = tetrahedron_points[loaded.mesh.file_vertex_id(v)];
    CHECK(loaded.mesh.positions[v] == Eigen::Vector3d(expected[0], expected[1], expected[2]));
  }
  CHECK(surface_area(loaded.mesh) == Approx(3 * 50 + std::sqrt(3.0) / 4 * 200));
}

void check_same_mesh(const Mesh& a, const Mesh& b) {
  REQUIRE(a.vertex_count() == b.vertex_count());
  REQUIRE(a.face_count() == b.face_count());
  CHECK(a.positions == b.positions);
  CHECK(a.triangles == b.triangles);
  CHECK(a.file_vertex_ids == b.file_vertex_ids);
}

}  // namespace

TEST_CASE("PLY with integer coordinates, in every encoding, is read", "[mesh_io]") {
  // The reproducer: 'property int x' crashed CGAL's reader.
  const std::string ascii = write_text(
      "int.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty int x\nproperty int y\nproperty int z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n10 0 0\n0 10 "
      "0\n0 0 10\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  check_tetrahedron(load_mesh(ascii));
  // Binary, both byte orders, mixed scalar types and an extra element to skip.
  for (const bool big : {false, true}) {
    std::string bytes = std::string("ply\nformat ") +
                        (big ? "binary_big_endian" : "binary_little_endian") +
                        " 1.0\ncomment mixed types\nelement vertex 4\nproperty short x\n"
                        "property uchar y\nproperty double z\nproperty float confidence\n"
                        "element face 4\nproperty list uint ushort vertex_indices\n"
                        "element edge 1\nproperty int a\nproperty list uchar char b\nend_header\n";
    for (const auto& p : tetrahedron_points) {
      append_binary(bytes, static_cast<std::int16_t>(p[0]), big);
      append_binary(bytes, static_cast<std::uint8_t>(p[1]), big);
      append_binary(bytes, p[2], big);
      append_binary(bytes, 0.5f, big);
    }
    for (const auto& f : tetrahedron_faces) {
      append_binary(bytes, std::uint32_t{3}, big);
      for (const int v : f) append_binary(bytes, static_cast<std::uint16_t>(v), big);
    }
    append_binary(bytes, std::int32_t{7}, big);
    append_binary(bytes, std::uint8_t{1}, big);
    append_binary(bytes, std::int8_t{-1}, big);
    check_tetrahedron(load_mesh(write_bytes(big ? "big.ply" : "little.ply", bytes)));
  }
}

TEST_CASE("binary STL is read and its corners merged", "[mesh_io]") {
  std::string bytes(80, ' ');
  append_binary(bytes, std::uint32_t(tetrahedron_faces.size()));
  for (const auto& f : tetrahedron_faces) {
    for (int k = 0; k < 3; ++k) append_binary(bytes, 0.0f);  // normal
    for (const int v : f)
      for (const double c : tetrahedron_points[v]) append_binary(bytes, static_cast<float>(c));
    append_binary(bytes, std::uint16_t{0});
  }
  const LoadedMesh loaded = load_mesh(write_bytes("tetra.stl", bytes));
  REQUIRE(loaded.mesh.vertex_count() == 4);
  CHECK(loaded.mesh.face_count() == 4);
  CHECK(!loaded.report.repaired);  // merging the corners left a clean manifold
  CHECK(surface_area(loaded.mesh) == Approx(3 * 50 + std::sqrt(3.0) / 4 * 200));
}

TEST_CASE("the fast path and CGAL's repair path give the same mesh on clean input", "[mesh_io]") {
  Mesh sphere = icosphere(3);
  // An open, two-component variant with an unreferenced vertex too: the faces around
  // vertex 0 dropped (a hole) and a small tetrahedron added far away.
  Mesh open = icosphere(2);
  std::erase_if(open.triangles, [](const auto& t) { return t[0] == 0 || t[1] == 0 || t[2] == 0; });
  const int first = open.vertex_count();
  for (const auto& p : tetrahedron_points) open.positions.emplace_back(p[0] + 50, p[1], p[2]);
  for (const auto& f : tetrahedron_faces)
    open.triangles.push_back({f[0] + first, f[1] + first, f[2] + first});
  for (const Mesh* source : {&sphere, &open}) {
    PolygonSoup soup;
    for (const auto& p : source->positions) soup.points.push_back({p.x(), p.y(), p.z()});
    for (const auto& t : source->triangles) {
      soup.corners.insert(soup.corners.end(), t.begin(), t.end());
      soup.face_offsets.push_back(static_cast<int>(soup.corners.size()));
    }
    const LoadedMesh fast = mesh_from_soup(soup, "clean");
    const LoadedMesh repaired = mesh_from_soup(soup, "clean", RepairPath::always);
    CHECK(!fast.report.repaired);
    CHECK(repaired.report.repaired);
    check_same_mesh(fast.mesh, repaired.mesh);
    CHECK(fast.report.components == repaired.report.components);
    CHECK(fast.report.components == (source == &sphere ? 1 : 2));
    CHECK(fast.report.dropped_vertices == repaired.report.dropped_vertices);
    CHECK(fast.report.reoriented_outward == repaired.report.reoriented_outward);
  }
}

TEST_CASE("soups that need repair take the repair path", "[mesh_io]") {
  // Two tetrahedra sharing one vertex (a non-manifold vertex), and one face flipped.
  PolygonSoup soup;
  for (const auto& p : tetrahedron_points) soup.points.push_back(p);
  for (const auto& p : tetrahedron_points) soup.points.push_back({-p[0], -p[1], -p[2]});
  soup.points[4] = soup.points[0];  // shared apex, as a duplicate point
  std::vector<std::array<int, 3>> faces = tetrahedron_faces;
  for (const auto& f : tetrahedron_faces) faces.push_back({f[0] + 4, f[1] + 4, f[2] + 4});
  std::swap(faces[1][1], faces[1][2]);
  for (const auto& t : faces) {
    soup.corners.insert(soup.corners.end(), t.begin(), t.end());
    soup.face_offsets.push_back(static_cast<int>(soup.corners.size()));
  }
  const LoadedMesh loaded = mesh_from_soup(soup, "bowtie");
  CHECK(loaded.report.repaired);
  CHECK(loaded.report.split_vertices == 1);
  CHECK(loaded.mesh.face_count() == 4);
}

TEST_CASE("hostile numbers and counts are refused before any work", "[mesh_io]") {
  const std::string nan_off = write_text("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n");
  CHECK_THAT(error_of(nan_off), Catch::Contains("nan.off") && Catch::Contains("non-finite"));
  const std::string inf_off =
      write_text("inf.off", "OFF\n3 1 0\n0 0 0\n1e999 0 0\n0 1 0\n3 0 1 2\n");
  CHECK_THAT(error_of(inf_off), Catch::Contains("non-finite"));
  const std::string huge = write_text("huge.obj", "v 0 0 0\nv 1e200 0 0\nv 0 1 0\nf 1 2 3\n");
  CHECK_THAT(error_of(huge), Catch::Contains("huge.obj") && Catch::Contains("1e100"));
  // A header promising 1e8 faces in a file of a few bytes fails at once.
  const std::string lying =
      write_text("lying.off", "OFF\n3 100000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  CHECK_THAT(error_of(lying), Catch::Contains("lying.off") && Catch::Contains("header promises"));
  const std::string lying_ply = write_text(
      "lying.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 200000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n");
  CHECK_THAT(error_of(lying_ply), Catch::Contains("header promises"));
  const std::string early = write_text(
      "early.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n0\n");
  CHECK_THAT(error_of(early),
             Catch::Contains("early.ply") && Catch::Contains("before any element"));
  const std::string float_index = write_text(
      "float_index.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
      "z\nelement face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 "
      "0\n3 0 1 2\n");
  CHECK_THAT(error_of(float_index), Catch::Contains("integer"));
  const std::string out_of_range = write_text("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  CHECK_THAT(error_of(out_of_range), Catch::Contains("does not exist"));
  const std::string bad_stl = write_bytes("short.stl", std::string(100, '\0'));
  CHECK_THAT(error_of(bad_stl), Catch::Contains("short.stl") && Catch::Contains("STL"));
  CHECK_THAT(error_of(scratch_dir().string()), Catch::Contains("folder"));
  for (const std::string& path : {nan_off, huge, lying, early, float_index, bad_stl})
    CHECK(error_of(path).find('\n') == std::string::npos);
}

TEST_CASE("a vertex far from the rest does not reach the geodesics as a sliver", "[mesh_io]") {
  // The audit's hang: one vertex at y = 1e16 made the heat method flip forever. Its
  // triangles are degenerate in double precision and are dropped as degenerate.
  Mesh sphere = icosphere(2);
  sphere.positions[0] = Eigen::Vector3d(0, 1e16, 0);
  const std::string path = (scratch_dir() / "far.off").string();
  write_off(sphere, path);
  const LoadedMesh loaded = load_mesh(path);
  for (const auto& p : loaded.mesh.positions) CHECK(p.norm() < 2);
  const auto solver = make_geodesic_solver(loaded.mesh, GeodesicBackend::heat);
  for (const double d : solver->distances_from(0)) CHECK(std::isfinite(d));
}

TEST_CASE("every fuzz finding loads cleanly or is refused with a message", "[mesh_io]") {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(ISOPART_FUZZ_REGRESSIONS)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl") continue;
    ++files;
    INFO(entry.path().string());
    try {
      const LoadedMesh loaded = load_mesh(entry.path().string());
      for (const GeodesicBackend backend : {GeodesicBackend::dijkstra, GeodesicBackend::heat}) {
        try {
          const auto distances = make_geodesic_solver(loaded.mesh, backend)->distances_from(0);
          CHECK(distances.size() == static_cast<std::size_t>(loaded.mesh.vertex_count()));
        } catch (const std::invalid_argument& e) {
          CHECK(std::string(e.what()).find('\n') == std::string::npos);
        }
      }
    } catch (const MeshError& e) {
      CHECK_THAT(e.what(), Catch::Contains(entry.path().filename().string()));
    }
  }
  CHECK(files >= 2);
}

TEST_CASE("a vertex far from the rest (an absurd bounding box) is refused", "[mesh_io]") {
  // The mutation audit's hangs: one coordinate replaced by 1e8 on a unit sphere.
  Mesh sphere = icosphere(2);
  sphere.positions[44] = Eigen::Vector3d(-0.56, 1e8, 0.18);
  const std::string path = (scratch_dir() / "spike.off").string();
  write_off(sphere, path);
  CHECK_THAT(error_of(path), Catch::Contains("spike.off") && Catch::Contains("far from the rest"));
  // A long, finely sampled but ordinary shape passes: a 1000 x 1 strip of unit squares.
  Mesh strip;
  for (int i = 0; i <= 1000; ++i)
    for (int j = 0; j <= 1; ++j) strip.positions.emplace_back(i, j, 0.01 * (i % 2));
  for (int i = 0; i < 1000; ++i) {
    strip.triangles.push_back({2 * i, 2 * i + 2, 2 * i + 3});
    strip.triangles.push_back({2 * i, 2 * i + 3, 2 * i + 1});
  }
  const std::string strip_path = (scratch_dir() / "strip.off").string();
  write_off(strip, strip_path);
  CHECK(load_mesh(strip_path).mesh.vertex_count() == 2002);
}
