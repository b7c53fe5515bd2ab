// The latest schema version, from the embedded migrations.
#include "migrations.hpp"

namespace isopart {

int latest_schema_version() {
  return schema_migrations().back().version;
}

}  // namespace isopart
