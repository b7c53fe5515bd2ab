# Synthetic shape collections with ground truth (isopart synth), the TOSCA/SCAPE-style
# collection reader, and the programs that measure the engine on such collections.
add_library(isopart_benchmarks STATIC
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
  integer_map_file.cpp
  collection_reader.cpp
  synth_collection.cpp
  correspondence_evaluation.cpp
  retrieval_metrics.cpp
  svg_plot.cpp
)
target_include_directories(isopart_benchmarks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_benchmarks
  PUBLIC isopart_engine CGAL::CGAL nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt TBB::tbb isopart_warnings)

# Measurement programs, not tests: geodesic preservation between poses, and D_grd of the
# matcher (sparse, dense, flips) on a synthetic or TOSCA-style collection.
add_executable(synth_pose_isometry pose_isometry.cpp)
target_link_libraries(synth_pose_isometry PRIVATE isopart_benchmarks isopart_warnings fmt::fmt
  CLI11::CLI11)
add_executable(synth_accuracy synth_accuracy.cpp)
target_link_libraries(synth_accuracy PRIVATE isopart_benchmarks isopart_warnings fmt::fmt
  CLI11::CLI11 TBB::tbb)

target_link_libraries(isopart_cli_libs INTERFACE isopart_benchmarks)

# isopart bench: index, query and match a labelled collection, write the report folder.
add_library(isopart_bench STATIC bench_presets.cpp bench_run.cpp bench_report.cpp)
target_include_directories(isopart_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_bench
  PUBLIC isopart_benchmarks isopart_indexer isopart_query nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt TBB::tbb isopart_warnings)
target_link_libraries(isopart_cli_libs INTERFACE isopart_bench)

# Bounded vs exhaustive search and ranking, in one run (not a test: timings are noisy).
add_executable(search_benchmark search_benchmark.cpp)
target_link_libraries(search_benchmark PRIVATE isopart_engine isopart_query isopart_warnings fmt::fmt)

# Micro-benchmarks of the hot paths (search, assignment, geodesics), fast against brute
# force in one run: scripts/microbench.
add_executable(micro_benchmarks micro_benchmarks.cpp)
target_link_libraries(micro_benchmarks PRIVATE isopart_benchmarks isopart_engine isopart_warnings
  fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json)
