// The indexer: discovery (manifests, partial scans left out) and naming, incremental skip
// and re-index, bad files reported while the rest is stored, labels, the stored record
// equal to the file's descriptor, and the index/list/info/remove commands.
#include <catch2/catch.hpp>

#include <cmath>
#include <nlohmann/json.hpp>

#include "collection_manifest.hpp"
#include "index_run.hpp"
#include "mesh_discovery.hpp"
#include "progress_line.hpp"
#include "shape_naming.hpp"
#include "store.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using isopart_test::TempDir;
namespace fs = std::filesystem;

namespace {

IndexSummary index_folder(Store& store, const std::string& folder, IndexOptions options = {},
                          std::optional<std::string> label = std::nullopt) {
  const std::vector<std::string> paths = {folder};
  return index_paths(store, paths, label, options);
}

std::vector<std::string> names_of(const Discovery& discovery) {
  std::vector<std::string> names;
  for (const IndexEntry& entry : discovery.entries) names.push_back(entry.name);
  return names;
}

}  // namespace

TEST_CASE("indexer: folders are scanned recursively, manifests give names and labels",
          "[indexer]") {
  TempDir dir;
  const fs::path root = dir.path() / "collection";
  fs::create_directories(root / "a");
  fs::create_directories(root / "b");
  fs::create_directories(root / ".hidden");
  fs::create_directories(root / "horses");
  for (const char* file : {"a/cat.off", "b/cat.OFF", "dog.ply", "z.stl", "m.obj", "readme.txt",
                           ".hidden/secret.off", "horses/unlisted.off", "horses/h0.off"})
    isopart_test::write_text(root / file, "x");
  isopart_test::write_text(root / "horses/manifest.json", R"({"shapes": [
      {"file": "h0.off", "name": "horse_0", "label": "horse", "kind": "complete"},
      {"file": "unlisted.off", "name": "horse_cut", "label": "horse", "kind": "partial"},
      {"file": "missing.off", "name": "horse_1", "label": "horse", "extra": 1}]})");

  const std::vector<std::string> paths = {root.string()};
  const Discovery found = discover_mesh_files(paths, std::nullopt);
  CHECK(names_of(found) == std::vector<std::string>{"dog", "m", "z", "a/cat", "b/cat", "horse_0"});
  REQUIRE(found.errors.size() == 1);
  CHECK_THAT(found.errors[0], Catch::Contains("missing.off") && Catch::Contains("not found"));
  REQUIRE(found.notes.size() == 2);
  CHECK_THAT(found.notes[0], Catch::Contains("1 partial scans (queries) not indexed"));
  CHECK_THAT(found.notes[1], Catch::Contains("2 files are named 'cat'"));
  CHECK(found.entries.back().label == std::optional<std::string>("horse"));
  CHECK_FALSE(found.entries.front().label);
  for (const IndexEntry& entry : found.entries) CHECK(fs::path(entry.absolute_path).is_absolute());
  // Partial scans (queries) only when asked for.
  const Discovery with_partials =
      discover_mesh_files(paths, std::nullopt, {.include_partial_scans = true});
  CHECK(with_partials.entries.back().name == "horse_cut");

  // --label overrides everything; a file given twice is indexed once; an explicit file of
  // any extension is taken (the loader judges it); a missing path is an error.
  const std::vector<std::string> more = {root.string(), (root / "dog.ply").string(),
                                         (root / "readme.txt").string(),
                                         (root / "nope.off").string()};
  const Discovery labelled = discover_mesh_files(more, std::string("animal"));
  CHECK(labelled.entries.size() == 7);
  for (const IndexEntry& entry : labelled.entries)
    CHECK(entry.label == std::optional<std::string>("animal"));
  CHECK(labelled.entries.back().name == "readme");
  CHECK(labelled.errors.size() == 2);
}

TEST_CASE("indexer: names shared by files get their folders, deterministically", "[indexer]") {
  std::vector<IndexEntry> entries(4);
  const char* paths[] = {"/x/a/s/cat.off", "/x/b/s/cat.off", "/y/dog.off", "/z/cat.off"};
  for (int i = 0; i < 4; ++i) {
    entries[i].path = entries[i].absolute_path = paths[i];
    entries[i].name = fs::path(paths[i]).stem().string();
  }
  const std::vector<std::string> notes = make_names_unique(entries);
  CHECK(entries[0].name == "a/s/cat");
  CHECK(entries[1].name == "b/s/cat");
  CHECK(entries[2].name == "dog");
  CHECK(entries[3].name == "z/cat");
  CHECK(notes.size() == 1);
}

