// Names leaving the database: export file names are never paths, exports never write
// through planted links, terminal output is escaped, export failures fail the command.
#include <catch2/catch.hpp>

#include "correspondence_export.hpp"
#include "shape_descriptor.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using isopart_test::run_isopart;
using isopart_test::TempDir;
namespace fs = std::filesystem;

TEST_CASE("export file names are made of the name alone", "[export]") {
  for (const std::string& name : std::vector<std::string>{
           "../../etc/passwd", "/absolute/path", "..", ".", "", ".hidden", "a\\b", "tab\there",
           "esc\x1b[2Jape", std::string(300, 'x'), "caf\xc3\xa9", "ok-name_1.2"}) {
    const std::string stem = safe_file_stem(name);
    INFO(name);
    CHECK(!stem.empty());
    CHECK(stem.size() <= 100);
    CHECK(stem.find('/') == std::string::npos);
    CHECK(stem.find('\\') == std::string::npos);
    CHECK(stem.front() != '.');
    for (const char c : stem)
      CHECK((std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'));
    CHECK(fs::path(stem).filename().string() == stem);
  }
  CHECK(safe_file_stem("ok-name_1.2") == "ok-name_1.2");
  CHECK(safe_file_stem("../x") == "_._x");
}

TEST_CASE("an export stays inside its folder and does not follow planted links", "[export]") {
  TempDir dir;
  const Mesh sphere = icosphere(1);
  const ShapeDescriptor shape = describe_shape(sphere, DescriptorParams{});
  const std::vector<std::pair<int, int>> pairs = {{0, 0}, {1, 1}};
  const fs::path out = dir.path() / "out";
  export_correspondence(out.string(), "1_../../escaped", sphere, shape, sphere, shape, pairs, 1.0);
  CHECK(fs::exists(out / "1_.._.._escaped_query.ply"));
  CHECK(fs::exists(out / "1_.._.._escaped_target.ply"));
  CHECK_FALSE(fs::exists(dir.path() / "escaped_query.ply"));
  CHECK_FALSE(fs::exists(dir.path().parent_path() / "escaped_query.ply"));

  // A link planted where the export would write: refused, its target untouched.
  isopart_test::write_text(dir / "victim.txt", "keep me");
  fs::create_symlink(dir.path() / "victim.txt", out / "2_cat_query.ply");
  CHECK_THROWS_WITH(
      export_correspondence(out.string(), "2_cat", sphere, shape, sphere, shape, pairs, 1.0),
      Catch::Contains("symbolic link"));
  CHECK(isopart_test::read_text(dir / "victim.txt") == "keep me");
}

TEST_CASE("names with terminal escapes are printed escaped, and failed exports fail the query",
          "[export]") {
  TempDir dir;
  const std::string evil = dir / "evil\x1b[2J\x07name.off";
  write_off(icosphere(2), evil);
  const std::string db = dir / "shapes.db";
  const auto indexed = run_isopart({"index", db, evil});
  REQUIRE(indexed.exit_code == 0);
  CHECK(indexed.out.find('\x1b') == std::string::npos);
  const auto listed = run_isopart({"list", db});
  REQUIRE(listed.exit_code == 0);
  CHECK(listed.out.find('\x1b') == std::string::npos);
  CHECK(listed.out.find('\x07') == std::string::npos);
  CHECK_THAT(listed.out, Catch::Contains("evil\\x1b[2J\\x07name"));

  // The export folder cannot be made (a file is in the way): every export fails.
  isopart_test::write_text(dir / "blocked", "a file, not a folder");
  const auto query = run_isopart({"query", db, evil, "--export", dir / "blocked"});
  CHECK(query.exit_code != 0);
  CHECK_THAT(query.err, Catch::Contains("not exported"));
  CHECK(query.err.find('\x1b') == std::string::npos);
  CHECK_THAT(query.out, Catch::Contains("evil"));  // the ranking is still reported
}
