// Worker counts a user gives: clamped to a documented maximum, and threads the system
// refuses end neither the pool nor the process.
#include <fmt/core.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <fstream>

#include "test_indexer_support.hpp"
#include "worker_threads.hpp"

using namespace isopart;
using isopart_test::run_isopart;
using isopart_test::TempDir;

TEST_CASE("worker counts are clamped to at least one and at most the documented maximum",
          "[threads]") {
  const int most = max_worker_threads();
  CHECK(most >= 4);
  CHECK(most <= 256);
  CHECK(worker_count(-7) == 1);
  CHECK(worker_count(0) == 1);
  CHECK(worker_count(3) == std::min(3, most));
  CHECK(worker_count(35000) == most);
  std::atomic<int> ran{0};
  {
    WorkerThreads pool(100000, [&] { ++ran; });
    CHECK(pool.started() == most);
  }
  CHECK(ran == most);  // joined by the destructor
}

#if !defined(__SANITIZE_ADDRESS__)
TEST_CASE("threads the system refuses leave the pool with fewer workers", "[threads]") {
  // In a child whose address space is nearly full, most thread stacks cannot be mapped:
  // the pool starts those it can and the child ends normally (before, std::terminate).
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::ifstream statm("/proc/self/statm");
    long pages = 0;
    statm >> pages;
    const rlim_t used = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE));
    const rlimit limit{used + (12u << 20), used + (12u << 20)};  // room for one 8 MiB stack
    if (setrlimit(RLIMIT_AS, &limit) != 0) _exit(3);
    std::atomic<int> ran{0};
    int started = 0;
    {
      WorkerThreads pool(max_worker_threads(), [&] { ++ran; });
      started = pool.started();
    }
    _exit(started < max_worker_threads() && ran == started ? 0 : 4);
  }
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
}
#endif

TEST_CASE("a query or an index run with a huge -j is clamped, not aborted", "[threads]") {
  TempDir dir;
  isopart_test::write_test_collection(dir.path() / "shapes", 2);
  const std::string db = dir / "shapes.db";
  const auto indexed = run_isopart({"index", db, dir / "shapes", "-j", "35000"});
  REQUIRE(indexed.exit_code == 0);
  const std::string scan = dir / "shapes/shape_001.off";
  for (const char* threads : {"35000", "99999999999"}) {
    INFO(threads);
    const auto query =
        run_isopart({"query", db, scan, "--top", "1", "--survivors", "1", "-j", threads});
    CHECK(query.exit_code == 0);
    CHECK(query.err.find("terminate") == std::string::npos);
    CHECK_THAT(query.out, Catch::Contains("shape_001"));
  }
  const auto zero = run_isopart({"query", db, scan, "-j", "0"});
  CHECK(zero.exit_code != 0);
  const auto help = run_isopart({"query", "--help"});
  CHECK_THAT(help.out, Catch::Contains(fmt::format("at most {}", max_worker_threads())));
}
