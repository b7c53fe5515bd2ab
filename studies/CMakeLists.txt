# One-off study programs: each measures one question about the engine on a collection and
# prints a table (not tests, not part of `isopart`). Built only with -DISOPART_STUDIES=ON
# (scripts/build-studies); they share the measures of benchmarks/ (isopart_bench_measures).
set(isopart_study_targets
  synth_accuracy verification_study stage1_study stage1_sampling_study search_benchmark
  ordering_comparison half_turn_study synth_pose_isometry scan_geodesic_study
  pair_signature_study vertex_map_study)

# D_grd of the matcher (sparse, dense, flips) on a synthetic or TOSCA-style collection.
add_executable(synth_accuracy synth_accuracy.cpp)
target_link_libraries(synth_accuracy PRIVATE isopart_bench_measures isopart_warnings fmt::fmt
  CLI11::CLI11 TBB::tbb)

# Does the verification score tell right maps from wrong ones? Per candidate, against
# ground truth.
add_executable(verification_study verification_study.cpp)
target_link_libraries(verification_study PRIVATE isopart_bench_measures isopart_query
  isopart_warnings fmt::fmt CLI11::CLI11 TBB::tbb)

# Stage-1 recall, and the same ranking over a per-shape baseline.
add_executable(stage1_study stage1_study.cpp)
target_link_libraries(stage1_study PRIVATE isopart_bench_measures isopart_query isopart_warnings
  fmt::fmt CLI11::CLI11 TBB::tbb)

# Stage-1 instance and class recall by query-sample choice and N (real collections).
add_executable(stage1_sampling_study stage1_sampling_study.cpp)
target_link_libraries(stage1_sampling_study PRIVATE isopart_bench_measures isopart_query
  isopart_warnings fmt::fmt CLI11::CLI11)

# Bounded vs exhaustive search and ranking, in one run (timings are noisy).
add_executable(search_benchmark search_benchmark.cpp)
target_link_libraries(search_benchmark PRIVATE isopart_engine isopart_query isopart_warnings fmt::fmt)

# METIS against geometric nested dissection for the heat method's factors: nonzeros,
# order, factorisation and solve times side by side.
add_executable(ordering_comparison ordering_comparison.cpp)
target_link_libraries(ordering_comparison PRIVATE isopart_bench_measures isopart_engine
  isopart_warnings fmt::fmt CLI11::CLI11)

# Is the ground truth the most isometric map? The truth against the half turn on the
# synthetic bipeds, at full resolution.
add_executable(half_turn_study half_turn_study.cpp)
target_link_libraries(half_turn_study PRIVATE isopart_engine isopart_collection isopart_warnings
  fmt::fmt CLI11::CLI11 TBB::tbb)

# Geodesic preservation between the generated poses of the synthetic classes.
add_executable(synth_pose_isometry pose_isometry.cpp)
target_link_libraries(synth_pose_isometry PRIVATE isopart_synth isopart_warnings fmt::fmt
  CLI11::CLI11)

# A range scan's geodesics against the complete mesh's, at the true scale: where the
# excess length comes from.
add_executable(scan_geodesic_study scan_geodesic_study.cpp)
target_link_libraries(scan_geodesic_study PRIVATE isopart_engine isopart_bench_measures
  isopart_warnings fmt::fmt CLI11::CLI11)

# Retrieval by a scale-free signature of sample pairs, alone and fused with stage 1.
add_executable(pair_signature_study pair_signature_study.cpp)
target_link_libraries(pair_signature_study PRIVATE isopart_bench_measures isopart_query
  isopart_warnings fmt::fmt CLI11::CLI11)

# The chosen dense map extended to every vertex by each method, against ground truth.
add_executable(vertex_map_study vertex_map_study.cpp)
target_link_libraries(vertex_map_study PRIVATE isopart_bench_measures isopart_warnings fmt::fmt
  CLI11::CLI11)

# `cmake --build build-studies --target isopart_studies` builds them all and nothing else.
add_custom_target(isopart_studies DEPENDS ${isopart_study_targets})
