// Sharded collections (issue 16): the manifest, shard assignment, indexing into shards by
// one process and by several ranks, and the sharded query against a single database
// holding the same shapes, in one process and (when built with MPI) under mpirun with 2
// and 4 ranks, killed mid-index and completed by a rerun; collections whose shards, count,
// parameters or placement would make a query's answer differ from one database's, refused
// by the query and reported by `isopart check --shards`.
#include <signal.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "query_run.hpp"
#include "ranking.hpp"
#include "shard_checks.hpp"
#include "shard_manifest.hpp"
#include "sharded_index.hpp"
#include "sharded_query.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using isopart_test::run_isopart;
using isopart_test::TempDir;

namespace {

// `count` distinct small shapes: icospheres stretched along all three axes and bumped, so
// that their extremities and geodesics differ from shape to shape.
void write_varied_collection(const std::filesystem::path& folder, int count, unsigned seed) {
  std::filesystem::create_directories(folder);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> stretch(0.6, 1.6), bump(-0.08, 0.08);
  const Mesh sphere = icosphere(2);
  for (int k = 0; k < count; ++k) {
    Mesh mesh = isopart_test::stretched(sphere, {stretch(rng), stretch(rng), stretch(rng)});
    for (auto& p : mesh.positions) p *= 1.0 + bump(rng);
    char name[32];
    std::snprintf(name, sizeof name, "shape_%03d.off", k);
    write_off(mesh, (folder / name).string());
  }
}

std::map<std::string, int> names_by_shard(const std::filesystem::path& directory) {
  const ShardManifest manifest = read_shard_manifest(directory);
  std::map<std::string, int> shard_of_name;
  for (int s = 0; s < manifest.shard_count(); ++s) {
    Store store = Store::open((directory / manifest.shards[s]).string(),
                              {.create_if_missing = false, .read_only = true});
    for (const ShapeSummary& shape : store.list()) {
      CHECK(shard_of_name.count(shape.name) == 0);  // never in two shards
      shard_of_name[shape.name] = s;
    }
  }
  return shard_of_name;
}

// The hits of two queries agree bit for bit: names, order, both stages' scores and maps.
void check_same_hits(const QueryResult& a, const QueryResult& b) {
  REQUIRE(a.hits.size() == b.hits.size());
  for (std::size_t r = 0; r < a.hits.size(); ++r) {
    INFO("rank " << r + 1 << ": " << a.hits[r].name << " / " << b.hits[r].name);
    CHECK(a.hits[r].name == b.hits[r].name);
    CHECK(isopart_test::same_bits(a.hits[r].search_distortion, b.hits[r].search_distortion));
    CHECK(a.hits[r].best.target_of == b.hits[r].best.target_of);
    CHECK(isopart_test::same_bits(a.hits[r].kappa, b.hits[r].kappa));
    CHECK(a.hits[r].matched == b.hits[r].matched);
    if (a.hits[r].matched && b.hits[r].matched) {
      CHECK(isopart_test::same_bits(a.hits[r].stage2_score, b.hits[r].stage2_score));
      CHECK(a.hits[r].match.dense().pairs == b.hits[r].match.dense().pairs);
      CHECK(a.hits[r].source_path == b.hits[r].source_path);
    }
  }
}

}  // namespace

TEST_CASE("shard manifest: written, read back, malformed ones named", "[sharding]") {
  TempDir dir;
  SharedIndexingParameters parameters{"heat", 32, 400, 0.17, 0.8, 2};
  write_shard_manifest(new_shard_manifest(3, parameters), dir.path());
  const ShardManifest back = read_shard_manifest(dir.path());
  CHECK(back.shards == std::vector<std::string>{"shard_000.db", "shard_001.db", "shard_002.db"});
  CHECK(back.parameters == parameters);

  const auto manifest_path = dir.path() / shard_manifest_file;
  for (const std::string& text :
       {std::string("{"), std::string(R"({"format": "other", "version": 1})"),
        std::string(R"({"format": "isopart-shards", "version": 1, "shards": ["../x.db"],
                       "parameters": {}})"),
        std::string(R"({"format": "isopart-shards", "version": 1, "shards": ["a.db", "a.db"],
                       "parameters": {}})")}) {
    isopart_test::write_text(manifest_path, text);
    CHECK_THROWS_WITH(read_shard_manifest(dir.path()),
                      Catch::Contains(manifest_path.string() + ": malformed"));
  }
  CHECK_THROWS_WITH(read_shard_manifest(dir.path() / "nothing"), Catch::Contains("cannot read"));
}

