// The ranking scan and `isopart query`: bounded ranking == exhaustive ranking, complete
// JSON, clear errors for bad input.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <random>

#include "ranking.hpp"
#include "synth_collection.hpp"
#include "test_indexer_support.hpp"
#include "test_random_metric.hpp"

using namespace isopart;
using isopart_test::random_metric;
using isopart_test::run_isopart;
using isopart_test::TempDir;

TEST_CASE("the bounded ranking equals the exhaustive ranking", "[query][slow]") {
  std::mt19937 rng(5);
  std::vector<ExtremityBlock> blocks(120);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    blocks[b].name = "shape" + std::to_string(b);
    blocks[b].geodesics = random_metric(b % 7 == 0 ? 8 : 10, rng);  // some store fewer
  }
  blocks[17].geodesics = blocks[3].geodesics;                              // a tie, broken by name
  Eigen::MatrixXd query = blocks[42].geodesics.topLeftCorner(5, 5) * 0.3;  // a planted hit
  for (int top : {1, 5, 40})
    for (int threads : {1, 2}) {
      RankingParams params;
      params.top = top;
      params.threads = threads;
      RankingStats fast_stats, slow_stats;
      const auto fast = rank_shapes(query, blocks, params, &fast_stats);
      params.exhaustive = true;
      const auto slow = rank_shapes(query, blocks, params, &slow_stats);
      REQUIRE(fast.size() == slow.size());
      REQUIRE(static_cast<int>(fast.size()) == top);
      for (std::size_t r = 0; r < fast.size(); ++r) {
        CHECK(fast[r].block == slow[r].block);
        CHECK(fast[r].best.distortion == slow[r].best.distortion);
        CHECK(fast[r].best.target_of == slow[r].best.target_of);
      }
      CHECK(blocks[fast[0].block].name == "shape42");
      CHECK(fast_stats.complete_maps_scored < slow_stats.complete_maps_scored);
    }
  RankingParams limited;
  limited.max_distortion = 0.05;
  for (const auto& hit : rank_shapes(query, blocks, limited)) CHECK(hit.best.distortion <= 0.05);
}

