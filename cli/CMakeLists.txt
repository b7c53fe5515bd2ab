# One executable; each subcommand lives in its own *_command.cpp.
file(GLOB isopart_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(isopart ${isopart_cli_sources})
target_link_libraries(isopart PRIVATE isopart_cli_libs isopart_warnings CLI11::CLI11
  nlohmann_json::nlohmann_json fmt::fmt)
set_target_properties(isopart PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
isopart_sanitizer_unoptimized(isopart)
target_compile_definitions(isopart PRIVATE ISOPART_VERSION="${PROJECT_VERSION}")
isopart_precompile_headers(isopart <CLI/CLI.hpp> <nlohmann/json.hpp> <fmt/format.h> <Eigen/Core>
  <Eigen/Geometry> <algorithm> <filesystem> <string> <vector>)
