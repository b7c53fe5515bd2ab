// Opening databases: read-only use never writes, only isopart's own files are ever
// written, foreign and empty files are refused and left byte-identical, and first-time
// creation by two writers at once gives one database.
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <thread>

#include "shape_descriptor.hpp"
#include "store.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using isopart_test::read_text;
using isopart_test::run_isopart;
using isopart_test::TempDir;

namespace {

StoredShape small_shape(const std::string& name) {
  StoredShape shape;
  shape.name = name;
  shape.source_path = "/data/" + name + ".off";
  shape.content_hash = "fnv1a64:0000000000000001";
  shape.descriptor = describe_shape(icosphere(1), DescriptorParams{});
  return shape;
}

// An SQLite database of another program: one table, no application id.
void write_foreign_database(const std::string& path, bool with_table) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
  const char* sql = with_table ? "CREATE TABLE notes (text TEXT); INSERT INTO notes VALUES ('hi');"
                               : "CREATE TABLE t (x); DROP TABLE t;";
  REQUIRE(sqlite3_exec(db, sql, nullptr, nullptr, nullptr) == SQLITE_OK);
  sqlite3_close(db);
}

std::string open_error(const std::string& path, const StoreOptions& options) {
  try {
    Store::open(path, options);
  } catch (const StoreError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("store: foreign, empty and non-SQLite files are refused and left untouched", "[store]") {
  TempDir dir;
  write_foreign_database(dir / "notes.sqlite", true);
  write_foreign_database(dir / "blank.sqlite", false);
  isopart_test::write_text(dir / "empty.db", "");
  isopart_test::write_text(dir / "text.db", "hello, not a database\n");
  for (const std::string name : {"notes.sqlite", "blank.sqlite", "empty.db", "text.db"}) {
    const std::string path = dir / name;
    const std::string before = read_text(path);
    for (const bool read_only : {false, true}) {
      StoreOptions options;
      options.read_only = read_only;
      const std::string error = open_error(path, options);
      CHECK_THAT(error, Catch::Contains(name) && Catch::Contains("not an isopart database"));
      CHECK(error.find("SELECT") == std::string::npos);
      CHECK(read_text(path) == before);
    }
    // And through the commands: info, list, query, index, remove.
    for (const std::vector<std::string>& command :
         std::vector<std::vector<std::string>>{{"info", path},
                                               {"list", path},
                                               {"remove", path, "x"},
                                               {"query", path, dir / "none.off"},
                                               {"index", path, dir / "none.off"}}) {
      const auto result = run_isopart(command);
      CHECK(result.exit_code != 0);
      CHECK_THAT(result.err, Catch::Contains("not an isopart database"));
      CHECK(read_text(path) == before);
    }
    CHECK_FALSE(std::filesystem::exists(path + "-wal"));
    CHECK_FALSE(std::filesystem::exists(path + "-journal"));
  }
}

TEST_CASE("store: read-only opening reads everything and writes nothing", "[store]") {
  TempDir dir;
  const std::string path = dir / "shapes.db";
  Store::open(path).put(small_shape("ball"));
  const std::string before = read_text(path);
  {
    Store store = Store::open(path, {.create_if_missing = false, .read_only = true});
    CHECK(store.shape_count() == 1);
    CHECK(store.get("ball").has_value());
    CHECK(store.list().size() == 1);
    CHECK_THROWS_AS(store.put(small_shape("other")), StoreError);
  }
  CHECK(read_text(path) == before);
  const auto info = run_isopart({"info", path});
  CHECK(info.exit_code == 0);
  CHECK_THAT(info.out, Catch::Contains("shapes          1"));
  CHECK(read_text(path) == before);

  // Missing: refused, not created.
  CHECK_THAT(open_error(dir / "missing.db", {.read_only = true}),
             Catch::Contains("no such database"));
  CHECK_FALSE(std::filesystem::exists(dir / "missing.db"));
  CHECK(run_isopart({"list", dir / "missing.db"}).exit_code != 0);
  CHECK_FALSE(std::filesystem::exists(dir / "missing.db"));
}

TEST_CASE("store: a read-only database in a read-only folder is readable", "[store]") {
  TempDir dir;
  const std::filesystem::path folder = dir.path() / "ro";
  std::filesystem::create_directories(folder);
  const std::string path = (folder / "shapes.db").string();
  Store::open(path).put(small_shape("ball"));
  const std::string before = read_text(path);
  // Root ignores permission bits, so the read-only folder is also simulated: the immutable
  // fallback is what a 555 folder needs; both must read the same records.
  std::filesystem::permissions(path, std::filesystem::perms::owner_read |
                                         std::filesystem::perms::group_read |
                                         std::filesystem::perms::others_read);
  std::filesystem::permissions(
      folder, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec |
                  std::filesystem::perms::group_read | std::filesystem::perms::group_exec |
                  std::filesystem::perms::others_read | std::filesystem::perms::others_exec);
  {
    Store store = Store::open(path, {.create_if_missing = false, .read_only = true});
    CHECK(store.shape_count() == 1);
  }
  const auto list = run_isopart({"list", path});
  CHECK(list.exit_code == 0);
  CHECK_THAT(list.out, Catch::Contains("ball"));
  std::filesystem::permissions(folder, std::filesystem::perms::owner_all);
  CHECK(read_text(path) == before);
}

TEST_CASE("store: two first-time writers on one new database both succeed", "[store]") {
  TempDir dir;
  const std::string path = dir / "new.db";
  std::vector<std::string> errors(4);
  std::vector<std::thread> writers;
  for (int w = 0; w < 4; ++w)
    writers.emplace_back([&, w] {
      try {
        Store::open(path).put(small_shape("shape_" + std::to_string(w)));
      } catch (const std::exception& e) {
        errors[w] = e.what();
      }
    });
  for (auto& writer : writers) writer.join();
  for (const std::string& error : errors) CHECK(error.empty());
  CHECK(Store::open(path).shape_count() == 4);
  // No private creation files are left next to it.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    if (entry.path().filename().string().find(".new-") != std::string::npos) ++files;
  CHECK(files == 0);
}

// A creation killed before it linked its private file into place (SIGKILL, power loss)
// leaves DB.new-PID-N behind; the next creation removes those of dead processes only.
TEST_CASE("store: creation files of a killed creator are removed, others left", "[store]") {
  TempDir dir;
  const std::string path = dir / "new.db";
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) _exit(0);
  REQUIRE(waitpid(child, nullptr, 0) == child);  // a PID that no longer runs
  const std::string dead = path + ".new-" + std::to_string(child) + "-0";
  const std::string alive = path + ".new-" + std::to_string(::getpid()) + "-999999";
  const std::vector<std::string> kept = {alive, path + ".new-abc-0", path + ".newer",
                                         dir / "other.db.new-" + std::to_string(child) + "-0"};
  for (const std::string& file : {dead, dead + "-journal", dead + "-wal"})
    isopart_test::write_text(file, "left by a killed run");
  for (const std::string& file : kept) isopart_test::write_text(file, "not to be touched");
  Store::open(path);
  CHECK_FALSE(std::filesystem::exists(dead));
  CHECK_FALSE(std::filesystem::exists(dead + "-journal"));
  CHECK_FALSE(std::filesystem::exists(dead + "-wal"));
  for (const std::string& file : kept) CHECK(read_text(file) == "not to be touched");
}

namespace {

void execute_sql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
  CHECK(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK);
  sqlite3_close(db);
}

// Overwrites the shape's extremity block with NaN floats of the same size.
void poison_extremities(const std::string& path, const std::string& name) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
  sqlite3_stmt* size = nullptr;
  sqlite3_prepare_v2(db, "SELECT length(extremity_geodesics) FROM shapes WHERE name = ?", -1, &size,
                     nullptr);
  sqlite3_bind_text(size, 1, name.c_str(), -1, SQLITE_TRANSIENT);
  REQUIRE(sqlite3_step(size) == SQLITE_ROW);
  const std::vector<float> nans(sqlite3_column_int(size, 0) / 4, std::nanf(""));
  sqlite3_finalize(size);
  sqlite3_stmt* update = nullptr;
  sqlite3_prepare_v2(db, "UPDATE shapes SET extremity_geodesics = ? WHERE name = ?", -1, &update,
                     nullptr);
  sqlite3_bind_blob(update, 1, nans.data(), static_cast<int>(nans.size() * 4), SQLITE_TRANSIENT);
  sqlite3_bind_text(update, 2, name.c_str(), -1, SQLITE_TRANSIENT);
  CHECK(sqlite3_step(update) == SQLITE_DONE);
  sqlite3_finalize(update);
  sqlite3_close(db);
}

}  // namespace

