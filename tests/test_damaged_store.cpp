// A database with damaged pages (zeroed, or the file cut short) over one shape's sample
// arrays: `check` names that shape, not SQLite's page findings; `recover` copies every
// other record, bit for bit, into a new database and names what was lost; `remove` of the
// damaged shape is refused by name with nothing removed, others can still be removed.
#include <sqlite3.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "blob_codec.hpp"
#include "store.hpp"
#include "store_recovery.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using isopart_test::read_text;
using isopart_test::run_isopart;
using isopart_test::TempDir;

namespace {

StoredShape shape_named(const std::string& name, double stretch) {
  StoredShape shape;
  shape.name = name;
  shape.label = "ball";
  shape.source_path = "/data/" + name + ".off";
  shape.content_hash = "fnv1a64:00000000000000" + std::to_string(10 + name.size());
  shape.descriptor = describe_shape(isopart_test::stretched(icosphere(3), {1.0, stretch, 0.7}),
                                    DescriptorParams{});
  return shape;
}

int page_size_of(const std::string& path) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK);
  sqlite3_stmt* statement = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA page_size", -1, &statement, nullptr);
  REQUIRE(sqlite3_step(statement) == SQLITE_ROW);
  const int size = sqlite3_column_int(statement, 0);
  sqlite3_finalize(statement);
  sqlite3_close(db);
  return size;
}

// The file page holding the bytes of `shape`'s stored geodesic matrix at `fraction` of its
// length (a page of its overflow chain: no other record's bytes are on it).
std::size_t page_of_geodesics(const std::string& file, const StoredShape& shape, double fraction,
                              int page_size) {
  const int u = shape.descriptor.samples.size();
  const Bytes blob = encode_float32_lower_triangle(shape.descriptor.samples.geodesics, u, "test");
  const std::string text = read_text(file);
  const std::size_t at =
      std::min(static_cast<std::size_t>(fraction * blob.size()), blob.size() - 64);
  const std::string window(reinterpret_cast<const char*>(blob.data()) + at, 64);
  const std::size_t found = text.find(window);
  REQUIRE(found != std::string::npos);
  REQUIRE(text.find(window, found + 1) == std::string::npos);
  return found / page_size;
}

void zero_page(const std::string& file, std::size_t page, int page_size) {
  std::string text = read_text(file);
  std::fill_n(text.begin() + static_cast<std::ptrdiff_t>(page * page_size), page_size, '\0');
  isopart_test::write_text(file, text);
}

// Every shape but `lost` of `source` in `recovered`, read back equal.
void check_recovered(const std::string& source_file, const std::string& recovered_file,
                     const std::vector<StoredShape>& shapes, const std::string& lost) {
  Store source =
      Store::open(source_file, {.create_if_missing = false, .read_only = true, .salvage = true});
  Store recovered = Store::open(recovered_file, {.create_if_missing = false, .read_only = true});
  CHECK(recovered.check().empty());
  CHECK(recovered.shape_count() == static_cast<int>(shapes.size()) - 1);
  CHECK_FALSE(recovered.get(lost));
  for (const StoredShape& shape : shapes) {
    if (shape.name == lost) continue;
    const std::optional<StoredShape> a = source.get(shape.name), b = recovered.get(shape.name);
    REQUIRE(a);
    REQUIRE(b);
    CHECK(b->label == a->label);
    CHECK(b->source_path == a->source_path);
    CHECK(b->content_hash == a->content_hash);
    CHECK(
        isopart_test::same_bits(b->descriptor.samples.geodesics, a->descriptor.samples.geodesics));
    CHECK(b->descriptor.samples.vertices == a->descriptor.samples.vertices);
    CHECK(isopart_test::same_bits(b->descriptor.sample_positions, a->descriptor.sample_positions));
  }
}

}  // namespace