TEST_CASE("stage 1 with an external bound: two halves merged equal one scan", "[sharding]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coordinate(0, 1);
  std::vector<ExtremityBlock> blocks(200);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    std::vector<Eigen::Vector3d> p(10);
    for (auto& x : p) x = {coordinate(rng), coordinate(rng), coordinate(rng)};
    blocks[b].name = "shape" + std::to_string(b);
    blocks[b].geodesics.resize(10, 10);
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) blocks[b].geodesics(i, j) = (p[i] - p[j]).norm();
  }
  const Eigen::MatrixXd query = blocks[77].geodesics.topLeftCorner(5, 5) * 0.5;
  RankingParams params;
  params.top = 12;
  const std::vector<RankedShape> whole = rank_shapes(query, blocks, params);

  // One "rank" scans the even shapes, the other the odd ones bounded by the first's k-th.
  std::vector<ExtremityBlock> even, odd;
  for (std::size_t b = 0; b < blocks.size(); ++b) (b % 2 ? odd : even).push_back(blocks[b]);
  ExternalBound first, second;
  params.external = &first;
  const std::vector<RankedShape> even_hits = rank_shapes(query, even, params);
  CHECK(first.own.load() == even_hits.back().best.distortion);  // published as it tightened
  second.outside = first.own.load();
  params.external = &second;
  RankingStats stats;
  const std::vector<RankedShape> odd_hits = rank_shapes(query, odd, params, &stats);
  CHECK(stats.shapes_abandoned > 0);  // the outside bound pruned

  std::vector<std::pair<double, std::string>> merged, expected;
  for (const RankedShape& h : even_hits) merged.emplace_back(h.best.distortion, even[h.block].name);
  for (const RankedShape& h : odd_hits) merged.emplace_back(h.best.distortion, odd[h.block].name);
  std::sort(merged.begin(), merged.end());
  merged.resize(params.top);
  for (const RankedShape& h : whole) expected.emplace_back(h.best.distortion, blocks[h.block].name);
  CHECK(merged == expected);
}

TEST_CASE("sharded index: each shape in the shard its name hashes to, reruns skip, ranks agree",
          "[sharding][indexer]") {
  TempDir dir;
  const std::string folder = dir / "collection";
  write_varied_collection(folder, 30, 1);
  const std::vector<std::string> paths = {folder};
  IndexOptions options;
  options.threads = 2;

  // One process.
  const std::filesystem::path one = dir.path() / "one";
  const ShardManifest manifest = create_or_open_sharded_collection(one, options.params, 4);
  CHECK(manifest.shard_count() == 4);
  IndexSummary summary = index_sharded(one, manifest, paths, std::nullopt, options, {0, 1});
  CHECK(summary.indexed == 30);
  const std::map<std::string, int> placed = names_by_shard(one);
  CHECK(placed.size() == 30);
  std::set<int> used;
  for (const auto& [name, shard] : placed) {
    CHECK(shard == shard_of(name, 4));
    used.insert(shard);
  }
  CHECK(used.size() == 4);  // 30 names spread over all 4 shards
  summary = index_sharded(one, manifest, paths, std::nullopt, options, {0, 1});
  CHECK(summary.skipped == 30);
  CHECK(summary.indexed == 0);

  // Three "ranks" one after the other: the same shards, each shape indexed once.
  const std::filesystem::path three = dir.path() / "three";
  const ShardManifest same = create_or_open_sharded_collection(three, options.params, 4);
  int indexed = 0;
  for (int rank = 0; rank < 3; ++rank)
    indexed += index_sharded(three, same, paths, std::nullopt, options, {rank, 3}).indexed;
  CHECK(indexed == 30);
  CHECK(names_by_shard(three) == placed);

  // Each shard is an ordinary database; other parameters are refused with the file named.
  Store shard = Store::open((one / manifest.shards[0]).string());
  CHECK(shard.integrity_check() == "ok");
  DescriptorParams other = options.params;
  other.max_samples = 300;
  CHECK_THROWS_WITH(
      create_or_open_sharded_collection(one, other, 4),
      Catch::Contains((one / "shards.json").string()) && Catch::Contains("--max-samples 400"));
}

