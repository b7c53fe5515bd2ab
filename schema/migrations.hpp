// The schema as numbered migrations (schema/migrations/NNNN_name.sql), embedded into the
// binary at build time; migration k takes a database from version k-1 to version k.
#pragma once

#include <span>
#include <string_view>

namespace isopart {

struct Migration {
  int version = 0;
  std::string_view name;  // file stem, e.g. "0001_initial"
  std::string_view sql;
};

// In version order 1, 2, 3, ... (checked when they are embedded).
std::span<const Migration> schema_migrations();

// The schema version this build writes.
int latest_schema_version();

}  // namespace isopart