TEST_CASE(
    "damaged database: a zeroed page of one shape's samples is named by check, recovered "
    "around, and its removal refused",
    "[store][cli]") {
  TempDir dir;
  const std::string db = dir / "shapes.db";
  const std::vector<StoredShape> shapes = {shape_named("apple", 0.8), shape_named("banana", 0.9),
                                           shape_named("victim", 1.1), shape_named("zebra", 1.2)};
  {
    Store store = Store::open(db);
    store.put_batch(shapes);
  }
  const int page_size = page_size_of(db);
  REQUIRE(shapes[2].descriptor.samples.size() * (shapes[2].descriptor.samples.size() - 1) * 2 >
          3 * page_size);  // the matrix spans several overflow pages
  zero_page(db, page_of_geodesics(db, shapes[2], 0.5, page_size), page_size);

  const auto checked = run_isopart({"check", db});
  CHECK(checked.exit_code == 1);
  CHECK_THAT(checked.err, Catch::Contains(db + ": shape 'victim': damaged record") &&
                              Catch::Contains("integrity check finds") &&
                              Catch::Contains("isopart recover"));
  for (const std::string raw : {"On tree page", "never used", "overflow list"})
    CHECK(checked.err.find(raw) == std::string::npos);
  for (const std::string healthy : {"'apple'", "'banana'", "'zebra'"})
    CHECK(checked.err.find(healthy) == std::string::npos);
  const auto json = run_isopart({"check", db, "--json"});
  const nlohmann::json report = nlohmann::json::parse(json.out);
  CHECK(report["damaged_shapes"] == nlohmann::json::array({"victim"}));
  CHECK(report["shapes"] == 4);
  CHECK(report["page_problems"].get<int>() > 0);

  // Its removal: refused by name, nothing removed.
  const auto removal = run_isopart({"remove", db, "apple", "victim"});
  CHECK(removal.exit_code == 1);
  CHECK_THAT(removal.err, Catch::Contains("cannot remove shape 'victim'") &&
                              Catch::Contains("nothing was removed") &&
                              Catch::Contains("isopart recover"));
  CHECK(Store::open(db, {.create_if_missing = false, .read_only = true}).shape_count() == 4);

  // Recovery: the three others, bit for bit; the source untouched.
  const std::string before = read_text(db);
  const std::string rescued = dir / "rescued.db";
  const auto recovered = run_isopart({"recover", db, rescued});
  CHECK(recovered.exit_code == 0);
  CHECK_THAT(recovered.out, Catch::Contains("3 shape(s) copied") && Catch::Contains("1 lost") &&
                                Catch::Contains("'victim'") &&
                                Catch::Contains("indexed from /data/victim.off"));
  CHECK(read_text(db) == before);
  check_recovered(db, rescued, shapes, "victim");
  CHECK(run_isopart({"check", rescued}).exit_code == 0);
  const auto again = run_isopart({"recover", db, rescued});
  CHECK(again.exit_code == 1);
  CHECK_THAT(again.err, Catch::Contains("exists"));
  for (const auto& file : std::filesystem::directory_iterator(dir.path()))  // nothing left
    CHECK(file.path().filename().string().find(".recovering-") == std::string::npos);

  // A sound shape of the damaged database can still be removed.
  CHECK(run_isopart({"remove", db, "zebra"}).exit_code == 0);
  CHECK_FALSE(Store::open(db, {.create_if_missing = false, .read_only = true}).get("zebra"));
}

TEST_CASE("damaged database: a file cut short inside its last shape's samples", "[store][cli]") {
  TempDir dir;
  const std::string db = dir / "shapes.db";
  const std::vector<StoredShape> shapes = {shape_named("apple", 0.8), shape_named("banana", 0.9),
                                           shape_named("zebra", 1.2), shape_named("last", 1.1)};
  {
    Store store = Store::open(db);
    store.put_batch(std::span(shapes).first(3));
    store.put(shapes[3]);
  }
  const int page_size = page_size_of(db);
  const std::size_t pages = std::filesystem::file_size(db) / page_size;
  // The layout this relies on: the last shape's matrix, then its surface points (24 bytes a
  // point), end the file.
  const std::size_t surface_pages =
      24 * static_cast<std::size_t>(shapes[3].descriptor.surface.size()) / page_size + 1;
  REQUIRE(page_of_geodesics(db, shapes[3], 1.0, page_size) + surface_pages >= pages - 1);
  const std::size_t cut = page_of_geodesics(db, shapes[3], 0.5, page_size);
  std::filesystem::resize_file(db, cut * page_size);
  // Other commands refuse it in one line that names the way out (SQLite cannot open it).
  const auto listed = run_isopart({"list", db});
  CHECK(listed.exit_code == 1);
  CHECK_THAT(listed.err,
             Catch::Contains(db + ": the file is damaged") && Catch::Contains("isopart recover"));

  const auto checked = run_isopart({"check", db, "--json"});
  INFO(checked.err);
  CHECK(checked.exit_code == 1);
  const nlohmann::json report = nlohmann::json::parse(checked.out);
  CHECK(report["damaged_shapes"] == nlohmann::json::array({"last"}));
  CHECK(report["shapes"] == 4);

  const std::string rescued = dir / "rescued.db";
  const auto recovered = run_isopart({"recover", db, rescued, "--json"});
  CHECK(recovered.exit_code == 0);
  const nlohmann::json result = nlohmann::json::parse(recovered.out);
  CHECK(result["copied"] == 3);
  REQUIRE(result["lost"].size() == 1);
  CHECK(result["lost"][0]["name"] == "last");
  CHECK(result["lost"][0]["source"] == "/data/last.off");
  check_recovered(db, rescued, shapes, "last");
}

TEST_CASE("recover: refuses an existing destination and a source that is not a database",
          "[store]") {
  TempDir dir;
  const std::string db = dir / "shapes.db";
  Store::open(db).put(shape_named("apple", 0.8));
  isopart_test::write_text(dir / "taken.db", "mine");
  CHECK_THROWS_WITH(recover_store(db, dir / "taken.db"), Catch::Contains("exists"));
  CHECK(read_text(dir / "taken.db") == "mine");
  CHECK_THROWS_WITH(recover_store(dir / "taken.db", dir / "new.db"),
                    Catch::Contains("not an isopart database"));
  CHECK_FALSE(std::filesystem::exists(dir / "new.db"));
  const RecoveryReport report = recover_store(db, dir / "new.db");
  CHECK(report.shapes_copied == 1);
  CHECK(report.lost.empty());
}