TEST_CASE("sharded query in one process: the hits of one database holding every shape",
          "[sharding][query]") {
  TempDir dir;
  const std::string folder = dir / "collection";
  write_varied_collection(folder, 40, 2);
  const std::vector<std::string> paths = {folder};
  IndexOptions options;
  options.threads = 2;
  Store single = Store::open(dir / "single.db");
  REQUIRE(index_paths(single, paths, std::nullopt, options).indexed == 40);
  const std::filesystem::path sharded = dir.path() / "sharded";
  const ShardManifest manifest = create_or_open_sharded_collection(sharded, options.params, 5);
  REQUIRE(index_sharded(sharded, manifest, paths, std::nullopt, options, {0, 1}).indexed == 40);

  QueryParams params;
  params.top = 8;
  params.survivors = 3;
  params.threads = 2;
  const std::string scan = folder + "/shape_017.off";
  const QueryResult expected = run_query(single, scan, params);
  LocalGroup alone;
  const ShardedQueryResult got = run_sharded_query(sharded, scan, params, alone);
  CHECK(got.result.stored_shapes == 40);
  CHECK(got.stats.shards == 5);
  REQUIRE(expected.hits.size() == 8);
  CHECK(expected.hits[0].name == "shape_017");
  check_same_hits(expected, got.result);

  CHECK_THROWS_WITH(run_sharded_query(dir.path() / "nowhere", scan, params, alone),
                    Catch::Contains("shards.json: cannot read"));
  CHECK_THROWS_WITH(run_sharded_query(sharded, dir / "missing.off", params, alone),
                    Catch::Contains("missing.off"));
}

TEST_CASE("shard manifest: the shard count is recorded; older manifests without it still read",
          "[sharding]") {
  TempDir dir;
  const SharedIndexingParameters parameters{"heat", 32, 400, 0.17, 0.8, 2};
  write_shard_manifest(new_shard_manifest(3, parameters), dir.path());
  const auto manifest_path = dir.path() / shard_manifest_file;
  CHECK(nlohmann::json::parse(isopart_test::read_text(manifest_path))["shard_count"] == 3);
  CHECK(read_shard_manifest(dir.path()).recorded_shard_count == 3);

  nlohmann::json older = nlohmann::json::parse(isopart_test::read_text(manifest_path));
  older.erase("shard_count");
  isopart_test::write_text(manifest_path, older.dump());
  const ShardManifest old = read_shard_manifest(dir.path());
  CHECK_FALSE(old.recorded_shard_count);
  CHECK(old.shard_count() == 3);
  CHECK(placement_shard_count(old) == 3);

  for (const std::string bad : {"0", "-2", "\"three\""}) {
    older["shard_count"] = nlohmann::json::parse(bad);
    CHECK_THROWS_WITH(shard_manifest_from_text(older.dump(), manifest_path),
                      Catch::Contains(manifest_path.string() + ": malformed"));
  }
  CHECK_THROWS_WITH(shard_manifest_from_text("[1, 2]", manifest_path),
                    Catch::Contains("malformed"));
}

