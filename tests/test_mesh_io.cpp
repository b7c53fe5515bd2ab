// Loading: repair, orientation, largest component, file numbering, clear errors.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>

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
