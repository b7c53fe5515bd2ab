// isopart bench: the Table-1 summaries and the error curve on hand-made pair records, and
// the small default benchmark end to end (every report section, metrics consistent with
// the ranked lists, index reuse on a second run).
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "bench_report.hpp"
#include "bench_run.hpp"
#include "correspondence_evaluation.hpp"
#include "test_indexer_support.hpp"

using namespace isopart::bench;
using namespace isopart_test;

namespace {

MatchEvaluation evaluation(double sparse, double sparse_mirrored, double dense,
                           double dense_mirrored, double kappa, std::vector<double> errors = {}) {
  MatchEvaluation e;
  e.search_distortion = sparse / 2;
  e.dhat_iso = dense / 2;
  e.kappa = kappa;
  e.kappa_true = 1;
  e.d_grd_sparse = sparse;
  e.d_grd_sparse_mirrored = sparse_mirrored;
  e.d_grd_dense = dense;
  e.d_grd_dense_mirrored = dense_mirrored;
  e.dense_errors = std::move(errors);
  return e;
}

PairRecord record(const std::string& label, PairType type, MatchEvaluation d1) {
  PairRecord r;
  r.source = label + "_s";
  r.target = label + "_t";
  r.label = label;
  r.type = type;
  r.d2 = d1;
  r.d1 = std::move(d1);
  return r;
}

}  // namespace

TEST_CASE("Table-1 summaries count flips and leave flipped pairs out of the no-flip means") {
  const std::vector<PairRecord> pairs = {
      record("a", PairType::partial, evaluation(0.04, 0.30, 0.05, 0.20, 1.0)),  // right
      record("a", PairType::partial, evaluation(0.30, 0.05, 0.30, 0.10, 1.1)),  // flipped
      record("a", PairType::partial, evaluation(0.06, NAN, 0.08, NAN, 0.8)),    // no mirror
      record("b", PairType::partial, evaluation(0.02, 0.40, 0.02, 0.50, 1.0)),
      record("b", PairType::complete, evaluation(0.01, 0.50, 0.03, 0.40, 1.0))};
  const std::vector<CorrespondenceRow> rows = summarize_pairs(pairs);
  // a, b, all for partials; b alone for completes (one group: no "all" row).
  REQUIRE(rows.size() == 4);
  CHECK(rows[0].group == "a");
  CHECK(rows[2].group == "all");
  CHECK(rows[3].type == PairType::complete);
  const MeasureSummary& a = rows[0].d1;
  CHECK(a.pairs == 3);
  CHECK(a.with_truth == 3);
  CHECK(a.flips_known == 2);
  CHECK(a.sparse_flips == 1);
  CHECK(a.dense_flips == 1);
  CHECK(a.dense_within_0_1 == 2);
  CHECK(a.dense_d_grd == Approx((0.05 + 0.30 + 0.08) / 3));
  CHECK(a.sparse_d_grd == Approx((0.04 + 0.30 + 0.06) / 3));
  CHECK(a.search_distortion == Approx((0.02 + 0.15 + 0.03) / 3));
  CHECK(a.unflipped == 1);  // the flipped pair and the one of unknown mirror are left out
  CHECK(a.dense_d_grd_unflipped == Approx(0.05));
  CHECK(a.dhat_iso_unflipped == Approx(0.025));
  CHECK(a.kappa_error_median == Approx(0.1));  // of 0, 0.1, 0.2
  const MeasureSummary& all = rows[2].d1;
  CHECK(all.pairs == 4);
  CHECK(all.unflipped == 2);
  CHECK(all.dense_d_grd_unflipped == Approx((0.05 + 0.02) / 2));
}

TEST_CASE("the dense error curve is the fraction of correspondences within each error") {
  const std::vector<PairRecord> pairs = {
      record("a", PairType::partial, evaluation(0, 1, 0.1125, 1, 1, {0.0, 0.05, 0.10, 0.30})),
      record("a", PairType::partial, evaluation(1, 0, 0.2, 0.1, 1, {0.2, 0.2})),  // flipped
  };
  const ErrorCurve curve = dense_error_curve(pairs);
  REQUIRE(curve.thresholds.size() == 26);
  CHECK(curve.thresholds.back() == Approx(0.25));
  REQUIRE(curve.series.size() == 3);  // partial: D1, D1 without flips, D2
  const ErrorCurve::Series& all = curve.series[0];
  const ErrorCurve::Series& unflipped = curve.series[1];
  CHECK(all.correspondences == 6);
  CHECK(unflipped.correspondences == 4);
  CHECK(all.fraction[0] == Approx(1.0 / 6));   // e = 0
  CHECK(all.fraction[5] == Approx(2.0 / 6));   // e = 0.05
  CHECK(all.fraction[10] == Approx(3.0 / 6));  // e = 0.10
  CHECK(all.fraction[20] == Approx(5.0 / 6));  // e = 0.20
  CHECK(all.fraction[25] == Approx(5.0 / 6));  // e = 0.25: 0.30 is beyond
  CHECK(unflipped.fraction[10] == Approx(0.75));
  CHECK(unflipped.fraction[25] == Approx(0.75));
}