namespace {

// A collection of `count` shapes in `shards` shards, indexed by one process.
ShardManifest sharded_collection(const std::filesystem::path& sharded, const std::string& folder,
                                 int count, int shards) {
  write_varied_collection(folder, count, 3);
  IndexOptions options;
  options.threads = 2;
  const ShardManifest manifest = create_or_open_sharded_collection(sharded, options.params, shards);
  const std::vector<std::string> paths = {folder};
  REQUIRE(index_sharded(sharded, manifest, paths, std::nullopt, options, {0, 1}).indexed == count);
  return manifest;
}

// The message a sharded query in one process refuses with; empty when it answers.
std::string sharded_query_refusal(const std::filesystem::path& sharded, const std::string& scan) {
  QueryParams params;
  params.top = 3;
  params.survivors = 1;
  LocalGroup alone;
  try {
    run_sharded_query(sharded, scan, params, alone);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

// The lines of a text.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

TEST_CASE("a sharded collection is checked when opened: a dropped, missing or extra shard",
          "[sharding][query][cli]") {
  TempDir dir;
  const std::string folder = dir / "collection";
  const std::filesystem::path sharded = dir.path() / "sharded";
  const ShardManifest manifest = sharded_collection(sharded, folder, 12, 3);
  const std::string scan = folder + "/shape_004.off";
  const auto manifest_path = sharded / shard_manifest_file;
  const std::string original = isopart_test::read_text(manifest_path);
  REQUIRE(sharded_query_refusal(sharded, scan).empty());
  const auto sound = run_isopart({"check", "--shards", sharded.string()});
  CHECK(sound.exit_code == 0);
  CHECK_THAT(sound.out, Catch::Contains("ok (3 shards, 12 shapes"));

  // The last entry dropped: the query answered from the first two shards before.
  nlohmann::json dropped = nlohmann::json::parse(original);
  dropped["shards"].erase(2);
  isopart_test::write_text(manifest_path, dropped.dump());
  CHECK_THAT(
      sharded_query_refusal(sharded, scan),
      Catch::Contains("records 3 shards but lists 2") && Catch::Contains("isopart check --shards"));
  const auto cli = run_isopart({"query", "--shards", sharded.string(), scan});
  CHECK(cli.exit_code == 1);
  CHECK(lines_of(cli.err).size() == 1);
  CHECK_THAT(cli.err, Catch::Contains("records 3 shards but lists 2"));
  CHECK_THROWS_WITH(create_or_open_sharded_collection(sharded, IndexOptions{}.params, 3),
                    Catch::Contains("records 3 shards but lists 2"));  // index refuses too
  auto checked = run_isopart({"check", "--shards", sharded.string()});
  CHECK(checked.exit_code == 1);
  CHECK_THAT(checked.err, Catch::Contains("records 3 shards but lists 2") &&
                              Catch::Contains("shard_002.db: a database in the collection's "
                                              "folder that shards.json does not list"));

  // The same in a manifest written before the count was recorded: the extra database, and
  // the shapes whose names hash to another shard among two.
  dropped.erase("shard_count");
  isopart_test::write_text(manifest_path, dropped.dump());
  CHECK_THAT(sharded_query_refusal(sharded, scan), Catch::Contains("does not list"));
  checked = run_isopart({"check", "--shards", sharded.string()});
  CHECK(checked.exit_code == 1);
  CHECK_THAT(checked.out, Catch::Contains("the shard count is not recorded"));
  CHECK_THAT(checked.err, Catch::Contains("by its name's hash"));

  // An old manifest of a sound collection: read, checked, the count said to be unrecorded.
  nlohmann::json old = nlohmann::json::parse(original);
  old.erase("shard_count");
  isopart_test::write_text(manifest_path, old.dump());
  CHECK(sharded_query_refusal(sharded, scan).empty());
  checked = run_isopart({"check", "--shards", sharded.string()});
  CHECK(checked.exit_code == 0);
  CHECK_THAT(checked.out, Catch::Contains("not recorded") && Catch::Contains("ok (3 shards"));

  // A shard missing from the folder, then an extra database beside the listed ones.
  isopart_test::write_text(manifest_path, original);
  std::filesystem::rename(sharded / manifest.shards[1], dir.path() / "away.db");
  CHECK_THAT(sharded_query_refusal(sharded, scan),
             Catch::Contains("shard_001.db: listed in shards.json but missing"));
  std::filesystem::rename(dir.path() / "away.db", sharded / manifest.shards[1]);
  std::filesystem::copy_file(sharded / manifest.shards[1], sharded / "shard_003.db");
  CHECK_THAT(sharded_query_refusal(sharded, scan), Catch::Contains("shard_003.db: a database"));
  std::filesystem::remove(sharded / "shard_003.db");
  CHECK(sharded_query_refusal(sharded, scan).empty());
}

TEST_CASE("a sharded collection is checked when opened: other parameters, names in two shards",
          "[sharding][query][cli]") {
  TempDir dir;
  const std::string folder = dir / "collection";
  const std::filesystem::path sharded = dir.path() / "sharded";
  const ShardManifest manifest = sharded_collection(sharded, folder, 12, 3);
  const std::string scan = folder + "/shape_004.off";

  // One shape of shard 0 described again with Dijkstra geodesics, straight into its shard.
  std::string victim;
  for (int k = 0; k < 12 && victim.empty(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "shape_%03d", k);
    if (shard_of(name, 3) == 0) victim = name;
  }
  REQUIRE(!victim.empty());
  const std::string shard0 = (sharded / manifest.shards[0]).string();
  REQUIRE(run_isopart({"index", shard0, folder + "/" + victim + ".off", "--geodesics", "dijkstra",
                       "--force", "--quiet"})
              .exit_code == 0);
  const std::string refusal = sharded_query_refusal(sharded, scan);
  CHECK_THAT(refusal, Catch::Contains(shard0 + ": 1 shape described with dijkstra geodesics") &&
                          Catch::Contains("not with the collection's heat geodesics"));
  auto checked = run_isopart({"check", "--shards", sharded.string()});
  CHECK(checked.exit_code == 1);
  CHECK_THAT(checked.err, Catch::Contains("1 shape described with dijkstra"));
  // The cure named: that shape described again with the collection's parameters.
  REQUIRE(run_isopart({"index", "--shards", sharded.string(), folder, "--force", "--quiet"})
              .exit_code == 0);
  CHECK(sharded_query_refusal(sharded, scan).empty());

  // Shard 1 copied over shard 2: every shape of shard 1 is then in two shards.
  const std::size_t in_shard_1 = Store::open((sharded / manifest.shards[1]).string()).shape_count();
  REQUIRE(in_shard_1 > 0);
  std::filesystem::copy_file(sharded / manifest.shards[1], sharded / manifest.shards[2],
                             std::filesystem::copy_options::overwrite_existing);
  CHECK_THAT(sharded_query_refusal(sharded, scan),
             Catch::Contains("shard_002.db: shape 'shape_") &&
                 Catch::Contains("belongs in shard_001.db by its name's hash"));
  const auto reindexed = run_isopart({"index", "--shards", sharded.string(), folder, "--quiet"});
  CHECK(reindexed.exit_code == 1);  // it skipped every file before, as stored
  CHECK_THAT(reindexed.err,
             Catch::Contains("belongs in shard_001.db") && Catch::Contains("nothing indexed"));
  checked = run_isopart({"check", "--shards", sharded.string()});
  CHECK(checked.exit_code == 1);
  std::size_t in_two = 0;
  for (const std::string& line : lines_of(checked.err))
    if (line.find("is in 2 shards: shard_001.db and shard_002.db") != std::string::npos) ++in_two;
  CHECK(in_two == in_shard_1);
  const auto json = run_isopart({"check", "--shards", sharded.string(), "--json"});
  CHECK(json.exit_code == 1);
  const nlohmann::json report = nlohmann::json::parse(json.out);
  CHECK(report["ok"] == false);
  CHECK(report["shard_count_recorded"] == 3);
  CHECK(report["problems"].size() == in_shard_1);
}

TEST_CASE("a single database with mixed parameter sets is refused by query and reported by check",
          "[query][cli]") {
  TempDir dir;
  const std::string folder = dir / "collection";
  isopart_test::write_test_collection(folder, 4);
  const std::string db = dir / "shapes.db";
  REQUIRE(run_isopart({"index", db, folder, "--quiet"}).exit_code == 0);
  const std::string scan = folder + "/shape_001.off";
  REQUIRE(run_isopart({"query", db, scan, "--top", "2", "--survivors", "1"}).exit_code == 0);
  REQUIRE(run_isopart({"check", db}).exit_code == 0);

  REQUIRE(run_isopart({"index", db, folder + "/shape_002.off", "--geodesics", "dijkstra", "--force",
                       "--quiet"})
              .exit_code == 0);
  const auto refused = run_isopart({"query", db, scan, "--top", "2", "--survivors", "1"});
  CHECK(refused.exit_code == 1);
  CHECK(refused.out.empty());
  CHECK(lines_of(refused.err).size() == 1);
  CHECK_THAT(refused.err, Catch::Contains(db + ": shapes described with 2 parameter sets") &&
                              Catch::Contains("3 shapes with heat geodesics") &&
                              Catch::Contains("1 shape with dijkstra geodesics") &&
                              Catch::Contains("isopart index --force " + db));
  const auto checked = run_isopart({"check", db});
  CHECK(checked.exit_code == 1);
  CHECK_THAT(checked.err, Catch::Contains("2 parameter sets"));

  REQUIRE(run_isopart({"index", db, folder, "--force", "--quiet"}).exit_code == 0);
  CHECK(run_isopart({"query", db, scan, "--top", "2", "--survivors", "1"}).exit_code == 0);
  CHECK(run_isopart({"check", db}).exit_code == 0);
}

#ifdef ISOPART_MPIEXEC
namespace {

// mpirun with the flags this machine needs: root allowed, traffic on loopback and shared
// memory only, more ranks than cores allowed. In a sanitizer build the ranks run without
// leak checking: Open MPI's components, unloaded by MPI_Finalize, leave allocations that
// LeakSanitizer reports and cannot name (so no suppression reaches them); the address
// and undefined-behaviour checks stay on.
std::vector<std::string> mpirun(int ranks, std::vector<std::string> arguments) {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  std::vector<std::string> command = {
      ISOPART_MPIEXEC, "-np", std::to_string(ranks), "--oversubscribe",
      // clang-format off
      "--mca", "btl", "self,vader",
      "--mca", "oob_tcp_if_include", "lo",
      "--mca", "btl_vader_single_copy_mechanism", "none",
      "-x", "ASAN_OPTIONS=detect_leaks=0",
      // clang-format on
      ISOPART_BINARY};
  command.insert(command.end(), arguments.begin(), arguments.end());
  return command;
}

// A query's JSON hits without their timings.
nlohmann::json hits_of(const std::string& json_text) {
  nlohmann::json hits = nlohmann::json::parse(json_text).at("hits");
  for (nlohmann::json& hit : hits) hit.erase("seconds");
  return hits;
}

std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> children;
  std::ifstream in("/proc/" + std::to_string(parent) + "/task/" + std::to_string(parent) +
                   "/children");
  for (pid_t child; in >> child;) children.push_back(child);
  return children;
}

}  // namespace

TEST_CASE("mpirun: 2 and 4 ranks index and query shards as one database would", "[sharding][mpi]") {
  TempDir dir;
  const std::string folder = dir / "collection";
  write_varied_collection(folder, 48, 3);
  const std::string single = dir / "single.db";
  REQUIRE(isopart_test::run_isopart({"index", single, folder, "-q", "-j2"}).exit_code == 0);
  const std::string shards = dir / "shards";
  const isopart_test::ProcessResult indexed = isopart_test::run_command(
      mpirun(2, {"index", "--shards", shards, "--shard-count", "6", folder, "--json", "-j1"}));
  INFO(indexed.err);
  REQUIRE(indexed.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(indexed.out);
  CHECK(summary["indexed"] == 48);
  CHECK(summary["ranks"] == 2);
  CHECK(names_by_shard(shards).size() == 48);

  const std::string scan = folder + "/shape_031.off";
  // Survivors by both rankings (no bound to share: each rank's own top k by each score is
  // enough), and by distortion alone (the bound exchanged while the ranks scan).
  for (const std::string selection : {"both", "distortion"}) {
    const std::vector<std::string> query = {"--top",          "10",      "--survivors", "4", "-j1",
                                            "--survivors-by", selection, "--json"};
    std::vector<std::string> single_query = {"query", single, scan};
    single_query.insert(single_query.end(), query.begin(), query.end());
    const isopart_test::ProcessResult expected = isopart_test::run_isopart(single_query);
    REQUIRE(expected.exit_code == 0);
    const nlohmann::json expected_hits = hits_of(expected.out);
    CHECK(expected_hits.size() == 10);
    CHECK(expected_hits[0]["name"] == "shape_031");
    for (int ranks : {2, 4}) {
      std::vector<std::string> sharded_query = {"query", "--shards", shards, scan};
      sharded_query.insert(sharded_query.end(), query.begin(), query.end());
      const isopart_test::ProcessResult got =
          isopart_test::run_command(mpirun(ranks, sharded_query));
      INFO(selection << ", " << ranks << " ranks: " << got.err);
      REQUIRE(got.exit_code == 0);
      CHECK(hits_of(got.out) == expected_hits);
      const nlohmann::json stats = nlohmann::json::parse(got.out).at("sharded");
      CHECK(stats["ranks"] == ranks);
      if (selection == "distortion")
        CHECK(stats["bound_exchanges"].get<int>() >= 1);
      else
        CHECK(stats["bound_exchanges"].get<int>() == 0);
    }
  }
  // A bad scan: one line from rank 0, every rank ends.
  const isopart_test::ProcessResult bad =
      isopart_test::run_command(mpirun(2, {"query", "--shards", shards, dir / "missing.off"}));
  CHECK(bad.exit_code != 0);
  CHECK_THAT(bad.err, Catch::Contains("missing.off"));
}

TEST_CASE("mpirun: a rank killed mid-index loses nothing committed, a rerun completes",
          "[sharding][mpi][kill]") {
  constexpr int total = 120;
  TempDir dir;
  const std::string folder = dir / "collection";
  isopart_test::write_test_collection(folder, total);
  const std::string shards = dir / "shards";
  // The collection exists before the run, so that polling never races its creation.
  create_or_open_sharded_collection(shards, DescriptorParams{}, 4);
  const pid_t launcher = isopart_test::spawn_command(
      mpirun(2, {"index", "--shards", shards, folder, "-j1"}), dir / "out", dir / "err");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int stored = 0;
  while (std::chrono::steady_clock::now() < deadline && stored < 6) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    stored = static_cast<int>(names_by_shard(shards).size());
  }
  // mpirun's children are the ranks (Open MPI 4 starts them directly on one machine).
  std::vector<pid_t> ranks = children_of(launcher);
  REQUIRE(!ranks.empty());
  REQUIRE(kill(ranks.back(), SIGKILL) == 0);
  int status = 0;
  REQUIRE(waitpid(launcher, &status, 0) == launcher);
  INFO("stderr of the killed run: " << isopart_test::read_text(dir / "err"));
  CHECK(!(WIFEXITED(status) && WEXITSTATUS(status) == 0));

  const ShardManifest manifest = read_shard_manifest(shards);
  for (const std::string& shard : manifest.shards) {
    Store store = Store::open((std::filesystem::path(shards) / shard).string());
    CHECK(store.integrity_check() == "ok");
    CHECK(store.check().empty());
  }
  const int after_kill = static_cast<int>(names_by_shard(shards).size());
  CHECK(after_kill >= stored);
  CHECK(after_kill < total);

  const isopart_test::ProcessResult rerun =
      isopart_test::run_command(mpirun(2, {"index", "--shards", shards, folder, "--json", "-j1"}));
  INFO(rerun.err);
  REQUIRE(rerun.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(rerun.out);
  CHECK(summary["skipped"] == after_kill);
  CHECK(summary["indexed"] == total - after_kill);
  CHECK(names_by_shard(shards).size() == total);
}
#endif
