// A manifest's entries stay inside its folder: `../x.off`, an absolute path and a symbolic
// link out of the folder are refused unless --allow-outside-paths, by a message naming the
// entry as written that is the same whether the file exists or not.
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "mesh_discovery.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using isopart_test::run_isopart;
using isopart_test::TempDir;
namespace fs = std::filesystem;

namespace {

std::string error_naming(const Discovery& found, const std::string& entry) {
  for (const std::string& error : found.errors)
    if (error.find("\"" + entry + "\"") != std::string::npos) return error;
  return {};
}

// `text` with the first `part` taken out.
std::string without(std::string text, const std::string& part) {
  const std::size_t at = text.find(part);
  REQUIRE(at != std::string::npos);
  return text.erase(at, part.size());
}

}  // namespace

TEST_CASE("manifest entries that resolve outside their folder are refused unless allowed",
          "[indexer][cli]") {
  TempDir dir;
  const fs::path folder = dir.path() / "collection";
  fs::create_directories(folder / "sub");
  write_off(icosphere(2), (folder / "inside.off").string());
  write_off(isopart_test::stretched(icosphere(2), {1, 0.8, 0.6}),
            (dir.path() / "outside.off").string());
  fs::create_symlink(dir.path() / "outside.off", folder / "link.off");
  fs::create_symlink(folder / "inside.off", folder / "sub" / "alias.off");  // a link inside
  const std::string absolute = (dir.path() / "outside.off").string();
  const std::string notes = (dir.path() / "notes.txt").string();
  isopart_test::write_text(notes, "not a mesh");
  isopart_test::write_text(
      folder / "manifest.json",
      nlohmann::json{{"shapes",
                      {{{"file", "inside.off"}, {"name", "inside"}},
                       {{"file", "sub/../sub/alias.off"}, {"name", "alias"}},
                       {{"file", "../outside.off"}, {"name", "up"}},
                       {{"file", "../nothing.off"}, {"name", "up_missing"}},
                       {{"file", "sub/../../outside.off"}, {"name", "down_up"}},
                       {{"file", absolute}, {"name", "absolute"}},
                       {{"file", notes}, {"name", "notes"}},
                       {{"file", "link.off"}, {"name", "link"}}}}}
          .dump());
  CHECK(resolves_inside(folder, "inside.off"));
  CHECK(resolves_inside(folder, "sub/alias.off"));
  CHECK(resolves_inside(folder, "sub/../inside.off"));
  CHECK(resolves_inside(folder, "not/yet/there.off"));
  CHECK_FALSE(resolves_inside(folder, "../outside.off"));
  CHECK_FALSE(resolves_inside(folder, "link.off"));
  CHECK_FALSE(resolves_inside(folder, absolute));
  CHECK_FALSE(resolves_inside(folder, "."));

  const std::vector<std::string> paths = {folder.string()};
  const Discovery found = discover_mesh_files(paths, std::nullopt);
  std::vector<std::string> names;
  for (const IndexEntry& entry : found.entries) names.push_back(entry.name);
  CHECK(names == std::vector<std::string>{"inside", "alias"});
  CHECK(found.errors.size() == 6);
  for (const std::string entry : {"../outside.off", "../nothing.off", "sub/../../outside.off",
                                  absolute.c_str(), notes.c_str(), "link.off"}) {
    const std::string error = error_naming(found, entry);
    INFO(entry);
    CHECK_THAT(error, Catch::Contains("resolves outside the manifest's folder") &&
                          Catch::Contains("--allow-outside-paths"));
    CHECK(error.find("not found") == std::string::npos);
  }
  // A file that exists and one that does not are refused in the same words.
  CHECK(without(error_naming(found, "../outside.off"), "../outside.off") ==
        without(error_naming(found, "../nothing.off"), "../nothing.off"));

  // Allowed: the outside files are found (one file named three ways is taken once); the
  // missing one is then reported as missing.
  const Discovery allowed = discover_mesh_files(paths, std::nullopt, {.allow_outside_paths = true});
  names.clear();
  for (const IndexEntry& entry : allowed.entries) names.push_back(entry.name);
  CHECK(names == std::vector<std::string>{"inside", "alias", "up", "notes", "link"});
  REQUIRE(allowed.errors.size() == 1);
  CHECK_THAT(allowed.errors[0], Catch::Contains("nothing.off") && Catch::Contains("not found"));

  const std::string db = dir / "shapes.db";
  const auto refused = run_isopart({"index", db, folder.string(), "--quiet"});
  CHECK(refused.exit_code == 1);
  CHECK_THAT(refused.err, Catch::Contains("entry \"../outside.off\" resolves outside"));
  const auto listed = run_isopart({"list", db, "--json"});
  CHECK(nlohmann::json::parse(listed.out).size() == 2);
  // notes.txt is no mesh and ../nothing.off is missing: both fail, the others are indexed.
  CHECK(run_isopart({"index", db, folder.string(), "--quiet", "--allow-outside-paths"}).exit_code ==
        1);
  CHECK(nlohmann::json::parse(run_isopart({"list", db, "--json"}).out).size() == 4);
}
