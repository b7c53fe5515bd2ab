// A mesh as Python passes it: a path (str or os.PathLike), a (V, F) pair of arrays, or an
// isopart.Mesh already loaded. Arrays go through the same cleaning as a file (ids in the
// results are then row numbers of V).
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "mesh_io.hpp"

namespace isopart_python {

struct NamedMesh {
  isopart::LoadedMesh loaded;
  std::string name;  // the path, or "(V, F) arrays", for error messages
};

// True when `argument` is a str or os.PathLike.
bool is_path(const pybind11::handle& argument);

// The path's bytes as the file system has them (os.fsencode): a name that is not UTF-8,
// decoded by Python with surrogate escapes, reaches the file it names.
std::string path_bytes(const pybind11::handle& path);

// Converts while holding the GIL; loading a file happens with the GIL released. Throws
// isopart::MeshError (one line naming the mesh) or std::invalid_argument for a wrong type.
NamedMesh mesh_argument(const pybind11::handle& argument);

}  // namespace isopart_python