TEST_CASE("isopart query ranks a synthetic collection like --exhaustive, in full JSON",
          "[query][slow]") {
  TempDir dir;
  synth::SynthOptions options;
  options.classes = {"human", "wolf"};
  options.poses = 2;
  options.partials = 1;
  options.vertices = 1500;
  options.partials_from_unstored_poses = true;
  const Manifest manifest = synth::generate_collection(options, dir.path());
  std::vector<std::string> index_args = {"index", dir / "db.sqlite", "-j", "2", "--json"};
  std::vector<std::string> partials;
  for (const auto& shape : manifest.shapes)
    (shape.kind == "complete" ? index_args : partials).push_back(dir / shape.file);
  REQUIRE(run_isopart(index_args).exit_code == 0);

  for (const std::string& scan : partials) {
    const auto fast = run_isopart({"query", dir / "db.sqlite", scan, "--json", "--top", "4"});
    const auto slow =
        run_isopart({"query", dir / "db.sqlite", scan, "--json", "--top", "4", "--exhaustive"});
    REQUIRE(fast.exit_code == 0);
    REQUIRE(slow.exit_code == 0);
    const auto a = nlohmann::json::parse(fast.out), b = nlohmann::json::parse(slow.out);
    REQUIRE(a["hits"].size() == 4);
    REQUIRE(a["hits"].size() == b["hits"].size());
    for (std::size_t r = 0; r < a["hits"].size(); ++r) {
      CHECK(a["hits"][r]["name"] == b["hits"][r]["name"]);
      CHECK(a["hits"][r]["search_distortion"] == b["hits"][r]["search_distortion"]);
    }
    for (const auto& key : {"preparation", "ranking_read", "ranking_search", "stage2"})
      CHECK(a["timings"][key].is_number());
    int matched = 0;
    for (const auto& hit : a["hits"]) {
      for (const auto& key : {"name", "label", "search_distortion", "kappa"})
        CHECK(hit.contains(key));
      CHECK(hit["kappa"].get<double>() > 0);
      if (!hit["matched"].get<bool>()) continue;
      ++matched;
      CHECK(hit["dhat_iso"].is_number());
      CHECK(hit["verification_score"].get<double>() >= 0);
      CHECK(hit["verification_score"].get<double>() <= 1);
      CHECK(hit["sparse"].size() == 5);
      CHECK(hit["dense"].size() >= 5);
      for (const auto& pair : hit["dense"]) CHECK(pair.size() == 2);
    }
    CHECK(matched == 4);  // --survivors defaults to 20, more than the hits
    CHECK(a["survivors_matched"] == 4);
    // Stage 2 scores R survivors however few hits are reported: the one hit of --top 1
    // is the best of the R scored, the first hit of the longer list.
    const auto one = run_isopart({"query", dir / "db.sqlite", scan, "--json", "--top", "1"});
    REQUIRE(one.exit_code == 0);
    const auto c = nlohmann::json::parse(one.out);
    REQUIRE(c["hits"].size() == 1);
    CHECK(c["survivors_matched"] == 4);
    CHECK(c["hits"][0]["name"] == a["hits"][0]["name"]);
    const auto few =
        run_isopart({"query", dir / "db.sqlite", scan, "--json", "--top", "4", "--survivors", "2"});
    REQUIRE(few.exit_code == 0);
    CHECK(nlohmann::json::parse(few.out)["survivors_matched"] == 2);
    // --refine, the former name of --survivors, still sets R.
    const auto old_name =
        run_isopart({"query", dir / "db.sqlite", scan, "--json", "--top", "4", "--refine", "2"});
    REQUIRE(old_name.exit_code == 0);
    CHECK(nlohmann::json::parse(old_name.out)["survivors_matched"] == 2);
  }
  // --max-distortion bounds stage 1's D_iso; --max-score, its former name, still does.
  for (const std::string name : {"--max-distortion", "--max-score"}) {
    const auto bounded =
        run_isopart({"query", dir / "db.sqlite", partials.at(0), "--json", name, "0"});
    REQUIRE(bounded.exit_code == 0);
    CHECK(nlohmann::json::parse(bounded.out)["hits"].empty());
  }
  // The former names are hidden from --help, of query and of bench.
  for (const std::string command : {"query", "bench"}) {
    const auto help = run_isopart({command, "--help"});
    CHECK(help.out.find("--survivors") != std::string::npos);
    CHECK(help.out.find("--refine") == std::string::npos);
    CHECK(help.out.find("--max-score") == std::string::npos);
  }
}

TEST_CASE("isopart query says clearly what is wrong", "[query]") {
  TempDir dir;
  isopart::write_off(isopart::icosphere(2), dir / "ball.off");
  isopart_test::write_text(dir.path() / "broken.off", "OFF\n3 1 0\nnot numbers\n");
  isopart_test::write_text(dir.path() / "tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");

  const auto missing = run_isopart({"query", dir / "none.sqlite", dir / "ball.off"});
  CHECK(missing.exit_code != 0);
  CHECK_THAT(missing.err, Catch::Contains("none.sqlite"));

  REQUIRE(run_isopart({"index", dir / "empty.sqlite", dir / "ball.off", "--json"}).exit_code == 0);
  REQUIRE(run_isopart({"remove", dir / "empty.sqlite", "ball"}).exit_code == 0);
  const auto empty = run_isopart({"query", dir / "empty.sqlite", dir / "ball.off"});
  CHECK(empty.exit_code != 0);
  CHECK_THAT(empty.err, Catch::Contains("no shapes stored"));

  REQUIRE(run_isopart({"index", dir / "db.sqlite", dir / "ball.off", "--json"}).exit_code == 0);
  const auto broken = run_isopart({"query", dir / "db.sqlite", dir / "broken.off"});
  CHECK(broken.exit_code != 0);
  CHECK_THAT(broken.err, Catch::Contains("broken.off"));
  const auto tiny = run_isopart({"query", dir / "db.sqlite", dir / "tri.off"});
  CHECK(tiny.exit_code != 0);
  CHECK_THAT(tiny.err, Catch::Contains("tri.off") && Catch::Contains("too small"));
}
