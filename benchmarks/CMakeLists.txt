# Benchmark code: correspondence evaluation, retrieval measures and SVG plots shared by
# the reports and the study programs (studies/).
add_library(isopart_bench_measures STATIC
  confidence_calibration.cpp
  correspondence_evaluation.cpp
  retrieval_metrics.cpp
  svg_plot.cpp
)
target_include_directories(isopart_bench_measures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_bench_measures
  PUBLIC isopart_engine isopart_collection
  PRIVATE fmt::fmt isopart_warnings)

# isopart bench: index, query and match a labelled collection, write the report folder.
add_library(isopart_bench STATIC bench_presets.cpp bench_run.cpp bench_report.cpp)
target_include_directories(isopart_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_bench
  PUBLIC isopart_synth isopart_bench_measures isopart_indexer isopart_query nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt TBB::tbb isopart_warnings)
target_link_libraries(isopart_cli_libs INTERFACE isopart_bench)
isopart_sanitizer_unoptimized(isopart_bench)

# Micro-benchmarks of the hot paths (search, assignment, geodesics), fast against brute
# force in one run: scripts/microbench.
add_executable(micro_benchmarks micro_benchmarks.cpp)
target_link_libraries(micro_benchmarks PRIVATE isopart_synth isopart_engine isopart_warnings
  fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json)

# A large collection fast to index, for the sharded scaling runs (scripts/shard-scaling).
add_executable(shard_collection shard_collection.cpp)
target_link_libraries(shard_collection PRIVATE isopart_engine isopart_warnings fmt::fmt CLI11::CLI11)