TEST_CASE("isopart beside the paper: per group retrieval, stage-1 recall and map counts") {
  BenchResults r;
  r.survivors = 2;  // R
  const auto query = [](const std::string& scan, int stage1_rank,
                        std::vector<std::string> ranked_labels) {
    QueryOutcome q;
    q.name = scan + std::to_string(stage1_rank);
    q.label = "a";
    q.scan = scan;
    q.stage1_rank = stage1_rank;
    q.ranked_labels = std::move(ranked_labels);
    q.ranked_names = q.ranked_labels;
    q.relevant_total = 1;
    return q;
  };
  r.retrieval.queries = {query("plane_cut", 0, {"a", "b"}), query("range_scan", 3, {"b", "a"})};
  r.paper_retrieval.queries = {query("plane_cut", 1, {"b", "a"}),
                               query("range_scan", 1, {"b", "a"})};
  MatchEvaluation right = evaluation(0.02, 0.4, 0.05, 0.3, 1.0);
  right.right_candidate_exists = true;
  MatchEvaluation flipped = evaluation(0.3, 0.05, 0.3, 0.04, 1.2);
  flipped.right_candidate_exists = true;
  PairRecord cut = record("a", PairType::partial, right);
  cut.scan = "plane_cut";
  cut.paper = flipped;
  PairRecord scan = record("a", PairType::partial, flipped);
  scan.scan = "range_scan";
  scan.paper = flipped;
  r.correspondence.pairs = {cut, scan};

  const std::vector<PipelineRow> rows = compare_pipelines(r);
  REQUIRE(rows.size() == 3);  // plane cuts, range scans, all partials (no complete pairs)
  CHECK(rows[0].group == "plane cuts");
  CHECK(rows[0].isopart.nearest_neighbour == Approx(1));
  CHECK(rows[0].paper.nearest_neighbour == Approx(0));
  CHECK(rows[0].isopart.stage1_recall == Approx(1));
  CHECK(rows[0].isopart.chosen_right == 1);
  CHECK(rows[0].paper.chosen_right == 0);
  CHECK(rows[0].paper.dense_flips == 1);
  CHECK(rows[1].group == "range scans");
  CHECK(rows[1].isopart.stage1_recall == Approx(0));  // rank 3 is beyond R = 2
  CHECK(rows[1].paper.stage1_recall == Approx(1));
  CHECK(rows[1].isopart.chosen_right == 0);
  CHECK(rows[1].isopart.right_candidate == 1);
  CHECK(rows[2].isopart.queries == 2);
  CHECK(rows[2].isopart.stage1_recall == Approx(0.5));
  CHECK(rows[2].isopart.pairs == 2);
  CHECK(rows[2].isopart.chosen_right == 1);
  CHECK(rows[2].isopart.kappa_error_median == Approx(0.1));  // of 0 and 0.2
}

TEST_CASE("a preset's seed draws another collection of the same design") {
  const BenchPreset own = bench_preset("real-like");
  const BenchPreset other = bench_preset("real-like", 7);
  CHECK(own.collection.seed == 1);
  CHECK(bench_preset("real-like", 1).collection.seed == 1);
  CHECK(other.collection.seed == 7);
  CHECK(other.collection.classes == own.collection.classes);
  CHECK(other.collection.poses == own.collection.poses);
  CHECK(other.collection.range_scans == own.collection.range_scans);
  CHECK(other.collection.pose_amplitude == own.collection.pose_amplitude);
}

