// What became of an input mesh on its way to a descriptor, in one line for the user: the
// pieces dropped (with their vertex counts), vertices split or merged, faces removed,
// polygons triangulated, and a decimated copy measured in its place.
#pragma once

#include <string>

#include "mesh_io.hpp"

namespace isopart {

struct InputChanges {
  LoadReport load;            // what load_mesh's cleaning did
  int kept_vertices = 0;      // of the cleaned mesh
  int kept_faces = 0;         // of the cleaned mesh
  int measured_vertices = 0;  // ShapeDescriptor::measured_vertex_count; 0: not described
  int notch_faces = 0;        // ShapeDescriptor::measured_notch_faces
  bool decimated() const { return measured_vertices > 0 && measured_vertices < kept_vertices; }
  bool changed() const;  // anything besides the outward turn of the faces
};

InputChanges input_changes(const LoadedMesh& loaded, int measured_vertices, int notch_faces = 0);

// "kept as given (V vertices, F faces)" or e.g. "5 pieces, kept the largest (9259 of 9675
// vertices; dropped 4 pieces of 300, 80, 20, 16 vertices); 1 vertex split; 2 vertices merged;
// 12 faces removed; geodesics on a copy decimated to 99996 vertices; paths measured with 712
// faces closing boundary notches".
std::string input_changes_text(const InputChanges& changes);

}  // namespace isopart
