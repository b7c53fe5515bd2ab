cmake_minimum_required(VERSION 3.25)
project(isopart VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(CGAL REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
# meshoptimizer (Debian's libmeshoptimizer-dev): decimating meshes finer than the
# descriptor needs (engine/decimation.cpp).
find_package(meshoptimizer REQUIRED)
# METIS 5 (Debian's libmetis-dev ships no CMake package): the vertex separator (and, for
# compact halves, the nested dissection) that orders the heat method's sparse
# factorisations (engine/bisected_cholesky.cpp).
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
add_library(METIS::metis UNKNOWN IMPORTED)
set_target_properties(METIS::metis PROPERTIES IMPORTED_LOCATION "${METIS_LIBRARY}"
                                              INTERFACE_INCLUDE_DIRECTORIES "${METIS_INCLUDE_DIR}")

# Warnings as the brief asks: zero with -Wall -Wextra (third-party headers are SYSTEM).
option(ISOPART_WERROR "Treat warnings in isopart's own code as errors" OFF)
add_library(isopart_warnings INTERFACE)
target_compile_options(isopart_warnings INTERFACE -Wall -Wextra)
if(ISOPART_WERROR)
  target_compile_options(isopart_warnings INTERFACE -Werror)
endif()

# Precompiled headers: a target that calls isopart_precompile_headers parses the heavy
# third-party headers (Catch2, Eigen, nlohmann-json, fmt, CLI11) once instead of once per
# translation unit. Off by default under a compiler launcher such as ccache, which cannot
# cache translation units compiled against a precompiled header.
if(CMAKE_CXX_COMPILER_LAUNCHER)
  option(ISOPART_PCH "Precompile the heavy third-party headers of the larger targets" OFF)
else()
  option(ISOPART_PCH "Precompile the heavy third-party headers of the larger targets" ON)
endif()
function(isopart_precompile_headers target)
  if(ISOPART_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# AddressSanitizer + UndefinedBehaviorSanitizer for everything built here (scripts/test-sanitize).
option(ISOPART_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(ISOPART_SANITIZE)
  # Without the 'bool' check: CGAL 5.5's Eigen_sparse_matrix::swap loads a bool member the
  # heat method's matrices never set (CGAL's code; suppression files do not reach it).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=bool
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# In the sanitizer build, code that computes little (the tests, the CLI, the pages and the
# reports) compiles at -O0, in about half the time of -O1; the engine and the libraries the
# tests exercise keep the build type's -O1 (docs/experiments/2026-12-25-ci-time.md).
function(isopart_sanitizer_unoptimized target)
  if(ISOPART_SANITIZE)
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()

# The one-off study programs (studies/), each answering one question about the engine; not
# built by default (scripts/build-studies builds them, as CI does).
option(ISOPART_STUDIES "Build the study programs in studies/" OFF)

# libFuzzer targets for the mesh readers (fuzz/; needs clang, see scripts/fuzz).
option(ISOPART_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

# MPI (Open MPI: libopenmpi-dev) for sharded indexing and queries across ranks (mpi/); on
# when found. Without it, sharded collections are indexed and queried by one process.
option(ISOPART_MPI "Build the MPI communicator for sharded collections when MPI is found" ON)
if(ISOPART_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, not the deprecated C++ bindings
  find_package(MPI COMPONENTS CXX)
endif()

# The Python module (python/) links the static libraries into a shared object: they are
# position independent, without semantic interposition so that code generation stays that
# of the executable's (Debian builds PIE). Not with the sanitizers or the fuzzers.
option(ISOPART_PYTHON "Build the Python module in python/" ON)
if(ISOPART_SANITIZE OR ISOPART_FUZZ)
  set(ISOPART_PYTHON OFF)
endif()
if(ISOPART_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, which has Debian's numpy and pybind11
  endif()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

# Every library folder adds its target to this one; the CLI and the tests link it.
add_library(isopart_cli_libs INTERFACE)

add_subdirectory(engine)
add_subdirectory(collection)
add_subdirectory(schema)
add_subdirectory(indexer)
add_subdirectory(query)
add_subdirectory(synth)
if(ISOPART_MPI AND MPI_CXX_FOUND)
  add_subdirectory(mpi)
endif()
add_subdirectory(benchmarks)
if(ISOPART_STUDIES)
  add_subdirectory(studies)
endif()
add_subdirectory(view)
add_subdirectory(cli)

if(ISOPART_FUZZ)
  add_subdirectory(fuzz)
endif()

enable_testing()
add_subdirectory(tests)
if(ISOPART_PYTHON)
  add_subdirectory(python)
endif()
