# Turning mesh files into stored shape records: discovery, labels, content hashes, and
# the parallel, incremental indexing run.
add_library(isopart_indexer STATIC
  content_hash.cpp
  mesh_discovery.cpp
  shape_naming.cpp
  index_run.cpp
  progress_line.cpp
  sharded_index.cpp
)
target_include_directories(isopart_indexer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_indexer
  PUBLIC isopart_engine isopart_collection isopart_schema
  PRIVATE Threads::Threads fmt::fmt isopart_warnings)
isopart_precompile_headers(isopart_indexer <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>
  <fmt/format.h> <algorithm> <string> <vector>)
target_link_libraries(isopart_cli_libs INTERFACE isopart_indexer)