TEST_CASE("store: check finds damaged records, and the scan never ranks a NaN block", "[store]") {
  TempDir dir;
  const std::string path = dir / "shapes.db";
  {
    Store store = Store::open(path);
    for (const std::string name : {"good", "nan_block", "banana", "liar"})
      store.put(small_shape(name));
    CHECK(store.check().empty());
  }
  const auto clean = run_isopart({"check", path});
  CHECK(clean.exit_code == 0);
  CHECK_THAT(clean.out, Catch::Contains("ok (4 shapes"));

  poison_extremities(path, "nan_block");
  execute_sql(path,
              "UPDATE shapes SET geodesic_backend = 'banana' WHERE name = 'banana';"
              "UPDATE shapes SET sample_count = 100000000 WHERE name = 'liar';");
  {
    Store store = Store::open(path, {.create_if_missing = false, .read_only = true});
    std::vector<std::string> visited;
    store.scan_extremities(10, [&](const ExtremityBlock& block) { visited.push_back(block.name); });
    CHECK(std::find(visited.begin(), visited.end(), "nan_block") == visited.end());
    CHECK(std::find(visited.begin(), visited.end(), "good") != visited.end());
    CHECK_FALSE(store.damaged_records_skipped().empty());
    const std::vector<std::string> problems = store.check();
    REQUIRE(problems.size() == 3);
    for (const std::string& problem : problems) {
      CHECK_THAT(problem, Catch::Contains(path));
      CHECK(problem.find("SELECT") == std::string::npos);
    }
    CHECK_THAT(problems[0], Catch::Contains("'banana'") && Catch::Contains("unknown geodesic"));
    CHECK_THAT(problems[1], Catch::Contains("'liar'"));
    CHECK_THAT(problems[2], Catch::Contains("'nan_block'"));
  }
  const auto damaged = run_isopart({"check", path});
  CHECK(damaged.exit_code == 1);
  CHECK_THAT(damaged.err, Catch::Contains("nan_block") && Catch::Contains("liar"));
}
