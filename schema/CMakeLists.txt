# The SQLite schema (numbered migrations, embedded into the binary at build time) and
# the store, the only code that speaks SQL.
file(GLOB isopart_schema_migrations CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/migrations/*.sql)
set(isopart_embedded_migrations ${CMAKE_CURRENT_BINARY_DIR}/embedded_migrations.cpp)
add_custom_command(
  OUTPUT ${isopart_embedded_migrations}
  COMMAND ${CMAKE_COMMAND} -DMIGRATIONS_DIR=${CMAKE_CURRENT_SOURCE_DIR}/migrations
          -DOUTPUT=${isopart_embedded_migrations} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_migrations.cmake
  DEPENDS ${isopart_schema_migrations} ${CMAKE_CURRENT_SOURCE_DIR}/embed_migrations.cmake
  COMMENT "Embedding schema migrations"
  VERBATIM)

add_library(isopart_schema STATIC
  blob_codec.cpp
  migration_functions.cpp
  migrations.cpp
  sqlite_connection.cpp
  store.cpp
  store_recovery.cpp
  ${isopart_embedded_migrations}
)
target_include_directories(isopart_schema PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isopart_schema PUBLIC isopart_engine PRIVATE SQLite::SQLite3 fmt::fmt
  isopart_warnings)
isopart_precompile_headers(isopart_schema <Eigen/Core> <Eigen/Geometry> <fmt/format.h> <algorithm>
  <string> <vector>)
set_source_files_properties(${isopart_embedded_migrations} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)  # text only
target_link_libraries(isopart_cli_libs INTERFACE isopart_schema)