TEST_CASE("the small default benchmark writes every report section, and reuses its index",
          "[slow]") {
  TempDir scratch;
  const std::string out = scratch / "report";
  const ProcessResult run = run_isopart({"bench", "--out", out, "-j", "2", "--json"});
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json report = nlohmann::json::parse(run.out);
  for (const char* file : {"report.md", "report.json", "precision_recall.svg", "error_curve.svg",
                           "pipelines_p_at_1.svg", "pipelines_chosen_right.svg",
                           "pipelines_kappa_error.svg", "pipelines_vertex_error_curve.svg"})
    REQUIRE(std::filesystem::exists(std::filesystem::path(out) / file));
  CHECK(nlohmann::json::parse(read_text(std::filesystem::path(out) / "report.json")) == report);

  const std::string md = read_text(std::filesystem::path(out) / "report.md");
  for (const char* section :
       {"## isopart against the paper's pipeline", "stage-1 recall@R", "## 1. Retrieval",
        "| class | queries | P@1 | first tier | second tier | DCG | mAP |",
        "![Precision-recall](precision_recall.svg)", "## 2. Correspondence",
        "extremity, D2 search: D_iso^(2), D_grd", "dense, D1 search: D̂_iso, D_grd",
        "### All pairs, flips included", "### Without flips", "### Flips and scale",
        "## 3. Dense error curve", "![Dense error curve](error_curve.svg)", "## 4. Speed",
        "paper, SCAPE", "isopart, synthetic human probe", "### Indexing", "### Queries",
        "### Bounded against exhaustive ranking"})
    CHECK(md.find(section) != std::string::npos);
  CHECK_THAT(md, Catch::Contains("![pipelines_p_at_1.svg](pipelines_p_at_1.svg)"));
  CHECK_THAT(
      md, Catch::Contains("## Confidence of the top hit") && Catch::Contains("| all partials |"));
  CHECK(report["confidence"].back()["group"] == "all partials");
  // The per-vertex error curve of each pipeline row, one fraction per threshold, rising.
  const auto& vertex_curve = report["pipelines"].front()["isopart"]["vertex_curve"];
  REQUIRE(vertex_curve.size() == vertex_curve_thresholds().size());
  for (std::size_t i = 1; i < vertex_curve.size(); ++i)
    CHECK(vertex_curve[i].get<double>() >= vertex_curve[i - 1].get<double>());
  for (const char* svg :
       {"precision_recall.svg", "error_curve.svg", "pipelines_vertex_error_curve.svg"}) {
    const std::string text = read_text(std::filesystem::path(out) / svg);
    CHECK(text.rfind("<svg", 0) == 0);
    CHECK(text.find("<polyline") != std::string::npos);
  }

  // Retrieval: every query ranks every stored shape; P@1 and mAP agree with the lists.
  std::map<std::string, std::string> label_of;
  const nlohmann::json manifest =
      nlohmann::json::parse(read_text(std::filesystem::path(out) / "collection/manifest.json"));
  int partials = 0;
  for (const auto& shape : manifest["shapes"]) {
    label_of[shape["name"]] = shape["label"];
    partials += shape["kind"] == "partial";
  }
  const int stored = report["stored_shapes"];
  CHECK(stored == 15);
  CHECK(report["preset"] == "small");
  CHECK(report["seed"] == 1);
  CHECK(md.find("Preset `small`, seed 1") != std::string::npos);
  const auto& queries = report["retrieval"]["queries"];
  REQUIRE(static_cast<int>(queries.size()) == partials);
  double top_right = 0;
  for (const auto& q : queries) {
    const std::vector<std::string> ranked = q["ranked"];
    CHECK(static_cast<int>(std::set<std::string>(ranked.begin(), ranked.end()).size()) == stored);
    top_right += label_of.at(ranked.front()) == q["label"].get<std::string>();
  }
  const auto& overall = report["retrieval"]["overall"];
  CHECK(overall["nearest_neighbour"].get<double>() == Approx(top_right / partials));
  for (const char* measure : {"first_tier", "second_tier", "dcg", "mean_average_precision"}) {
    CHECK(overall[measure].get<double>() >= 0);
    CHECK(overall[measure].get<double>() <= 1);
  }
  CHECK(overall["second_tier"].get<double>() >= overall["first_tier"].get<double>());
  // Five classes: chance P@1 is about 0.2.
  CHECK(overall["nearest_neighbour"].get<double>() >= 0.5);

  // Correspondence: both pair types with both measures; complete pairs accurate once
  // flips are left out (ground truth from shared vertex ids).
  bool partial_row = false, complete_row = false;
  for (const auto& row : report["correspondence"]["rows"]) {
    if (row["group"] != "all") continue;
    CHECK(row["d1"]["pairs"] == row["d2"]["pairs"]);
    if (row["type"] == "partial") partial_row = true;
    if (row["type"] == "complete") {
      complete_row = true;
      CHECK(row["d1"]["dense_d_grd_unflipped"].get<double>() < 0.1);
    }
  }
  CHECK(partial_row);
  CHECK(complete_row);
  const auto& curve = report["correspondence"]["error_curve"];
  CHECK(curve["thresholds"].size() == 26);
  for (const auto& series : curve["series"]) {
    const std::vector<double> fraction = series["fraction"];
    for (std::size_t i = 1; i < fraction.size(); ++i) CHECK(fraction[i] >= fraction[i - 1]);
    CHECK(fraction.back() <= 1.0);
  }

  // isopart beside the paper: the same queries and pairs through both pipelines.
  REQUIRE(report["pipelines"].size() >= 2);
  for (const auto& row : report["pipelines"]) {
    CHECK(row["isopart"]["pairs"] == row["paper"]["pairs"]);
    CHECK(row["isopart"]["queries"] == row["paper"]["queries"]);
    CHECK(row["isopart"]["chosen_right"].get<int>() <= row["isopart"]["with_truth"].get<int>());
  }

  // Speed: the bounded ranking returns the exhaustive one's hits with fewer maps scored.
  for (const auto& ranking : report["speed"]["ranking"]) {
    CHECK(ranking["identical"] == true);
    CHECK(ranking["bounded_maps"].get<long long>() < ranking["exhaustive_maps"].get<long long>());
  }
  CHECK(report["speed"]["indexing"]["shapes_indexed"] == 15);
  REQUIRE(report["speed"]["probes"].size() == 1);
  CHECK(report["speed"]["probes"][0]["vertices"].get<int>() > 10000);

  // A second run over the same folder reuses every stored shape.
  const ProcessResult again = run_isopart({"bench", "--out", out, "--json", "--no-probes"});
  INFO(again.err);
  REQUIRE(again.exit_code == 0);
  const nlohmann::json second = nlohmann::json::parse(again.out);
  CHECK(second["speed"]["indexing"]["shapes_indexed"] == 0);
  CHECK(second["speed"]["indexing"]["shapes_reused"] == 15);
  CHECK(second["speed"]["probes"].empty());
  CHECK(second["retrieval"]["overall"] == report["retrieval"]["overall"]);
}

