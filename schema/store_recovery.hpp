// Recovery of a damaged database: every record that reads back whole and valid is copied,
// row by row through the Store API, into a new database; what could not be read is listed.
// The damaged file is only read, never written.
#pragma once

#include <string>
#include <vector>

#include "stored_shape.hpp"

namespace isopart {

struct LostShape {
  std::string name;
  std::string source_path;  // the file it was indexed from, when that could be read
  std::string reason;       // one line naming the database and the shape
};

struct RecoveryReport {
  int shapes_copied = 0;
  std::vector<LostShape> lost;
  // Stretches of the shape table whose names cannot be read (Store::readable_shapes).
  std::vector<std::string> unreadable;
};

// Copies `source`'s readable shapes (name, label, source path, content hash and
// descriptor; not the indexing log) into `destination`, which must not exist. It is
// written under a temporary name beside it and linked into place when complete, so a
// crash leaves no half-made `destination`. Throws StoreError for an unopenable source or
// an existing destination.
RecoveryReport recover_store(const std::string& source, const std::string& destination);

}  // namespace isopart
