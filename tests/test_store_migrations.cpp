// Schema versions: the embedded migrations are numbered 1..n, an older database is
// migrated on open with its data kept, a newer one is refused (by the store and the CLI).
#include <sqlite3.h>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "pair_signature.hpp"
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

namespace {

// One text value from raw SQLite.
std::string query_text(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
  sqlite3_stmt* statement = nullptr;
  REQUIRE(sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK);
  REQUIRE(sqlite3_step(statement) == SQLITE_ROW);
  const std::string value = reinterpret_cast<const char*>(sqlite3_column_text(statement, 0));
  sqlite3_finalize(statement);
  sqlite3_close(db);
  return value;
}

// One integer from raw SQLite.
std::int64_t query_integer(const std::string& path, const std::string& sql) {
  return std::stoll(query_text(path, sql));
}

}  // namespace

TEST_CASE("store: a version-2 database with full matrices is converted to triangles",
          "[store][migration]") {
  TempDir dir;
  const std::string path = dir / "v2.db";
  StoredShape ball = small_shape("ball");
  StoredShape renumbered = small_shape("renumbered");
  renumbered.descriptor = describe_shape(isopart::icosphere(2), DescriptorParams{});
  for (int& id : renumbered.descriptor.sample_file_vertex_ids) id += 7;  // not the identity
  const int u_ball = ball.descriptor.samples.size();
  const int u_renumbered = renumbered.descriptor.samples.size();
  REQUIRE(u_renumbered > stored_extremity_count);
  {
    StoreOptions version_2;
    version_2.schema_version = 2;
    Store old = Store::open(path, version_2);
    old.put_batch(std::vector<StoredShape>{ball, renumbered});
  }
  // The old layout, as written: full U x U and E x E matrices.
  const std::string geodesic_bytes =
      "SELECT length(geodesics) FROM shape_samples JOIN shapes USING (shape_id) WHERE name = ";
  CHECK(query_integer(path, geodesic_bytes + "'renumbered'") == 4 * u_renumbered * u_renumbered);

  Store store = Store::open(path);
  REQUIRE(store.schema_version() == latest_schema_version());
  CHECK(query_integer(path, geodesic_bytes + "'renumbered'") ==
        2 * u_renumbered * (u_renumbered - 1));
  CHECK(query_integer(path, geodesic_bytes + "'ball'") == 2 * u_ball * (u_ball - 1));
  CHECK(query_integer(path,
                      "SELECT length(extremity_geodesics) FROM shapes WHERE name = "
                      "'renumbered'") == 2 * stored_extremity_count * (stored_extremity_count - 1));
  CHECK(query_integer(path,
                      "SELECT length(file_vertex_ids) FROM shape_samples JOIN shapes USING "
                      "(shape_id) WHERE name = 'ball'") == 0);
  CHECK(query_integer(path,
                      "SELECT length(file_vertex_ids) FROM shape_samples JOIN shapes USING "
                      "(shape_id) WHERE name = 'renumbered'") == 4 * u_renumbered);

  for (const StoredShape* original : {&ball, &renumbered}) {
    const std::optional<StoredShape> read = store.get(original->name);
    REQUIRE(read);
    const ShapeDescriptor& d = original->descriptor;
    CHECK(read->descriptor.samples.vertices == d.samples.vertices);
    CHECK(read->descriptor.sample_file_vertex_ids == d.sample_file_vertex_ids);
    CHECK(read->descriptor.samples.insertion_radii ==
          isopart_test::at_store_precision(d).samples.insertion_radii);
    const Eigen::MatrixXd rounded = d.samples.geodesics.cast<float>().cast<double>();
    CHECK(read->descriptor.samples.geodesics == rounded);
    const int u = d.samples.size();
    for (int n : {4, stored_extremity_count, u}) {  // extremity block and full-matrix paths
      const std::optional<ExtremityBlock> block = store.extremities(original->name, n);
      REQUIRE(block);
      const int b = std::min(n, u);
      CHECK(block->geodesics == rounded.topLeftCorner(b, b));
    }
  }
  CHECK(store.integrity_check() == "ok");
  // The rebuilt tables keep the cascade and the label index.
  CHECK(query_integer(path, "SELECT count(*) FROM sqlite_schema WHERE name = 'shapes_by_label'") ==
        1);
  CHECK(store.remove(std::vector<std::string>{"ball"}).empty());
  CHECK(query_integer(path, "SELECT count(*) FROM shape_samples") == 1);
  // New shapes are written in the new layout next to the converted ones.
  store.put(small_shape("fresh"));
  CHECK(query_integer(path, geodesic_bytes + "'fresh'") == 2 * u_ball * (u_ball - 1));
  CHECK(store.get("fresh")->descriptor.samples.geodesics ==
        ball.descriptor.samples.geodesics.cast<float>().cast<double>());
}

