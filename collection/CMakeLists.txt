# The on-disk collection format: the manifest (names, labels, ground truth, mirror maps),
# the TOSCA/SCAPE-style folder reader and the integer vertex-map files. The engine stays
# free of JSON; the indexer, the generator and the benchmarks read collections through this.
add_library(isopart_collection STATIC
  collection_manifest.cpp
  collection_reader.cpp
  integer_map_file.cpp
  shard_manifest.cpp
)
target_include_directories(isopart_collection PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_collection
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt isopart_warnings)
target_link_libraries(isopart_cli_libs INTERFACE isopart_collection)
