add_library(isopart_engine STATIC
  allocator_policy.cpp
  mesh.cpp
  mesh_io.cpp
  input_changes.cpp
  outward_orientation.cpp
  bisected_cholesky.cpp
  polygon_soup.cpp
  geodesics.cpp
  farthest_point_sampling.cpp
  shape_descriptor.cpp
  surface_points.cpp
  rigid_fit.cpp
  decimation.cpp
  distortion.cpp
  combinatorial_search.cpp
  assignment.cpp
  dense_matching.cpp
  verification.cpp
  scan_boundary.cpp
  boundary_notches.cpp
  noise_lengthening.cpp
  map_refinement.cpp
  match.cpp
  pair_matching.cpp
  evaluation.cpp
  edge_distances.cpp
  vertex_map.cpp
  primitive_meshes.cpp
  orientation.cpp
  mirror_symmetry.cpp
  landmark_mirror.cpp
  area_balance.cpp
  chord_balance.cpp
  pair_signature.cpp
  worker_threads.cpp
  text_escape.cpp
  whole_file.cpp
)
target_include_directories(isopart_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_engine
  PUBLIC Eigen3::Eigen
  PRIVATE CGAL::CGAL TBB::tbb METIS::metis meshoptimizer::meshoptimizer isopart_warnings)
isopart_precompile_headers(isopart_engine <Eigen/Core> <Eigen/Geometry> <algorithm> <cmath>
  <string> <vector>)
target_link_libraries(isopart_cli_libs INTERFACE isopart_engine)
