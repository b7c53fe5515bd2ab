// Pages and exports written whole or not at all: a failed write leaves a good file as it
// was and no 0-byte or temporary file; links are refused, never written through.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "html_page.hpp"
#include "test_indexer_support.hpp"
#include "whole_file.hpp"

using namespace isopart;
using isopart_test::read_text;
using isopart_test::TempDir;
using isopart_test::write_text;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> folder_names(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST_CASE("a whole file replaces the old one, or fails and leaves it as it was", "[whole_file]") {
  TempDir dir;
  const std::string page = dir / "page.html";
  write_whole_file(page, "first");
  CHECK(read_text(page) == "first");
  write_whole_file(page, "second, longer");
  CHECK(read_text(page) == "second, longer");
  CHECK(folder_names(dir.path()) == std::vector<std::string>{"page.html"});

  // A write that fails part way (the file size limit stands in for a full disk): the page
  // keeps its content and nothing else is left in the folder.
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(3);
    try {
      write_whole_file(page, std::string(100000, 'x'));
    } catch (const std::runtime_error& e) {
      _exit(std::string(e.what()).starts_with(page + ": write failed (") ? 0 : 4);
    }
    _exit(5);
  }
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(read_text(page) == "second, longer");
  CHECK(folder_names(dir.path()) == std::vector<std::string>{"page.html"});

  // A missing folder is named as such.
  CHECK_THROWS_WITH(write_whole_file(dir / "missing/page.html", "x"),
                    dir / "missing/page.html" + ": cannot open for writing (folder " +
                        (dir / "missing") + " does not exist)");
}

TEST_CASE("a page is never written through a symbolic link", "[whole_file][view]") {
  TempDir dir;
  write_text(dir / "victim.txt", "keep me");
  fs::create_symlink(dir.path() / "victim.txt", dir.path() / "page.html");
  Page page;
  page.title = "t";
  CHECK_THROWS_WITH(write_html_page(page, dir / "page.html"), Catch::Contains("symbolic link"));
  CHECK(read_text(dir / "victim.txt") == "keep me");
  CHECK(fs::is_symlink(dir.path() / "page.html"));
}
