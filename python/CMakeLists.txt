# The `isopart` Python module (pybind11 and numpy, Debian's python3-pybind11 and
# python3-numpy), written to build/python/; its pytest tests run through CTest.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(isopart_python MODULE NO_EXTRAS isopart_module.cpp mesh_argument.cpp)
set_target_properties(isopart_python PROPERTIES OUTPUT_NAME isopart
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(isopart_python PRIVATE isopart_query isopart_indexer isopart_warnings)

add_test(NAME python_tests
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python_tests PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ISOPART_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data;ISOPART_BINARY=$<TARGET_FILE:isopart>"
  LABELS python)
target_compile_definitions(isopart_python PRIVATE ISOPART_VERSION="${PROJECT_VERSION}")
