// Killing `isopart index` with SIGKILL mid-run leaves a consistent database (integrity
// check ok, every stored record complete) and the same command then completes the set;
// SIGINT (Ctrl-C) stops it cleanly with what was finished written.
#include <signal.h>

#include <catch2/catch.hpp>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "store.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using isopart_test::TempDir;

namespace {

// Polls the database until at least `count` shapes are stored (or a minute passed).
int wait_for_shapes(const std::string& db, int count) {
  Store watcher = Store::open(db);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int stored = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    stored = watcher.shape_count();
    if (stored >= count) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return stored;
}

}  // namespace

TEST_CASE("indexer: SIGKILL mid-run leaves an intact database that a rerun completes",
          "[indexer][kill]") {
  constexpr int total = 120;
  TempDir dir;
  const std::string folder = dir / "collection";
  isopart_test::write_test_collection(folder, total);
  const std::string db = dir / "collection.db";
  Store::open(db);  // created and migrated up front, so that polling never races creation

  const pid_t child =
      isopart_test::spawn_isopart({"index", db, folder, "-j2"}, dir / "out", dir / "err");
  const int stored_at_kill = wait_for_shapes(db, 5);
  REQUIRE(kill(child, SIGKILL) == 0);
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  INFO("stderr of the killed run: " << isopart_test::read_text(dir / "err"));
  REQUIRE(WIFSIGNALED(status));  // it was still running: killed, not finished
  CHECK(WTERMSIG(status) == SIGKILL);

  int stored_after_kill = 0;
  {
    Store store = Store::open(db);
    CHECK(store.integrity_check() == "ok");
    stored_after_kill = store.shape_count();
    CHECK(stored_after_kill >= stored_at_kill);
    CHECK(stored_after_kill < total);
    int complete = 0;
    store.for_each_shape([&](const StoredShape& shape) {
      const int u = shape.descriptor.samples.size();
      CHECK(u > 0);
      CHECK(shape.descriptor.samples.geodesics.rows() == u);
      ++complete;
    });
    CHECK(complete == stored_after_kill);  // no shape row without its samples
  }

  const isopart_test::ProcessResult rerun =
      isopart_test::run_isopart({"index", db, folder, "--json", "-j2"});
  INFO(rerun.err);
  REQUIRE(rerun.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(rerun.out);
  CHECK(summary["skipped"] == stored_after_kill);
  CHECK(summary["indexed"] == total - stored_after_kill);
  CHECK(summary["failed"] == 0);

  Store store = Store::open(db);
  CHECK(store.shape_count() == total);
  CHECK(store.integrity_check() == "ok");
}

TEST_CASE("indexer: SIGINT stops a run cleanly, exit code 130", "[indexer][kill]") {
  constexpr int total = 120;
  TempDir dir;
  const std::string folder = dir / "collection";
  isopart_test::write_test_collection(folder, total);
  const std::string db = dir / "collection.db";
  Store::open(db);

  const pid_t child = isopart_test::spawn_isopart({"index", db, folder}, dir / "out", dir / "err");
  wait_for_shapes(db, 3);
  REQUIRE(kill(child, SIGINT) == 0);
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK_THAT(isopart_test::read_text(dir / "out"), Catch::Contains("interrupted"));

  Store store = Store::open(db);
  CHECK(store.integrity_check() == "ok");
  CHECK(store.shape_count() < total);
  const StoreStats stats = store.stats();
  REQUIRE(stats.last_run);
  CHECK(stats.last_run->interrupted);
  CHECK(stats.last_run->indexed == store.shape_count());
}
