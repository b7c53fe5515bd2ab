# Benchmark code: correspondence evaluation, retrieval measures and SVG plots shared by
# the reports and the measurement programs.
add_library(isopart_bench_measures STATIC
  correspondence_evaluation.cpp
  retrieval_metrics.cpp
  svg_plot.cpp
)
target_include_directories(isopart_bench_measures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_bench_measures
  PUBLIC isopart_engine isopart_collection
  PRIVATE fmt::fmt isopart_warnings)

# D_grd of the matcher (sparse, dense, flips) on a synthetic or TOSCA-style collection.
add_executable(synth_accuracy synth_accuracy.cpp)
target_link_libraries(synth_accuracy PRIVATE isopart_bench_measures isopart_warnings fmt::fmt
  CLI11::CLI11 TBB::tbb)

# isopart bench: index, query and match a labelled collection, write the report folder.
add_library(isopart_bench STATIC bench_presets.cpp bench_run.cpp bench_report.cpp)
target_include_directories(isopart_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_bench
  PUBLIC isopart_synth isopart_bench_measures isopart_indexer isopart_query nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt TBB::tbb isopart_warnings)
target_link_libraries(isopart_cli_libs INTERFACE isopart_bench)

# Bounded vs exhaustive search and ranking, in one run (not a test: timings are noisy).
add_executable(search_benchmark search_benchmark.cpp)
target_link_libraries(search_benchmark PRIVATE isopart_engine isopart_query isopart_warnings fmt::fmt)

# Micro-benchmarks of the hot paths (search, assignment, geodesics), fast against brute
# force in one run: scripts/microbench.
add_executable(micro_benchmarks micro_benchmarks.cpp)
target_link_libraries(micro_benchmarks PRIVATE isopart_synth isopart_engine isopart_warnings
  fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json)

# Does the verification score tell right maps from wrong ones? Per candidate, against
# ground truth (a measurement program).
add_executable(verification_study verification_study.cpp)
target_link_libraries(verification_study PRIVATE isopart_bench_measures isopart_query
  isopart_warnings fmt::fmt CLI11::CLI11 TBB::tbb)

add_executable(stage1_study stage1_study.cpp)
target_link_libraries(stage1_study PRIVATE isopart_bench_measures isopart_query isopart_warnings
  fmt::fmt CLI11::CLI11 TBB::tbb)
add_executable(stage1_sampling_study stage1_sampling_study.cpp)
target_link_libraries(stage1_sampling_study PRIVATE isopart_bench_measures isopart_query
  isopart_warnings fmt::fmt CLI11::CLI11)

# A large collection fast to index, for the sharded scaling runs (scripts/shard-scaling).
add_executable(shard_collection shard_collection.cpp)
target_link_libraries(shard_collection PRIVATE isopart_engine isopart_warnings fmt::fmt CLI11::CLI11)

# METIS against geometric nested dissection for the heat method's factors: nonzeros,
# order, factorisation and solve times side by side (a measurement program).
add_executable(ordering_comparison ordering_comparison.cpp)
target_link_libraries(ordering_comparison PRIVATE isopart_engine isopart_warnings fmt::fmt
  CLI11::CLI11)

# Is the ground truth the most isometric map? The truth against the half turn on the
# synthetic bipeds, at full resolution (a measurement program).
add_executable(half_turn_study half_turn_study.cpp)
target_link_libraries(half_turn_study PRIVATE isopart_engine isopart_collection isopart_warnings
  fmt::fmt CLI11::CLI11 TBB::tbb)