TEST_CASE("indexer: unchanged files are skipped, changed ones re-indexed, --force redoes all",
          "[indexer]") {
  TempDir dir;
  const fs::path folder = dir.path() / "shapes";
  isopart_test::write_test_collection(folder, 4);
  Store store = Store::open(dir / "shapes.db");

  IndexSummary run = index_folder(store, folder.string());
  CHECK(run.indexed == 4);
  CHECK(run.failed == 0);
  CHECK(store.shape_count() == 4);
  const StoredShape before = *store.get("shape_002");

  run = index_folder(store, folder.string());
  CHECK(run.indexed == 0);
  CHECK(run.skipped == 4);

  isopart::write_off(isopart_test::stretched(isopart::icosphere(1), {3, 1, 1}),
                     (folder / "shape_002.off").string());
  run = index_folder(store, folder.string());
  CHECK(run.indexed == 1);
  CHECK(run.skipped == 3);
  REQUIRE(run.files.size() == 4);
  CHECK(run.files[2].name == "shape_002");
  CHECK(run.files[2].status == FileStatus::indexed);
  const StoredShape after = *store.get("shape_002");
  CHECK(after.content_hash != before.content_hash);
  CHECK(after.descriptor.vertex_count == 42);

  IndexOptions force;
  force.force = true;
  run = index_folder(store, folder.string(), force);
  CHECK(run.indexed == 4);

  IndexOptions other_params;
  other_params.params.max_samples = 12;
  run = index_folder(store, folder.string(), other_params);
  CHECK(run.indexed == 4);
  CHECK(store.get("shape_000")->descriptor.samples.size() == 12);
  run = index_folder(store, folder.string(), other_params);
  CHECK(run.skipped == 4);

  // A new label alone is written without recomputing.
  run = index_folder(store, folder.string(), other_params, "ball");
  CHECK(run.skipped == 4);
  for (const ShapeSummary& shape : store.list()) CHECK(shape.label == "ball");
  // No label given: the stored one stays, also through a re-index.
  run = index_folder(store, folder.string(), force);
  CHECK(run.indexed == 4);
  for (const ShapeSummary& shape : store.list()) CHECK(shape.label == "ball");
  CHECK(store.stats().last_run->indexed == 4);

  // A descriptor parameter that differs in the last bit of a double makes the records stale.
  IndexOptions nudged;
  nudged.params.sampling_margin = std::nextafter(nudged.params.sampling_margin, 1.0);
  run = index_folder(store, folder.string(), nudged);
  CHECK(run.indexed == 4);
  run = index_folder(store, folder.string(), nudged);
  CHECK(run.skipped == 4);
}

TEST_CASE("indexer: corrupt, empty and non-mesh files are reported, the others stored",
          "[indexer]") {
  TempDir dir;
  const fs::path folder = dir.path() / "batch";
  isopart_test::write_test_collection(folder, 3, 1);
  isopart_test::write_text(folder / "empty.off", "");
  isopart_test::write_text(folder / "corrupt.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1\n");
  isopart_test::write_text(folder / "noise.ply", std::string("\x01\x02\xff\xfe garbage", 12));
  isopart_test::write_text(folder / "degenerate.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n");
  isopart_test::write_text(dir.path() / "notes.txt", "not a mesh");
  const std::vector<std::string> paths = {folder.string(), (dir.path() / "notes.txt").string()};

  Store store = Store::open(dir / "shapes.db");
  std::vector<std::string> reported;
  IndexCallbacks callbacks;
  callbacks.on_file = [&](const FileOutcome& outcome) {
    if (outcome.status == FileStatus::failed) reported.push_back(outcome.error);
  };
  IndexOptions options;
  options.threads = 2;
  const IndexSummary run = index_paths(store, paths, std::nullopt, options, callbacks);
  CHECK(run.indexed == 3);
  CHECK(run.failed == 5);
  CHECK(store.shape_count() == 3);
  REQUIRE(reported.size() == 5);
  for (const char* bad : {"empty.off", "corrupt.off", "noise.ply", "degenerate.off", "notes.txt"}) {
    INFO(bad);
    const auto line = std::find_if(reported.begin(), reported.end(), [&](const std::string& r) {
      return r.find(bad) != std::string::npos;
    });
    REQUIRE(line != reported.end());
    CHECK(line->find('\n') == std::string::npos);
    CHECK(line->find(": ") != std::string::npos);  // "FILE: reason"
  }
  CHECK(store.integrity_check() == "ok");

  // The command: the same lines on stderr, the summary on stdout, exit code 1.
  const isopart_test::ProcessResult cli = isopart_test::run_isopart(
      {"index", dir / "cli.db", folder.string(), dir / "notes.txt", "-j2"});
  CHECK(cli.exit_code == 1);
  CHECK_THAT(cli.err, Catch::Contains("empty.off: empty file"));
  CHECK_THAT(cli.err, Catch::Contains("notes.txt: unsupported format"));
  CHECK_THAT(cli.out, Catch::Contains("indexed 3, skipped 0, failed 5 of 8 files"));
  // Only good files: exit code 0.
  const isopart_test::ProcessResult good =
      isopart_test::run_isopart({"index", dir / "cli.db", folder / "shape_000.off", "--force"});
  CHECK(good.exit_code == 0);
}

