// Schema versions: the embedded migrations are numbered 1..n, an older database is
// migrated on open with its data kept, a newer one is refused (by the store and the CLI).
#include <sqlite3.h>

#include <catch2/catch.hpp>

#include "shape_descriptor.hpp"
#include "store.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using isopart_test::TempDir;

namespace {

// Writes a schema version the way another program would: raw SQLite.
void set_user_version(const std::string& path, int version) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
  const std::string sql = "PRAGMA user_version = " + std::to_string(version);
  REQUIRE(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK);
  sqlite3_close(db);
}

StoredShape small_shape(const std::string& name) {
  StoredShape shape;
  shape.name = name;
  shape.label = "ball";
  shape.source_path = "/data/" + name + ".off";
  shape.content_hash = "fnv1a64:00000000000000aa";
  shape.descriptor = describe_shape(isopart::icosphere(1), DescriptorParams{});
  return shape;
}

}  // namespace

TEST_CASE("store: migrations are numbered 1..n and there is more than one", "[store][migration]") {
  const auto migrations = schema_migrations();
  REQUIRE(migrations.size() >= 2);
  for (std::size_t i = 0; i < migrations.size(); ++i) {
    CHECK(migrations[i].version == static_cast<int>(i) + 1);
    CHECK_FALSE(migrations[i].sql.empty());
  }
  CHECK(latest_schema_version() == static_cast<int>(migrations.size()));
}

TEST_CASE("store: a version-1 database is migrated to the latest, data kept",
          "[store][migration]") {
  TempDir dir;
  const std::string path = dir / "old.db";
  const StoredShape shape = small_shape("ball");
  {
    StoreOptions version_1;
    version_1.schema_version = 1;
    Store old = Store::open(path, version_1);
    REQUIRE(old.schema_version() == 1);
    old.put(shape);
    CHECK_FALSE(old.stats().last_run);  // no run log before version 2
  }
  Store store = Store::open(path);
  CHECK(store.schema_version() == latest_schema_version());
  const std::optional<StoredShape> read = store.get("ball");
  REQUIRE(read);
  CHECK(read->label == "ball");
  CHECK(read->descriptor.samples.vertices == shape.descriptor.samples.vertices);
  CHECK(read->descriptor.samples.geodesics ==
        shape.descriptor.samples.geodesics.cast<float>().cast<double>());
  // What version 2 added works.
  IndexRunRecord run;
  run.indexed = 1;
  run.threads = 2;
  store.record_run(run);
  const StoreStats stats = store.stats();
  REQUIRE(stats.last_run);
  CHECK(stats.last_run->indexed == 1);
  CHECK(stats.last_run->threads == 2);
  CHECK(store.integrity_check() == "ok");
  // Reopening does not migrate again.
  Store again = Store::open(path);
  CHECK(again.schema_version() == latest_schema_version());
  CHECK(again.shape_count() == 1);
}

TEST_CASE("store: a database from a newer isopart is refused", "[store][migration]") {
  TempDir dir;
  const std::string path = dir / "new.db";
  Store::open(path).put(small_shape("ball"));
  const int newer = latest_schema_version() + 1;
  set_user_version(path, newer);

  CHECK_THROWS_WITH(Store::open(path), Catch::Contains("is newer than this isopart supports"));
  // Refusing did not touch it: still the newer version.
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
  sqlite3_stmt* statement = nullptr;
  REQUIRE(sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &statement, nullptr) == SQLITE_OK);
  REQUIRE(sqlite3_step(statement) == SQLITE_ROW);
  CHECK(sqlite3_column_int(statement, 0) == newer);
  sqlite3_finalize(statement);
  sqlite3_close(db);

  const isopart_test::ProcessResult info = isopart_test::run_isopart({"info", path});
  CHECK(info.exit_code == 1);
  CHECK_THAT(info.err, Catch::Contains("newer than this isopart supports"));
  const isopart_test::ProcessResult index =
      isopart_test::run_isopart({"index", path, dir / "nothing.off"});
  CHECK(index.exit_code == 1);
  CHECK_THAT(index.err, Catch::Contains("newer than this isopart supports"));
}
