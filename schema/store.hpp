// The shape store: one SQLite database, migrated on open, the only code that speaks SQL.
// Every write is one transaction; WAL journal, prepared statements.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "migrations.hpp"
#include "store_error.hpp"
#include "stored_shape.hpp"

namespace isopart {

struct StoreOptions {
  // Only isopart's own databases are ever opened; a new one is created only where no file
  // exists (never over an empty or foreign file).
  bool create_if_missing = true;
  // Never writes, nor creates, nor migrates (info, list, query); works on a read-only file
  // in a read-only folder.
  bool read_only = false;
  // Read-only, and a file cut short is opened all the same (SQLite refuses it otherwise),
  // to be read as far as it goes: for check and recovery.
  bool salvage = false;
  // Migrate up to this version (tests build older databases with it); 0 = latest.
  int schema_version = 0;
};

class Store {
 public:
  // Opens (creating if asked) and migrates. Throws StoreError for a missing file, a file
  // that is not an isopart database, or a schema newer than this build.
  static Store open(const std::string& path, const StoreOptions& options = {});

  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;
  ~Store();

  const std::string& path() const;
  int schema_version() const;

  // Inserts or replaces (by name) each shape; all in one transaction. Validates every
  // descriptor first (array sizes agree with U); nothing is written if one is invalid.
  void put(const StoredShape& shape);
  void put_batch(std::span<const StoredShape> shapes,
                 std::span<const ShapeMetadataUpdate> updates = {});

  std::optional<StoredShape> get(std::string_view name);
  // get() and the record validated (sizes, finite values, ids in range, its extremity
  // block readable); throws StoreError "DB: shape 'NAME': damaged record: ..." otherwise,
  // also when SQLite cannot read its pages.
  std::optional<StoredShape> get_valid(std::string_view name);
  // Full records in name order, one at a time.
  void for_each_shape(const std::function<void(const StoredShape&)>& visit);

  // The top-left n x n block of the shape's geodesic matrix (n = min(n, U)), read from
  // the extremity column when n <= the stored block, else from the full matrix.
  std::optional<ExtremityBlock> extremities(std::string_view name, int n);
  // The same for every shape, in name order: the ranking scan. Damaged records (values
  // that cannot be distances, sizes that disagree) are skipped, never visited.
  void scan_extremities(int n, const std::function<void(const ExtremityBlock&)>& visit);
  // One message (database, shape, problem) per record skipped by scans so far.
  const std::vector<std::string>& damaged_records_skipped() const;

  std::vector<ShapeSummary> list();
  // Every shape's name and file that can be read, going on past pages SQLite cannot read
  // (which list() and scans stop at), with a line for each unreadable stretch.
  ReadableShapes readable_shapes();
  std::vector<ShapeFingerprint> fingerprints();
  int shape_count();

  // Removes the named shapes in one transaction; returns the names that were not found.
  // Throws StoreError naming the shape, nothing removed, when SQLite cannot delete it (its
  // pages damaged).
  std::vector<std::string> remove(std::span<const std::string> names);

  void record_run(const IndexRunRecord& run);
  // The descriptor parameter sets in use, most shapes first.
  std::vector<ParameterSetCount> parameter_sets();
  StoreStats stats();
  // "ok", or SQLite's findings one per line.
  std::string integrity_check();
  // SQLite's integrity check (its findings counted, summed up in one line), then every
  // shape whose name can be read, read and validated (get_valid), each failure caught:
  // one line per problem naming the database and the shape. No problems = sound.
  StoreCheckReport check_report();
  std::vector<std::string> check() { return check_report().problems; }

 private:
  struct Impl;
  explicit Store(std::unique_ptr<Impl> impl);
  static void create_database(const std::string& path, int target_version);
  std::unique_ptr<Impl> impl_;
};

}  // namespace isopart
