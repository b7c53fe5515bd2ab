# The HTML view of results (`--html` on query and match): display meshes, correspondence
# colours, and the self-contained page with three.js (Debian's libjs-three) embedded at
# build time. The engine knows nothing of it.
find_file(ISOPART_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH)
find_file(ISOPART_ORBIT_CONTROLS_JS OrbitControls.js
  PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH)
if(NOT ISOPART_THREE_JS OR NOT ISOPART_ORBIT_CONTROLS_JS)
  message(FATAL_ERROR "three.js not found: install Debian's libjs-three (scripts/install-deps)")
endif()

set(isopart_view_assets)
foreach(asset IN ITEMS "three_js|${ISOPART_THREE_JS}"
                       "orbit_controls_js|${ISOPART_ORBIT_CONTROLS_JS}"
                       "viewer_js|${CMAKE_CURRENT_SOURCE_DIR}/viewer.js"
                       "viewer_css|${CMAKE_CURRENT_SOURCE_DIR}/viewer.css")
  string(REPLACE "|" ";" parts "${asset}")
  list(GET parts 0 symbol)
  list(GET parts 1 input)
  set(output ${CMAKE_CURRENT_BINARY_DIR}/asset_${symbol}.cpp)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${output} -DSYMBOL=${symbol}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
    DEPENDS ${input} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
    COMMENT "Embedding ${symbol}"
    VERBATIM)
  list(APPEND isopart_view_assets ${output})
endforeach()

add_library(isopart_view STATIC
  display_mesh.cpp
  correspondence_colors.cpp
  html_page.cpp
  hit_page.cpp
  markdown_page.cpp
  html_text.cpp
  json_text.cpp
  ${isopart_view_assets}
)
target_include_directories(isopart_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_view PUBLIC isopart_engine nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL isopart_warnings)
isopart_sanitizer_unoptimized(isopart_view)
isopart_precompile_headers(isopart_view <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>
  <algorithm> <string> <vector>)
set_source_files_properties(${isopart_view_assets} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)  # text only
target_link_libraries(isopart_cli_libs INTERFACE isopart_view)
