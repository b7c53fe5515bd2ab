// Sharded collections (issue 16): the manifest, shard assignment, indexing into shards by
// one process and by several ranks, and the sharded query against a single database
// holding the same shapes, in one process and (when built with MPI) under mpirun with 2
// and 4 ranks, killed mid-index and completed by a rerun.
#include <signal.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <thread>

#include "query_run.hpp"
#include "ranking.hpp"
#include "shard_manifest.hpp"
#include "sharded_index.hpp"
#include "sharded_query.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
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
    CHECK(a.hits[r].refined == b.hits[r].refined);
    if (a.hits[r].refined && b.hits[r].refined) {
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
  params.refine = 3;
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
    const std::vector<std::string> query = {"--top",          "10",      "--refine", "4", "-j1",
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
