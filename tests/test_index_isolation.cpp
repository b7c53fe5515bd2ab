// `index` isolates each file: a symbolic-link loop or a bad file costs that file only,
// the good files are stored, and Ctrl-C during a long file stops the run within a second.
#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

#include "store.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using isopart_test::run_isopart;
using isopart_test::TempDir;
namespace fs = std::filesystem;

TEST_CASE("indexer: a link loop and a bad file cost only themselves", "[indexer]") {
  TempDir dir;
  const fs::path folder = dir.path() / "shapes";
  isopart_test::write_test_collection(folder, 3, 1);
  fs::create_symlink("loop_a.off", folder / "loop_b.off");
  fs::create_symlink("loop_b.off", folder / "loop_a.off");
  fs::create_directories(folder / "sub");
  fs::create_symlink("..", folder / "sub" / "up");  // a folder link: not followed
  isopart_test::write_text(folder / "broken.ply",
                           "ply\nformat ascii 1.0\nproperty int x\nend_header\n");
  isopart_test::write_text(folder / "nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n");
  const std::string db = dir / "shapes.db";
  const auto result = run_isopart({"index", db, folder.string(), "-j2"});
  CHECK(result.exit_code == 1);  // failures are reported in the exit status
  CHECK_THAT(result.err, Catch::Contains("loop_a.off") && Catch::Contains("loop_b.off"));
  CHECK_THAT(result.err, Catch::Contains("broken.ply") && Catch::Contains("before any element"));
  CHECK_THAT(result.err, Catch::Contains("nan.off") && Catch::Contains("non-finite"));
  Store store = Store::open(db, {.create_if_missing = false, .read_only = true});
  CHECK(store.shape_count() == 3);
}

TEST_CASE("indexer: Ctrl-C during a long file ends the run within a second", "[indexer][kill]") {
  TempDir dir;
  const fs::path folder = dir.path() / "shapes";
  isopart_test::write_test_collection(folder, 2, 1);
  // A file that takes seconds to describe (about 40K vertices with the heat method).
  write_off(icosphere(6), (folder / "zz_large.off").string());
  const std::string db = dir / "shapes.db";
  const pid_t child =
      isopart_test::spawn_isopart({"index", db, folder.string(), "-j1"}, dir / "out", dir / "err");
  // Wait until the small files are stored and the large one is being described.
  {
    Store watcher = Store::open(db);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (watcher.shape_count() < 2 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto interrupted_at = std::chrono::steady_clock::now();
  REQUIRE(kill(child, SIGINT) == 0);
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - interrupted_at).count();
  INFO("stderr: " << isopart_test::read_text(dir / "err"));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK(seconds < 1.0);
  Store store = Store::open(db);
  CHECK(store.integrity_check() == "ok");
  CHECK(store.shape_count() == 2);
}