TEST_CASE("store: a version-3 database with float64 samples is converted to float32",
          "[store][migration]") {
  TempDir dir;
  const std::string path = dir / "v3.db";
  StoredShape ball = small_shape("ball");
  StoredShape larger = small_shape("larger");
  larger.descriptor = describe_shape(isopart::icosphere(2), DescriptorParams{});
  for (int& id : larger.descriptor.sample_file_vertex_ids) id += 7;
  {
    StoreOptions version_3;
    version_3.schema_version = 3;
    Store old = Store::open(path, version_3);
    old.put_batch(std::vector<StoredShape>{ball, larger});
    // What version 3 reads back: the doubles themselves.
    CHECK(old.get("larger")->descriptor.sample_positions == larger.descriptor.sample_positions);
  }
  const std::string sample_bytes =
      "SELECT length(insertion_radii) || ' ' || length(positions) || ' ' || length(normals) || "
      "' ' || length(geodesics) FROM shape_samples JOIN shapes USING (shape_id) WHERE name = ";
  const auto lengths = [](int radius_bytes, int u) {
    return fmt::format("{} {} {} {}", radius_bytes * u, 3 * radius_bytes * u, 3 * radius_bytes * u,
                       2 * u * (u - 1));
  };
  const int u_larger = larger.descriptor.samples.size();
  CHECK(query_text(path, sample_bytes + "'larger'") == lengths(8, u_larger));

  Store store = Store::open(path);
  REQUIRE(store.schema_version() == latest_schema_version());
  CHECK(query_text(path, sample_bytes + "'larger'") == lengths(4, u_larger));
  CHECK(query_text(path, sample_bytes + "'ball'") == lengths(4, ball.descriptor.samples.size()));
  for (const StoredShape* original : {&ball, &larger}) {
    const std::optional<StoredShape> read = store.get(original->name);
    REQUIRE(read);
    const ShapeDescriptor expected = isopart_test::at_store_precision(original->descriptor);
    const ShapeDescriptor& d = read->descriptor;
    CHECK(d.samples.vertices == expected.samples.vertices);
    CHECK(d.sample_file_vertex_ids == expected.sample_file_vertex_ids);
    CHECK(isopart_test::same_bits(d.samples.insertion_radii, expected.samples.insertion_radii));
    CHECK(isopart_test::same_bits(d.sample_positions, expected.sample_positions));
    CHECK(isopart_test::same_bits(d.sample_normals, expected.sample_normals));
    CHECK(isopart_test::same_bits(d.samples.geodesics, expected.samples.geodesics));
    const int e = std::min(stored_extremity_count, d.samples.size());
    CHECK(store.extremities(original->name, e)->geodesics ==
          expected.samples.geodesics.topLeftCorner(e, e));
  }
  CHECK(store.integrity_check() == "ok");
  CHECK(store.check().empty());
  // New shapes are written as float32 next to the converted ones, and read back the same.
  store.put(small_shape("fresh"));
  CHECK(query_text(path, sample_bytes + "'fresh'") == lengths(4, ball.descriptor.samples.size()));
  CHECK(isopart_test::same_bits(store.get("fresh")->descriptor.sample_normals,
                                store.get("ball")->descriptor.sample_normals));
}

TEST_CASE("store: a migration that fails leaves the database as it was", "[store][migration]") {
  TempDir dir;
  const std::string path = dir / "v3.db";
  {
    StoreOptions version_3;
    version_3.schema_version = 3;
    Store::open(path, version_3)
        .put_batch(std::vector<StoredShape>{small_shape("ball"), small_shape("damaged")});
  }
  // One record's positions damaged by another program: no longer whole float64 values.
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
  REQUIRE(sqlite3_exec(db,
                       "UPDATE shape_samples SET positions = substr(positions, 2) WHERE shape_id = "
                       "(SELECT shape_id FROM shapes WHERE name = 'damaged')",
                       nullptr, nullptr, nullptr) == SQLITE_OK);
  sqlite3_close(db);
  const std::string radii =
      "SELECT length(insertion_radii) FROM shape_samples JOIN shapes USING (shape_id) WHERE "
      "name = 'ball'";
  const std::int64_t before = query_integer(path, radii);

  CHECK_THROWS_WITH(Store::open(path), Catch::Contains("migration 0004_float32_samples failed") &&
                                           Catch::Contains("not a whole number of float64"));
  CHECK(query_integer(path, "PRAGMA user_version") == 3);
  CHECK(query_integer(path, radii) == before);  // the undamaged record was not converted
}

TEST_CASE("store: a matrix that is not symmetric is refused, nothing written", "[store]") {
  TempDir dir;
  Store store = Store::open(dir / "s.db");
  StoredShape shape = small_shape("ball");
  shape.descriptor.samples.geodesics(2, 1) += 0.5;
  CHECK_THROWS_WITH(store.put(shape), Catch::Contains("not symmetric"));
  CHECK(store.shape_count() == 0);
}

TEST_CASE("store: a version-4 database gains pair signatures equal to a fresh record's",
          "[store][migration][pair_signature]") {
  TempDir dir;
  const std::string path = dir / "v4.db";
  StoredShape larger = small_shape("larger");
  larger.descriptor = describe_shape(isopart::icosphere(2), DescriptorParams{});
  {
    StoreOptions version_4;
    version_4.schema_version = 4;
    Store old = Store::open(path, version_4);
    old.put(larger);
    CHECK(old.extremities("larger", 16)->pair_signature.empty());  // none before version 5
  }
  Store store = Store::open(path);
  REQUIRE(store.schema_version() == latest_schema_version());
  const std::vector<float> migrated = store.extremities("larger", 16)->pair_signature;
  REQUIRE(migrated.size() == static_cast<std::size_t>(PairSignatureBins{}.size()));
  // The migration computes it from the stored (float32) samples; a fresh record from the
  // same values, so the two agree bit for bit, and with the descriptor's own signature
  // up to the rounding of a few pairs into a neighbouring bin.
  StoredShape fresh = larger;
  fresh.name = "fresh";
  store.put(fresh);
  CHECK(store.extremities("fresh", 16)->pair_signature == migrated);
  CHECK(signature_distance(migrated, pair_signature(larger.descriptor)) < 1e-3);
  double sum = 0;
  for (float x : migrated) sum += x;
  CHECK(sum == Approx(1.0).epsilon(1e-5));
}
