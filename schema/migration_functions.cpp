#include "migration_functions.hpp"

#include <sqlite3.h>

#include <span>
#include <string>

#include "blob_codec.hpp"
#include "store_error.hpp"

namespace isopart {
namespace {

void lower_triangle(sqlite3_context* context, int, sqlite3_value** arguments) {
  const auto* data = static_cast<const std::byte*>(sqlite3_value_blob(arguments[0]));
  const auto size = static_cast<std::size_t>(sqlite3_value_bytes(arguments[0]));
  const int n = sqlite3_value_int(arguments[1]);
  try {
    const Bytes triangle =
        float32_matrix_to_lower_triangle(std::span(data, size), n, "geodesic matrix");
    if (triangle.empty())
      sqlite3_result_zeroblob(context, 0);  // a null pointer would make the result NULL
    else
      sqlite3_result_blob64(context, triangle.data(), triangle.size(), SQLITE_TRANSIENT);
  } catch (const StoreError& e) {
    sqlite3_result_error(context, e.what(), -1);
  }
}

}  // namespace

void register_migration_functions(sqlite3* db) {
  const int status = sqlite3_create_function_v2(
      db, "isopart_lower_triangle", 2, SQLITE_UTF8 | SQLITE_DETERMINISTIC | SQLITE_DIRECTONLY,
      nullptr, lower_triangle, nullptr, nullptr, nullptr);
  if (status != SQLITE_OK)
    throw StoreError(std::string("could not register isopart_lower_triangle: ") +
                     sqlite3_errstr(status));
}

}  // namespace isopart
