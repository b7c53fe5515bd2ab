// SQL functions the migrations call (schema/migrations/*.sql), registered on a connection
// before it migrates.
#pragma once

struct sqlite3;

namespace isopart {

// isopart_lower_triangle(matrix BLOB, n INTEGER): the strict lower triangle (version 3
// layout, blob_codec.hpp) of an n x n row-major float32 matrix; an error for a BLOB of
// the wrong size.
// isopart_float32(values BLOB): a float64 array (versions 1 to 3) as float32 (version 4),
// each value rounded to the nearest float; an error unless its length is a multiple of 8.
// isopart_pair_signature(positions BLOB, normals BLOB, geodesics BLOB, U INTEGER): the pair
// signature (engine/pair_signature.hpp) of a version-4 sample row, as float32; NULL when
// the row cannot be read.
void register_migration_functions(sqlite3* db);

}  // namespace isopart
