# One libFuzzer executable per reader: fuzz_off, fuzz_obj, fuzz_ply, fuzz_stl, and
# fuzz_shards for shards.json. The mesh reader, cleaning and geodesic sources are compiled
# once with coverage instrumentation, AddressSanitizer and UndefinedBehaviorSanitizer, and
# linked into each mesh target.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ISOPART_FUZZ needs clang (CXX=clang++)")
endif()
# No 'bool' check: see ISOPART_SANITIZE in the top CMakeLists.txt (CGAL's own finding).
set(isopart_fuzz_flags -fsanitize=address,undefined -fno-sanitize=bool
    -fno-sanitize-recover=undefined -g -O1)
add_library(isopart_fuzzed OBJECT
  ${PROJECT_SOURCE_DIR}/engine/polygon_soup.cpp
  ${PROJECT_SOURCE_DIR}/engine/mesh_io.cpp
  ${PROJECT_SOURCE_DIR}/engine/outward_orientation.cpp
  ${PROJECT_SOURCE_DIR}/engine/mesh.cpp
  ${PROJECT_SOURCE_DIR}/engine/geodesics.cpp
  ${PROJECT_SOURCE_DIR}/engine/bisected_cholesky.cpp
  ${PROJECT_SOURCE_DIR}/engine/whole_file.cpp)
target_include_directories(isopart_fuzzed PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_compile_options(isopart_fuzzed PRIVATE -fsanitize=fuzzer-no-link ${isopart_fuzz_flags})
target_link_libraries(isopart_fuzzed PUBLIC Eigen3::Eigen CGAL::CGAL TBB::tbb METIS::metis PRIVATE isopart_warnings)
foreach(format off obj ply stl)
  add_executable(fuzz_${format} fuzz_mesh_reader.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE ISOPART_FUZZ_FORMAT=${format})
  target_compile_options(fuzz_${format} PRIVATE -fsanitize=fuzzer ${isopart_fuzz_flags})
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${format} PRIVATE isopart_fuzzed isopart_warnings)
endforeach()
# The shards.json parser, with the JSON library it reads through.
add_executable(fuzz_shards fuzz_shard_manifest.cpp
  ${PROJECT_SOURCE_DIR}/collection/shard_manifest.cpp)
target_include_directories(fuzz_shards PRIVATE ${PROJECT_SOURCE_DIR}/collection)
target_compile_options(fuzz_shards PRIVATE -fsanitize=fuzzer ${isopart_fuzz_flags})
target_link_options(fuzz_shards PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_shards PRIVATE nlohmann_json::nlohmann_json fmt::fmt isopart_warnings)