TEST_CASE("bench names what it left out and exits 1, keeping the rest of the report", "[slow]") {
  TempDir scratch;
  const std::string collection = scratch / "collection";
  const ProcessResult made = run_isopart({"synth", collection, "--classes", "human,cat", "--poses",
                                          "2", "--partials", "2", "--vertices", "1200", "--json"});
  REQUIRE(made.exit_code == 0);
  { std::ofstream(collection + "/complete/cat1.off") << "OFF\nnot a mesh\n"; }
  { std::ofstream(collection + "/partial/human_part1.off"); }  // empty
  const std::string out = scratch / "report";
  const ProcessResult run =
      run_isopart({"bench", collection, "--out", out, "--no-probes", "--json"});
  CHECK(run.exit_code == 1);
  CHECK(run.err.find("cat1.off") != std::string::npos);
  CHECK(run.err.find("human_part1.off: empty file") != std::string::npos);
  const nlohmann::json report = nlohmann::json::parse(run.out);
  CHECK(report["stored_shapes"] == 3);
  CHECK(report["retrieval"]["queries"].size() == 3);
  CHECK(std::filesystem::exists(std::filesystem::path(out) / "report.md"));
}

TEST_CASE("the plots draw isopart beside the paper's pipeline per kind of query") {
  BenchResults r;
  PipelineRow cuts, complete;
  cuts.group = "plane cuts";
  cuts.isopart.nearest_neighbour = 0.75;
  cuts.paper.nearest_neighbour = 0.25;
  cuts.isopart.with_truth = cuts.paper.with_truth = 4;
  cuts.isopart.chosen_right = 3;
  cuts.paper.chosen_right = 1;
  cuts.isopart.kappa_error_median = 0.04;
  cuts.paper.kappa_error_median = 0.12;
  complete.group = "complete pairs";  // no queries: P@1 not measured
  // Per-vertex curves: isopart's reaches 1 at e = 0.25, the paper's 0.5; none for complete.
  for (int i = 0; i <= 25; ++i) {
    cuts.isopart.vertex_curve.push_back(i / 25.0);
    cuts.paper.vertex_curve.push_back(i / 50.0);
  }
  r.pipelines = {cuts, complete};
  const auto plots = pipeline_svgs(r);
  REQUIRE(plots.size() == 4);
  CHECK(plots[0].first == "pipelines_p_at_1.svg");
  for (int p = 0; p < 3; ++p) {
    const auto& [file, svg] = plots[p];
    INFO(file);
    CHECK(svg.rfind("<svg", 0) == 0);
    CHECK_THAT(svg, Catch::Contains(">isopart<") && Catch::Contains(">the paper's pipeline<"));
    CHECK_THAT(svg, Catch::Contains(">plane cuts<") && Catch::Contains(">complete pairs<"));
  }
  // The bars carry the figures: P@1 0.75 against 0.25, chosen right 3 and 1 of 4, kappa error.
  CHECK_THAT(plots[0].second,
             Catch::Contains(">0.75<") && Catch::Contains(">0.25<") && Catch::Contains(">n/a<"));
  CHECK_THAT(plots[1].second, Catch::Contains(">0.75<") && Catch::Contains(">0.25<"));
  CHECK_THAT(plots[2].second, Catch::Contains(">0.04<") && Catch::Contains(">0.12<"));
  // The per-vertex curve: both pipelines' lines for plane cuts in one colour, the paper's
  // dashed, each ending at its fraction within 0.25 (frame top y = 40, bottom y = 365).
  const auto& [curve_file, curve] = plots[3];
  CHECK(curve_file == "pipelines_vertex_error_curve.svg");
  CHECK(curve.rfind("<svg", 0) == 0);
  CHECK_THAT(curve, Catch::Contains(">plane cuts, isopart<") &&
                        Catch::Contains(">plane cuts, paper's<") &&
                        !Catch::Contains("complete pairs"));
  CHECK_THAT(curve, Catch::Contains("<polyline fill=\"none\" stroke=\"#1f77b4\" "
                                    "stroke-width=\"2\" points=\"70.0,365.0 "));
  CHECK_THAT(curve, Catch::Contains("stroke=\"#1f77b4\" stroke-width=\"2\" "
                                    "stroke-dasharray=\"6 4\" points=\"70.0,365.0 "));
  CHECK_THAT(curve, Catch::Contains(" 450.0,40.0 \"/>") && Catch::Contains(" 450.0,202.5 \"/>"));
  CHECK(pipeline_svgs(BenchResults{}).empty());
}

