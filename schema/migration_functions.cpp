#include "migration_functions.hpp"

#include <sqlite3.h>

#include <span>
#include <string>

#include "blob_codec.hpp"
#include "pair_signature.hpp"
#include "store_error.hpp"

namespace isopart {
namespace {

std::span<const std::byte> blob_argument(sqlite3_value* argument) {
  const auto* data = static_cast<const std::byte*>(sqlite3_value_blob(argument));
  return {data, static_cast<std::size_t>(sqlite3_value_bytes(argument))};
}

// Sets the function's result to `convert()`, or to its StoreError.
template <typename Convert>
void blob_result(sqlite3_context* context, const Convert& convert) {
  try {
    const Bytes result = convert();
    if (result.empty())
      sqlite3_result_zeroblob(context, 0);  // a null pointer would make the result NULL
    else
      sqlite3_result_blob64(context, result.data(), result.size(), SQLITE_TRANSIENT);
  } catch (const StoreError& e) {
    sqlite3_result_error(context, e.what(), -1);
  }
}

void lower_triangle(sqlite3_context* context, int, sqlite3_value** arguments) {
  blob_result(context, [&] {
    return float32_matrix_to_lower_triangle(blob_argument(arguments[0]),
                                            sqlite3_value_int(arguments[1]), "geodesic matrix");
  });
}

void float32_values(sqlite3_context* context, int, sqlite3_value** arguments) {
  blob_result(context, [&] { return float64_to_float32(blob_argument(arguments[0]), "samples"); });
}

// A version-4 sample row's pair signature as float32; NULL for a row that cannot be read
// (the shape is then never picked by its signature, and `isopart check` reports the row).
void pair_signature_of_samples(sqlite3_context* context, int, sqlite3_value** arguments) {
  const int u = sqlite3_value_int(arguments[3]);
  try {
    if (u < 2) throw StoreError("fewer than two samples");
    const std::size_t count = static_cast<std::size_t>(u);
    const std::vector<Eigen::Vector3d> positions =
        decode_float32_vectors3(blob_argument(arguments[0]), count, "positions");
    const std::vector<Eigen::Vector3d> normals =
        decode_float32_vectors3(blob_argument(arguments[1]), count, "normals");
    const Eigen::MatrixXd geodesics =
        decode_float32_lower_triangle(blob_argument(arguments[2]), u, u, "geodesics");
    const std::vector<float> signature = pair_signature(positions, normals, geodesics);
    const Bytes bytes = encode_float32(std::vector<double>(signature.begin(), signature.end()));
    sqlite3_result_blob64(context, bytes.data(), bytes.size(), SQLITE_TRANSIENT);
  } catch (const StoreError&) {
    sqlite3_result_null(context);
  }
}

// Registers `function` under `name`, deterministic and callable only from SQL text.
void register_function(sqlite3* db, const char* name, int arguments,
                       void (*function)(sqlite3_context*, int, sqlite3_value**)) {
  const int status = sqlite3_create_function_v2(
      db, name, arguments, SQLITE_UTF8 | SQLITE_DETERMINISTIC | SQLITE_DIRECTONLY, nullptr,
      function, nullptr, nullptr, nullptr);
  if (status != SQLITE_OK)
    throw StoreError(std::string("could not register ") + name + ": " + sqlite3_errstr(status));
}

}  // namespace

void register_migration_functions(sqlite3* db) {
  register_function(db, "isopart_lower_triangle", 2, lower_triangle);
  register_function(db, "isopart_float32", 1, float32_values);
  register_function(db, "isopart_pair_signature", 4, pair_signature_of_samples);
}

}  // namespace isopart