TEST_CASE("indexer: list, info and remove on an indexed collection", "[indexer]") {
  TempDir dir;
  const fs::path folder = dir.path() / "collection";
  isopart_test::write_test_collection(folder, 3, 1);
  isopart_test::write_text(folder / "manifest.json", R"({"shapes": [
      {"file": "shape_000.off", "name": "ball_a", "label": "ball"},
      {"file": "shape_001.off", "label": "ball"},
      {"file": "shape_002.off", "name": "egg", "label": null}]})");
  const std::string db = dir / "collection.db";
  const auto indexed = isopart_test::run_isopart({"index", db, folder.string(), "--json"});
  REQUIRE(indexed.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(indexed.out);
  CHECK(summary["indexed"] == 3);
  CHECK(summary["failed"] == 0);
  CHECK(summary["files"].size() == 3);
  CHECK(summary["files"][0]["seconds"].contains("describe"));

  const auto listed = isopart_test::run_isopart({"list", db, "--json"});
  REQUIRE(listed.exit_code == 0);
  const nlohmann::json shapes = nlohmann::json::parse(listed.out);
  REQUIRE(shapes.size() == 3);
  CHECK(shapes[0]["name"] == "ball_a");
  CHECK(shapes[0]["label"] == "ball");
  CHECK(shapes[0]["vertices"] == 42);
  CHECK(shapes[1]["name"] == "egg");
  CHECK(shapes[1]["label"] == "");
  CHECK(shapes[2]["name"] == "shape_001");

  const auto table = isopart_test::run_isopart({"list", db});
  CHECK(table.exit_code == 0);
  CHECK_THAT(table.out, Catch::Contains("ball_a") && Catch::Contains("vertices"));

  const auto info = isopart_test::run_isopart({"info", db, "--json"});
  REQUIRE(info.exit_code == 0);
  const nlohmann::json stats = nlohmann::json::parse(info.out);
  CHECK(stats["shapes"] == 3);
  CHECK(stats["schema_version"] == latest_schema_version());
  CHECK(stats["labels"]["ball"] == 2);
  CHECK(stats["unlabelled"] == 1);
  CHECK(stats["last_run"]["indexed"] == 3);
  CHECK(stats["bytes"]["geodesic_matrices"] > 0);
  CHECK(isopart_test::run_isopart({"info", db}).exit_code == 0);

  const auto removed = isopart_test::run_isopart({"remove", db, "egg"});
  CHECK(removed.exit_code == 0);
  const auto missing = isopart_test::run_isopart({"remove", db, "egg"});
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.err, Catch::Contains("no shape named 'egg'"));
  CHECK(Store::open(db).shape_count() == 2);

  CHECK(isopart_test::run_isopart({"info", dir / "absent.db"}).exit_code == 1);
  CHECK_FALSE(fs::exists(dir / "absent.db"));
}

