// Reading meshes from files (OFF, OBJ, PLY, STL) and cleaning them into a single oriented,
// connected triangle mesh; writing OFF and colored PLY.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "mesh.hpp"
#include "polygon_soup.hpp"

namespace isopart {

// Thrown for input that cannot become a usable mesh; what() is one line naming the file
// and the problem.
struct MeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What cleaning did, for the user to see.
struct LoadReport {
  int file_vertices = 0;
  int file_faces = 0;
  int components = 0;        // connected components after repair
  int dropped_vertices = 0;  // not in the kept component, unreferenced or merged
  int dropped_faces = 0;     // degenerate, duplicate, or outside the kept component
  int split_vertices = 0;    // copies made to resolve non-manifold vertices
  int merged_vertices = 0;   // at the position of a lower-numbered vertex, merged into it
  // The vertex count of each connected component dropped (all but the largest), largest
  // first; in the file's vertices, split copies counted.
  std::vector<int> dropped_piece_vertices;
  int dropped_piece_faces = 0;      // faces of those components (counted in dropped_faces too)
  int triangulated_polygons = 0;    // faces with more than three corners, fanned
  bool reoriented_outward = false;  // all faces flipped so that normals point outward
  bool repaired = false;            // took CGAL's soup repair and orientation path
};

struct LoadedMesh {
  Mesh mesh;
  LoadReport report;
};

// Reads a polygon soup (refusing non-finite or absurd coordinates and lying counts before
// anything is reserved or computed), repairs it (merges duplicate points, drops degenerate
// and duplicate faces, triangulates polygons), orients it consistently (splitting
// non-manifold vertices), and keeps the largest connected component (by face count).
// mesh.file_vertex_ids maps every kept vertex to its number in the file.
LoadedMesh load_mesh(const std::string& path);

// The reading half of load_mesh: the file's points and faces as it lists them. Throws
// MeshError as load_mesh does.
PolygonSoup read_polygon_soup_file(const std::string& path);

// Which way a soup becomes a mesh: `automatic` merges duplicate points and takes CGAL's
// repair and orientation only when the result is not already an oriented manifold;
// `always` takes it regardless (the two agree on a clean soup).
enum class RepairPath { automatic, always };

// The cleaning half of load_mesh; `path` names the source in error messages.
LoadedMesh mesh_from_soup(const PolygonSoup& soup, const std::string& path,
                          RepairPath repair = RepairPath::automatic);

// Writes an OFF file (positions and triangles as they are, no file ids).
void write_off(const Mesh& mesh, const std::string& path);

// Writes an ASCII PLY with one RGB color (0..255) per vertex.
void write_colored_ply(const Mesh& mesh, const std::vector<std::array<unsigned char, 3>>& colors,
                       const std::string& path);

}  // namespace isopart
