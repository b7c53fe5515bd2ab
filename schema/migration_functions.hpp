// SQL functions the migrations call (schema/migrations/*.sql), registered on a connection
// before it migrates.
#pragma once

struct sqlite3;

namespace isopart {

// isopart_lower_triangle(matrix BLOB, n INTEGER): the strict lower triangle (version 3
// layout, blob_codec.hpp) of an n x n row-major float32 matrix; an error for a BLOB of
// the wrong size.
void register_migration_functions(sqlite3* db);

}  // namespace isopart