TEST_CASE(
    "bench drops stored shapes its collection does not store, and refuses a given store "
    "that holds them",
    "[slow]") {
  TempDir scratch;
  const std::string collection = scratch / "collection";
  const ProcessResult made = run_isopart({"synth", collection, "--classes", "human,cat", "--poses",
                                          "2", "--partials", "1", "--vertices", "1200", "--json"});
  REQUIRE(made.exit_code == 0);
  const std::string out = scratch / "report";
  const std::vector<std::string> bench = {"bench", collection,    "--out",
                                          out,     "--no-probes", "--json"};
  const ProcessResult first = run_isopart(bench);
  INFO(first.err);
  REQUIRE(first.exit_code == 0);
  const int stored = nlohmann::json::parse(first.out)["stored_shapes"];
  // A shape the collection holds out (here one of its partial scans) stored by another run.
  const std::string stray = scratch / "stray.off";
  std::filesystem::copy_file(collection + "/partial/human_part0.off", stray);
  for (const std::string& db : {out + "/index.db", std::string(scratch / "given.db")})
    REQUIRE(run_isopart({"index", db, stray, "-q"}).exit_code == 0);
  const ProcessResult again = run_isopart(bench);
  INFO(again.err);
  REQUIRE(again.exit_code == 0);
  const nlohmann::json second = nlohmann::json::parse(again.out);
  CHECK(second["stored_shapes"] == stored);
  CHECK(second["speed"]["indexing"]["shapes_removed"] == 1);
  for (const auto& q : second["retrieval"]["queries"])
    CHECK(std::ranges::count(q["ranked"].get<std::vector<std::string>>(), "stray") == 0);
  std::vector<std::string> given = bench;
  given.insert(given.end(), {"--db", scratch / "given.db"});
  const ProcessResult refused = run_isopart(given);
  CHECK(refused.exit_code != 0);
  CHECK_THAT(refused.err, Catch::Contains("given.db") && Catch::Contains("does not store") &&
                              Catch::Contains("stray"));
}
