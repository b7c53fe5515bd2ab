find_package(Catch2 2 REQUIRED)
include(Catch)
# Every tests/test_*.cpp goes into one Catch2 binary; CTest sees each TEST_CASE.
file(GLOB isopart_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(isopart_tests main.cpp ${isopart_test_sources})
target_link_libraries(isopart_tests PRIVATE isopart_cli_libs isopart_warnings Catch2::Catch2
  nlohmann_json::nlohmann_json fmt::fmt CGAL::CGAL SQLite::SQLite3)
target_compile_definitions(isopart_tests PRIVATE
  ISOPART_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ISOPART_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz_regressions"
  ISOPART_BINARY="$<TARGET_FILE:isopart>")
add_dependencies(isopart_tests isopart)
isopart_sanitizer_unoptimized(isopart_tests)
# main.cpp compiles Catch2's runner (CATCH_CONFIG_MAIN before its include): not with the
# precompiled header, which holds Catch2 without it.
isopart_precompile_headers(isopart_tests <catch2/catch.hpp> <nlohmann/json.hpp> <fmt/format.h>
  <Eigen/Core> <Eigen/Geometry> <algorithm> <filesystem> <map> <string> <vector>)
set_source_files_properties(main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
# Test cases tagged [slow] get the label `slow` (`ctest -L slow`; `ctest -LE slow` runs the
# others, labelled `fast`). Every test has a timeout well above the longest of its set seen
# on a loaded 2-core machine (fast: 18 s against 300 s; slow: the small benchmark, 218 s
# against 1200 s), so that a hang fails one test instead of stalling CI.
catch_discover_tests(isopart_tests TEST_SPEC "~[slow]" TEST_LIST isopart_fast_tests
  PROPERTIES LABELS fast TIMEOUT 300)
# The slow tests carry a high COST, so that `ctest -j` starts them first (without timings of
# an earlier run, CTest otherwise starts them after every fast test).
catch_discover_tests(isopart_tests TEST_SPEC "[slow]" TEST_LIST isopart_slow_tests
  PROPERTIES LABELS slow TIMEOUT 1200 COST 1000)
if(TARGET isopart_mpi)
  # The sharding tests run the isopart executable under mpirun.
  target_compile_definitions(isopart_tests PRIVATE ISOPART_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# The HTML view in headless Chromium (tests/browser/check_html_view.py): no console errors,
# non-blank canvases; the screenshot is kept in build/test-artifacts/. Skipped (77) only
# where the browser cannot start.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME html_view_in_browser
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/check_html_view.py
          $<TARGET_FILE:isopart> ${CMAKE_CURRENT_SOURCE_DIR}/data/bunny.off
          ${PROJECT_BINARY_DIR}/test-artifacts)
set_tests_properties(html_view_in_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 90
  LABELS browser)
