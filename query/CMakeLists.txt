add_library(isopart_query STATIC
  ranking.cpp
  signature_ranking.cpp
  scan_preparation.cpp
  stage2_scoring.cpp
  query_run.cpp
  hit_order.cpp
  hit_confidence.cpp
  correspondence_export.cpp
  rank_group.cpp
  sharded_wire.cpp
  sharded_query.cpp
  parameter_sets.cpp
  shard_checks.cpp
)
target_include_directories(isopart_query PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_query PUBLIC isopart_engine isopart_schema isopart_indexer Threads::Threads
  PRIVATE isopart_warnings fmt::fmt TBB::tbb)
isopart_precompile_headers(isopart_query <Eigen/Core> <Eigen/Geometry> <fmt/format.h> <algorithm>
  <cmath> <string> <vector>)
target_link_libraries(isopart_cli_libs INTERFACE isopart_query)
