// A scan made ready for a query, the one way in for every front end (`isopart query`, a
// sharded query's rank 0, the Python module, the benchmarks): its cleaned mesh, described
// with the parameters the store's shapes were indexed with, and checked to have the M
// samples stage 1 matches into every stored shape.
#pragma once

#include <string>

#include "mesh_io.hpp"
#include "shape_descriptor.hpp"

namespace isopart {

struct PreparedScan {
  std::string name;       // what error messages call the scan: its path, or "(V, F) arrays"
  LoadedMesh scan;        // the cleaned mesh
  ShapeDescriptor shape;  // its samples and geodesics, as the store's shapes have them
  double seconds = 0;     // loading (of a file) and describing
};

// Describes `scan` with `descriptor` (the store's indexing_params, or a sharded
// collection's). Throws std::invalid_argument naming the scan when the geodesics refuse it
// or when it yields fewer than M = source_samples samples.
PreparedScan prepare_scan(LoadedMesh scan, std::string name, const DescriptorParams& descriptor,
                          int source_samples);

// The same for a mesh file (load_mesh's MeshError names it); the path is the scan's name.
PreparedScan prepare_scan(const std::string& path, const DescriptorParams& descriptor,
                          int source_samples);

}  // namespace isopart
