# The synthetic creature generator (isopart synth): posed classes with ground truth,
# mirror maps and partial scans, written as a collection.
add_library(isopart_synth STATIC
  deterministic_random.cpp
  creature_catalog.cpp
  creature_field.cpp
  marching_tetrahedra.cpp
  surface_mesh_conversion.cpp
  symmetric_surface.cpp
  mesh_adjacency.cpp
  skinning.cpp
  pose_sampler.cpp
  class_model.cpp
  face_selection.cpp
  partial_cut.cpp
  partial_remesh.cpp
  partial_recipe.cpp
  plane_crop.cpp
  range_scan.cpp
  synth_collection.cpp
  folder_queries.cpp
)
target_include_directories(isopart_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_synth
  PUBLIC isopart_engine isopart_collection CGAL::CGAL
  PRIVATE fmt::fmt TBB::tbb isopart_warnings)
isopart_precompile_headers(isopart_synth <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>
  <fmt/format.h> <algorithm> <cmath> <string> <vector>)
target_link_libraries(isopart_cli_libs INTERFACE isopart_synth)