TEST_CASE("indexer: a malformed manifest is reported", "[indexer]") {
  TempDir dir;
  isopart_test::write_text(dir / "manifest.json", R"({"shapes": [{"name": "no file"}]})");
  CHECK_THROWS_WITH(read_listed_shapes(dir / "manifest.json"), Catch::Contains("no \"file\""));
  isopart_test::write_text(dir / "manifest.json", "{not json");
  const std::vector<std::string> paths = {dir.path().string()};
  const Discovery found = discover_mesh_files(paths, std::nullopt);
  CHECK(found.entries.empty());
  REQUIRE(found.errors.size() == 1);
  CHECK_THAT(found.errors[0], Catch::Contains("manifest.json"));
}

TEST_CASE("indexer: a hand-written manifest is listed, though no complete collection",
          "[indexer]") {
  TempDir dir;
  const fs::path file = dir.path() / "manifest.json";
  isopart_test::write_text(file, R"({"shapes": [{"file": "a.off", "label": null}]})");
  const std::vector<ListedShape> listed = read_listed_shapes(file);
  REQUIRE(listed.size() == 1);
  CHECK(listed[0].file == "a.off");
  CHECK_FALSE(listed[0].name);
  CHECK_FALSE(listed[0].label);
  CHECK(listed[0].kind.empty());
  CHECK_THROWS_WITH(read_manifest(file),
                    Catch::StartsWith(file.string() + ": ") && Catch::Contains("no \"name\""));
  isopart_test::write_text(
      file, R"({"shapes": [{"file": "a.off", "name": "a", "label": "x", "kind": "odd"}]})");
  CHECK(read_listed_shapes(file)[0].kind == "odd");
  CHECK_THROWS_WITH(read_manifest(file), Catch::StartsWith(file.string() + ": ") &&
                                             Catch::Contains("unknown kind 'odd'"));
}

TEST_CASE("indexer: the progress line shows done/total, rate and ETA", "[indexer]") {
  CHECK(format_duration(7) == "0:07");
  CHECK(format_duration(754) == "12:34");
  CHECK(format_duration(3723) == "1:02:03");
  const std::string line = format_progress_line({50, 200, 10.0}, 20);
  CHECK(line == "[#####...............]  50/200  5.0 shapes/s  ETA 0:30");
  CHECK_THAT(format_progress_line({0, 10, 0.0}, 10), Catch::Contains("ETA -:--"));
}

TEST_CASE("indexer: the stored record is the descriptor of the file", "[indexer]") {
  TempDir dir;
  const fs::path file = dir.path() / "ellipsoid.off";
  isopart::write_off(isopart_test::stretched(isopart::icosphere(2), {1.5, 1, 0.6}), file.string());
  Store store = Store::open(dir / "shapes.db");
  const std::vector<std::string> paths = {file.string()};
  REQUIRE(index_paths(store, paths, std::string("egg"), {}).indexed == 1);

  const ShapeDescriptor expected = describe_shape(load_mesh(file.string()).mesh, {});
  const StoredShape stored = *store.get("ellipsoid");
  CHECK(stored.label == "egg");
  CHECK(stored.source_path == fs::absolute(file).lexically_normal().string());
  CHECK(stored.file_size == static_cast<std::int64_t>(fs::file_size(file)));
  CHECK(stored.content_hash.starts_with("fnv1a64:"));
  CHECK(stored.content_hash.size() == 8 + 16);
  const ShapeDescriptor& d = stored.descriptor;
  CHECK(d.vertex_count == expected.vertex_count);
  CHECK(d.face_count == expected.face_count);
  CHECK(isopart_test::same_bits(d.area, expected.area));
  CHECK(d.samples.vertices == expected.samples.vertices);
  CHECK(d.sample_file_vertex_ids == expected.sample_file_vertex_ids);
  const ShapeDescriptor rounded = isopart_test::at_store_precision(expected);
  CHECK(isopart_test::same_bits(d.samples.insertion_radii, rounded.samples.insertion_radii));
  CHECK(isopart_test::same_bits(d.sample_positions, rounded.sample_positions));
  CHECK(isopart_test::same_bits(d.sample_normals, rounded.sample_normals));
  CHECK(isopart_test::same_bits(d.samples.geodesics, rounded.samples.geodesics));
  CHECK(d.samples.prefix_with_radius(expected.dense_radius()) ==
        expected.samples.prefix_with_radius(expected.dense_radius()));
}
