#include "bench_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <numeric>
#include <set>
#include <thread>

#include "summary_statistics.hpp"
#include "svg_plot.hpp"

// report.json's records whose keys are their fields' names (the macros define to_json and
// from_json; ADL finds them in the types' own namespaces). MatchEvaluation, PairRecord,
// CorrespondenceRow and the report's top level are written by hand below: they leave out
// fields, derive values (dense_flip) or rename keys.
namespace isopart {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(QueryTimings, preparation, ranking_read, ranking_search, stage2)
}  // namespace isopart

namespace isopart::bench {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RetrievalScores, queries, nearest_neighbour, first_tier,
                                   second_tier, dcg, mean_average_precision, recall_levels,
                                   precision)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MeasureSummary, pairs, with_truth, flips_known, sparse_flips,
                                   dense_flips, dense_within_0_1, search_distortion, dhat_iso,
                                   sparse_d_grd, dense_d_grd, unflipped,
                                   search_distortion_unflipped, dhat_iso_unflipped,
                                   sparse_d_grd_unflipped, dense_d_grd_unflipped,
                                   kappa_error_median)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PipelineFigures, queries, nearest_neighbour,
                                   mean_average_precision, stage1_recall, pairs, with_truth,
                                   right_candidate, chosen_right, flips_known, dense_flips,
                                   kappa_error_median, vertex_error_x100, vertex_within_0_1,
                                   vertex_curve)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PipelineRow, group, isopart, paper)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(InstanceClassRow, group, instance_queries, instance_first,
                                   instance_top10, instance_survivor, class_queries, class_first,
                                   class_survivor)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ErrorCurve::Series, name, correspondences, fraction)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ErrorCurve, thresholds, series)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SpeedReport::RankingComparison, top, queries, bounded_seconds,
                                   exhaustive_seconds, bounded_maps, bounded_partial_maps,
                                   exhaustive_maps, identical)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SpeedProbe, vertices, feature_selection, combinatorial, dense,
                                   dense_size)

namespace {

// The paper's reference figures (its timing table and Table 1; 2.53 GHz PC, 2012).
struct PaperTiming {
  const char* dataset;
  int vertices;
  double feature_selection, combinatorial, dense;
};
constexpr PaperTiming paper_timings[] = {{"SHREC'11", 50000, 30, 0.6, 0.4},
                                         {"SCAPE", 12500, 3.6, 0.3, 0.3}};
constexpr const char* paper_table1 =
    "SCAPE complete .026/.058, Dog complete .032/.037, Horse partial .028/.048, Dancing Man "
    "partial .037/.055 (flipped pairs excluded)";

std::string seconds_text(double s) {
  if (std::isnan(s)) return "n/a";
  if (s < 1e-3) return fmt::format("{:.1f} µs", s * 1e6);
  if (s < 1) return fmt::format("{:.2f} ms", s * 1e3);
  return fmt::format("{:.2f} s", s);
}

std::string pair_text(double a, double b) {
  return figure_text(a) + ", " + figure_text(b);
}

std::string fraction_text(int part, int whole) {
  return whole ? fmt::format("{}/{}", part, whole) : std::string("n/a");
}

// A Markdown table, built row by row.
struct MarkdownTable {
  explicit MarkdownTable(std::vector<std::string> columns) : header(std::move(columns)) {}
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  std::string text() const {
    auto line = [](const std::vector<std::string>& cells) {
      std::string out = "|";
      for (const std::string& c : cells) out += " " + c + " |";
      return out + "\n";
    };
    std::string out = line(header);
    out += line(std::vector<std::string>(header.size(), "---"));
    for (const auto& row : rows) out += line(row);
    return out + "\n";
  }
};

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M UTC", &tm);
  return text;
}

nlohmann::json evaluation_json(const MatchEvaluation& e) {
  return {{"search_distortion", e.search_distortion},
          {"dhat_iso", e.dhat_iso},
          {"kappa", e.kappa},
          {"kappa_true", e.kappa_true},
          {"dense_size", e.dense_size},
          {"d_grd_sparse", e.d_grd_sparse},
          {"d_grd_sparse_mirrored", e.d_grd_sparse_mirrored},
          {"d_grd_dense", e.d_grd_dense},
          {"d_grd_dense_mirrored", e.d_grd_dense_mirrored},
          {"best_candidate_d_grd_sparse", e.best_candidate_d_grd_sparse},
          {"dense_flip", e.flip_known() ? nlohmann::json(e.dense_flip()) : nlohmann::json()},
          {"seconds_combinatorial", e.seconds_combinatorial},
          {"seconds_dense", e.seconds_dense}};
}

std::string row_name(const CorrespondenceRow& row) {
  return fmt::format("{} ({})", row.group, to_string(row.type));
}

std::string measure_name(DistortionMeasure m) {
  return m == DistortionMeasure::scale_invariant ? "D_iso^(1)" : "D_iso^(2)";
}

}  // namespace

std::string figure_text(double value, int digits) {
  return std::isnan(value) ? std::string("n/a") : fmt::format("{:.{}f}", value, digits);
}

namespace {

// The confidence rows with their reliability bins (NaN written as null).
nlohmann::json confidence_json(const std::vector<ConfidenceRow>& rows) {
  const auto number = [](double x) {
    return std::isnan(x) ? nlohmann::json(nullptr) : nlohmann::json(x);
  };
  nlohmann::json out = nlohmann::json::array();
  for (const ConfidenceRow& row : rows) {
    nlohmann::json bins = nlohmann::json::array();
    for (const ReliabilityBin& b : row.bins)
      bins.push_back({{"low", b.low},
                      {"high", b.high},
                      {"count", b.count},
                      {"mean_confidence", number(b.mean_confidence)},
                      {"observed", number(b.observed)}});
    out.push_back({{"group", row.group},
                   {"queries", row.queries},
                   {"right", row.right},
                   {"auc", number(row.auc)},
                   {"reliability", bins}});
  }
  return out;
}

}  // namespace

nlohmann::json report_json(const BenchResults& r) {
  nlohmann::json j;
  j["preset"] = r.preset;
  j["seed"] = r.seed;
  j["collection"] = r.collection.string();
  j["database"] = r.database.string();
  j["stored_shapes"] = r.stored_shapes;
  j["partial_queries"] = r.retrieval.queries.size();
  j["parameters"] = {{"M", r.match.source_samples},
                     {"N", r.match.target_extremities},
                     {"K", r.match.candidates},
                     {"retrieval_measure", to_string(r.match.measure)},
                     {"orientation_step", r.match.use_orientation},
                     {"survivors", r.survivors},
                     {"threads", r.threads},
                     {"geodesics", to_string(r.indexing.backend)}};
  j["total_seconds"] = r.total_seconds;
  j["failures"] = r.failures;
  j["pipelines"] = nlohmann::json(r.pipelines);
  j["instance_class"] = {{"isopart", r.instance_class}, {"paper", r.paper_instance_class}};
  j["confidence"] = confidence_json(r.confidence);

  nlohmann::json retrieval;
  retrieval["overall"] = r.retrieval.overall;
  for (const auto& [label, s] : r.retrieval.by_class) retrieval["by_class"][label] = s;
  retrieval["queries"] = nlohmann::json::array();
  for (const QueryOutcome& q : r.retrieval.queries) {
    const RankedRelevance rel = q.relevance();
    const nlohmann::json top_confidence =
        q.top_confidence ? nlohmann::json(*q.top_confidence) : nlohmann::json(nullptr);
    retrieval["queries"].push_back({{"name", q.name},
                                    {"label", q.label},
                                    {"scan", q.scan},
                                    {"source", q.source},
                                    {"source_stored", q.source_stored},
                                    {"ranked", q.ranked_names},
                                    {"relevant_total", q.relevant_total},
                                    {"average_precision", average_precision(rel)},
                                    {"nearest_neighbour", nearest_neighbour(rel)},
                                    {"kappa", q.kappa},
                                    {"kappa_true", q.kappa_true},
                                    {"top_confidence", top_confidence},
                                    {"seconds", q.seconds},
                                    {"timings", q.timings}});
  }
  j["retrieval"] = retrieval;

  nlohmann::json correspondence;
  correspondence["rows"] = nlohmann::json::array();
  for (const CorrespondenceRow& row : r.correspondence.rows)
    correspondence["rows"].push_back(
        {{"group", row.group}, {"type", to_string(row.type)}, {"d1", row.d1}, {"d2", row.d2}});
  correspondence["pairs"] = nlohmann::json::array();
  for (const PairRecord& p : r.correspondence.pairs)
    correspondence["pairs"].push_back({{"source", p.source},
                                       {"target", p.target},
                                       {"label", p.label},
                                       {"type", to_string(p.type)},
                                       {"scan", p.scan},
                                       {"d1", evaluation_json(p.d1)},
                                       {"d2", evaluation_json(p.d2)}});
  correspondence["error_curve"] = r.correspondence.error_curve;
  j["correspondence"] = correspondence;

  const SpeedReport& s = r.speed;
  nlohmann::json speed;
  speed["indexing"] = {
      {"shapes_indexed", s.shapes_indexed},
      {"shapes_reused", s.shapes_reused},
      {"shapes_removed", s.shapes_removed},
      {"seconds", s.index_seconds},
      {"describe_seconds_summed", s.index_describe_seconds},
      {"vertices", s.index_vertices},
      {"shapes_per_second", s.index_seconds > 0 ? s.shapes_indexed / s.index_seconds : NAN}};
  speed["queries"] = {{"count", s.query_seconds.size()},
                      {"mean_vertices", s.query_mean_vertices},
                      {"latency_mean", mean_of(s.query_seconds)},
                      {"latency_median", percentile_of(s.query_seconds, 0.5)},
                      {"latency_p95", percentile_of(s.query_seconds, 0.95)},
                      {"stage_means", s.query_stage_means}};
  speed["ranking"] = nlohmann::json(s.ranking);
  speed["pairs"] = {
      {"combinatorial_mean", s.combinatorial_mean}, {"dense_mean", s.dense_mean},
      {"dense_size_mean", s.dense_size_mean},       {"mean_vertices", s.pair_mean_vertices},
      {"vertex_map_mean", s.vertex_map_mean},       {"vertex_map_total", s.vertex_map_total}};
  speed["probes"] = nlohmann::json(s.probes);
  speed["paper"] = nlohmann::json::array();
  for (const PaperTiming& p : paper_timings)
    speed["paper"].push_back({{"dataset", p.dataset},
                              {"vertices", p.vertices},
                              {"feature_selection", p.feature_selection},
                              {"combinatorial", p.combinatorial},
                              {"dense", p.dense}});
  j["speed"] = speed;
  return j;
}

namespace {

// isopart beside the paper's pipeline, per group of queries and pairs.
std::string pipelines_markdown(const BenchResults& r) {
  if (r.pipelines.empty()) return "";
  std::string md = "## isopart against the paper's pipeline\n\n";
  md +=
      "The same queries and pairs through isopart's matcher (verified candidates, stage-2 "
      "re-ranking) and through the paper's (N = 10, K = 5, least D̂_iso), each cell "
      "*isopart / paper*. Stage-1 recall: the right class among the R survivors of the "
      "ranking scan. A map is right when its D_grd is at most 0.1 and it is not a flip; "
      "'right candidate' counts pairs with a right sparse map among the K candidates. "
      "Per vertex: the chosen dense map extended to every vertex of the source by geodesic "
      "trilateration, its mean geodesic error × 100 / √area of the target and the fraction "
      "of vertices within 0.1 (means over the pairs with truth).\n\n";
  MarkdownTable table({"group", "queries", "P@1", "mAP", "stage-1 recall@R", "pairs",
                       "right candidate", "chosen map right", "dense flips", "κ error median",
                       "per-vertex error ×100", "per-vertex within 0.1"});
  const auto both = [](double a, double b) { return figure_text(a) + " / " + figure_text(b); };
  const auto counts = [](int a, int b, int of) { return fmt::format("{} / {} of {}", a, b, of); };
  for (const PipelineRow& row : r.pipelines) {
    const PipelineFigures &a = row.isopart, &b = row.paper;
    table.rows.push_back({row.group, std::to_string(a.queries),
                          both(a.nearest_neighbour, b.nearest_neighbour),
                          both(a.mean_average_precision, b.mean_average_precision),
                          both(a.stage1_recall, b.stage1_recall), std::to_string(a.pairs),
                          counts(a.right_candidate, b.right_candidate, a.with_truth),
                          counts(a.chosen_right, b.chosen_right, a.with_truth),
                          counts(a.dense_flips, b.dense_flips, a.flips_known),
                          both(a.kappa_error_median, b.kappa_error_median),
                          both(a.vertex_error_x100, b.vertex_error_x100),
                          both(a.vertex_within_0_1, b.vertex_within_0_1)});
  }
  md += table.text();
  for (const auto& [file, svg] : pipeline_svgs(r)) md += fmt::format("![{0}]({0})\n", file);
  return md + "\n";
}

// Instance and class retrieval, isopart beside the paper's pipeline.
std::string instance_class_markdown(const BenchResults& r) {
  if (r.instance_class.empty()) return "";
  std::string md = "## Instance and class retrieval\n\n";
  md +=
      "An *instance* query is cut from a stored shape: is that very shape the first hit, "
      "in the top 10, among the R stage-1 survivors? A *class* query is cut from a shape "
      "that is not stored (held out, or an unstored pose): is the first hit of its class, "
      "is the class among the survivors? Each cell *isopart / paper*.\n\n";
  MarkdownTable table({"group", "instance queries", "instance first", "instance top 10",
                       "instance among survivors", "class queries", "class first",
                       "class among survivors"});
  const bool paper = r.paper_instance_class.size() == r.instance_class.size();
  for (std::size_t i = 0; i < r.instance_class.size(); ++i) {
    const InstanceClassRow& a = r.instance_class[i];
    const InstanceClassRow b = paper ? r.paper_instance_class[i] : InstanceClassRow{};
    const auto cell = [&](int x, int y) {
      return paper ? fmt::format("{} / {}", x, y) : std::to_string(x);
    };
    table.rows.push_back(
        {a.group, std::to_string(a.instance_queries), cell(a.instance_first, b.instance_first),
         cell(a.instance_top10, b.instance_top10), cell(a.instance_survivor, b.instance_survivor),
         std::to_string(a.class_queries), cell(a.class_first, b.class_first),
         cell(a.class_survivor, b.class_survivor)});
  }
  return md + table.text();
}

// The top hit's confidence: its AUC and reliability table per kind of query.
std::string confidence_markdown(const BenchResults& r) {
  if (r.confidence.empty()) return "";
  std::string md = "## Confidence of the top hit\n\n";
  md +=
      "isopart's pipeline. The confidence is the probability that the top hit is of the "
      "query's class (query/hit_confidence.hpp). AUC: the chance that a right top hit has a "
      "higher confidence than a wrong one (1 separates them, 0.5 is chance). Reliability: "
      "the top hits binned by their confidence, each bin's mean predicted / the fraction "
      "observed right (its count in brackets).\n\n";
  std::vector<std::string> header = {"group", "queries", "right top hits", "AUC"};
  for (const ReliabilityBin& b : r.confidence.front().bins)
    header.push_back(fmt::format("{:.1f}–{:.1f}", b.low, b.high));
  MarkdownTable table(header);
  for (const ConfidenceRow& row : r.confidence) {
    std::vector<std::string> cells = {row.group, std::to_string(row.queries),
                                      std::to_string(row.right), figure_text(row.auc)};
    for (const ReliabilityBin& b : row.bins)
      cells.push_back(b.count == 0 ? "-"
                                   : fmt::format("{} / {} ({})", figure_text(b.mean_confidence, 2),
                                                 figure_text(b.observed, 2), b.count));
    table.rows.push_back(cells);
  }
  return md + table.text() + "\n";
}

// The line under the title: what ran, on what, with which parameters.
std::string header_markdown(const BenchResults& r) {
  std::set<std::string> classes;
  for (const auto& e : r.manifest.shapes) classes.insert(e.label);
  return fmt::format(
      "{} · collection `{}` · {} stored shapes, {} partial queries, {} classes  \n"
      "Search M={}, N={}, K={}; retrieval measure {}; R={} survivors matched; geodesics {}; "
      "orientation step {}; {} threads (this machine has {}); {:.1f} s in all; {}.\n\n",
      r.preset.empty() ? std::string("Given collection")
                       : fmt::format("Preset `{}`, seed {}", r.preset, r.seed),
      r.collection.string(), r.stored_shapes, r.retrieval.queries.size(), classes.size(),
      r.match.source_samples, r.match.target_extremities, r.match.candidates,
      measure_name(r.match.measure), r.survivors, to_string(r.indexing.backend),
      r.match.use_orientation ? "on" : "off (the paper's rule)", r.threads,
      std::thread::hardware_concurrency(), r.total_seconds, utc_now());
}

// Retrieval scores per class and overall, the precision-recall plot, one line per query.
std::string retrieval_markdown(const RetrievalReport& retrieval) {
  MarkdownTable scores({"class", "queries", "P@1", "first tier", "second tier", "DCG", "mAP"});
  auto scores_row = [](const std::string& name, const RetrievalScores& s) {
    return std::vector<std::string>{name,
                                    std::to_string(s.queries),
                                    figure_text(s.nearest_neighbour),
                                    figure_text(s.first_tier),
                                    figure_text(s.second_tier),
                                    figure_text(s.dcg),
                                    figure_text(s.mean_average_precision)};
  };
  for (const auto& [label, s] : retrieval.by_class) scores.rows.push_back(scores_row(label, s));
  scores.rows.push_back(scores_row("**all**", retrieval.overall));
  std::string md = scores.text();
  md += "![Precision-recall](precision_recall.svg)\n\n";
  MarkdownTable queries(
      {"query", "class", "top hit", "first relevant rank", "AP", "κ top hit / true", "seconds"});
  for (const QueryOutcome& q : retrieval.queries) {
    const auto first = std::find(q.ranked_labels.begin(), q.ranked_labels.end(), q.label);
    queries.rows.push_back(
        {q.name, q.label, q.ranked_names.empty() ? "-" : q.ranked_names.front(),
         first == q.ranked_labels.end() ? "-" : std::to_string(first - q.ranked_labels.begin() + 1),
         figure_text(average_precision(q.relevance())),
         fmt::format("{:.3f} / {:.3f}", q.kappa, q.kappa_true), fmt::format("{:.2f}", q.seconds)});
  }
  return md + "<details><summary>Per query</summary>\n\n" + queries.text() + "</details>\n\n";
}

// The paper's Table 1 over every row, or without flips (and without hybrid rows, which
// have no ground truth to tell a flip).
std::string table1_markdown(const CorrespondenceReport& correspondence, bool unflipped) {
  MarkdownTable t({"pairs", "n (D2 / D1)", "extremity, D2 search: D_iso^(2), D_grd",
                   "extremity, D1 search: D_iso^(1), D_grd", "dense, D2 search: D̂_iso, D_grd",
                   "dense, D1 search: D̂_iso, D_grd"});
  auto cell = [&](const MeasureSummary& s, bool dense) {
    if (unflipped)
      return dense ? pair_text(s.dhat_iso_unflipped, s.dense_d_grd_unflipped)
                   : pair_text(s.search_distortion_unflipped, s.sparse_d_grd_unflipped);
    return dense ? pair_text(s.dhat_iso, s.dense_d_grd)
                 : pair_text(s.search_distortion, s.sparse_d_grd);
  };
  for (const CorrespondenceRow& row : correspondence.rows) {
    const MeasureSummary &d1 = row.d1, &d2 = row.d2;
    if (unflipped && row.type == PairType::hybrid) continue;
    t.rows.push_back({row_name(row),
                      unflipped ? fmt::format("{} / {}", d2.unflipped, d1.unflipped)
                                : fmt::format("{} / {}", d2.pairs, d1.pairs),
                      cell(d2, false), cell(d1, false), cell(d2, true), cell(d1, true)});
  }
  return t.text();
}

// Flips of the sparse and dense maps, right dense maps and the scale error, per row.
std::string flips_markdown(const CorrespondenceReport& correspondence) {
  MarkdownTable flips({"pairs", "sparse flips D2", "dense flips D2", "sparse flips D1",
                       "dense flips D1", "dense D_grd ≤ 0.1 (D2 / D1)",
                       "median abs(κ/true − 1) (D2 / D1)"});
  for (const CorrespondenceRow& row : correspondence.rows) {
    if (row.type == PairType::hybrid) continue;
    flips.rows.push_back(
        {row_name(row), fraction_text(row.d2.sparse_flips, row.d2.flips_known),
         fraction_text(row.d2.dense_flips, row.d2.flips_known),
         fraction_text(row.d1.sparse_flips, row.d1.flips_known),
         fraction_text(row.d1.dense_flips, row.d1.flips_known),
         fmt::format("{} / {}", fraction_text(row.d2.dense_within_0_1, row.d2.with_truth),
                     fraction_text(row.d1.dense_within_0_1, row.d1.with_truth)),
         fmt::format("{} / {}", figure_text(row.d2.kappa_error_median, 4),
                     figure_text(row.d1.kappa_error_median, 4))});
  }
  return flips.text();
}

std::string correspondence_markdown(const CorrespondenceReport& correspondence) {
  std::string md = "## 2. Correspondence (the paper's Table 1)\n\n";
  md +=
      "Partial pairs: each partial scan to a stored pose of its class other than the one it "
      "was cut from. Complete pairs: each pose to the next pose of its class. Hybrid pairs: "
      "classes of one family (no ground truth). Each cell is the search measure's value "
      "(extremity map) or D̂_iso (dense map, eq. 7), then D_grd (eq. 8, target's maximal "
      "geodesic = 1). A *flip* is a map the mirrored ground truth fits better.\n\n";
  md += "### All pairs, flips included\n\n" + table1_markdown(correspondence, false);
  md +=
      "### Without flips (the paper's convention: pairs whose dense map is a flip are left "
      "out)\n\n" +
      table1_markdown(correspondence, true);
  md += std::string("Paper, Table 1 (extremity / dense D_grd with D_iso^(1)): ") + paper_table1 +
        ".\n\n";
  return md + "### Flips and scale\n\n" + flips_markdown(correspondence);
}

std::string error_curve_markdown(const ErrorCurve& ec) {
  std::string md = "## 3. Dense error curve\n\n";
  md +=
      "Fraction of dense correspondences whose geodesic error (target's maximal geodesic = 1) "
      "is at most e, pooled over the pairs of a type.\n\n";
  md += "![Dense error curve](error_curve.svg)\n\n";
  MarkdownTable curve({"series", "correspondences", "e ≤ 0.05", "e ≤ 0.10", "e ≤ 0.25"});
  auto at = [&](const ErrorCurve::Series& s, double e) {
    for (std::size_t i = 0; i < ec.thresholds.size(); ++i)
      if (std::abs(ec.thresholds[i] - e) < 1e-9) return figure_text(s.fraction[i]);
    return std::string("n/a");
  };
  for (const auto& s : ec.series)
    curve.rows.push_back(
        {s.name, std::to_string(s.correspondences), at(s, 0.05), at(s, 0.10), at(s, 0.25)});
  return md + curve.text();
}

// Describe time per indexed shape, summed over threads; NaN when the index was reused.
double describe_seconds_per_shape(const SpeedReport& s) {
  return s.shapes_indexed ? s.index_describe_seconds / s.shapes_indexed : NAN;
}

// The paper's stage timings, the speed probes and this collection's means in one table.
std::string stages_markdown(const SpeedReport& s) {
  std::string md = "### Stages next to the paper's figures\n\n";
  MarkdownTable stages({"run", "vertices", "feature selection (one shape)",
                        "combinatorial (M=5, K candidates)", "dense (samples)"});
  for (const PaperTiming& p : paper_timings)
    stages.rows.push_back({fmt::format("paper, {} (2.53 GHz PC, 2012)", p.dataset),
                           std::to_string(p.vertices), seconds_text(p.feature_selection),
                           seconds_text(p.combinatorial), seconds_text(p.dense) + " (U=100)"});
  for (const SpeedProbe& p : s.probes)
    stages.rows.push_back({"isopart, synthetic human probe", std::to_string(p.vertices),
                           seconds_text(p.feature_selection), seconds_text(p.combinatorial),
                           fmt::format("{} (U={})", seconds_text(p.dense), p.dense_size)});
  stages.rows.push_back(
      {"isopart, this collection (means)", fmt::format("{:.0f}", s.pair_mean_vertices),
       s.shapes_indexed ? seconds_text(describe_seconds_per_shape(s)) : "n/a (reused)",
       seconds_text(s.combinatorial_mean),
       fmt::format("{} (U={:.0f})", seconds_text(s.dense_mean), s.dense_size_mean)});
  md += stages.text();
  return md +
         "Combinatorial here is the K-best branch-and-bound of one pair; dense includes one "
         "dense map per candidate and the orientation step.\n\n" +
         fmt::format(
             "The per-vertex maps and their scoring (isopart's and the paper's map of "
             "each pair): {} per pair, {} in all.\n\n",
             seconds_text(s.vertex_map_mean), seconds_text(s.vertex_map_total));
}

std::string indexing_markdown(const SpeedReport& s) {
  std::string md = "### Indexing\n\n";
  if (s.shapes_removed > 0)
    md += fmt::format(
        "{} shapes of an earlier run that this collection does not store were "
        "removed from the index.\n\n",
        s.shapes_removed);
  if (s.shapes_indexed == 0)
    return md + fmt::format(
                    "The index was reused: {} shapes unchanged, none indexed in this run (run "
                    "with `--force-index` to measure indexing).\n\n",
                    s.shapes_reused);
  MarkdownTable indexing({"shapes indexed", "reused", "wall", "shapes/s", "vertices/s",
                          "describe per shape (summed over threads)"});
  indexing.rows.push_back(
      {std::to_string(s.shapes_indexed), std::to_string(s.shapes_reused),
       seconds_text(s.index_seconds), fmt::format("{:.2f}", s.shapes_indexed / s.index_seconds),
       fmt::format("{:.0f}", static_cast<double>(s.index_vertices) / s.index_seconds),
       seconds_text(describe_seconds_per_shape(s))});
  return md + indexing.text();
}

std::string query_latency_markdown(const BenchResults& r) {
  const SpeedReport& s = r.speed;
  std::string md = "### Queries\n\n";
  MarkdownTable latency({"queries", "mean scan vertices", "latency mean", "median", "p95",
                         "preparation", "ranking read", "ranking search", "stage 2"});
  latency.rows.push_back(
      {std::to_string(s.query_seconds.size()), fmt::format("{:.0f}", s.query_mean_vertices),
       seconds_text(mean_of(s.query_seconds)), seconds_text(percentile_of(s.query_seconds, 0.5)),
       seconds_text(percentile_of(s.query_seconds, 0.95)),
       seconds_text(s.query_stage_means.preparation),
       seconds_text(s.query_stage_means.ranking_read),
       seconds_text(s.query_stage_means.ranking_search), seconds_text(s.query_stage_means.stage2)});
  md += latency.text();
  return md + fmt::format(
                  "One thread per query; the ranking covers all {} stored shapes and the {} "
                  "survivors are matched (preparation = loading and sampling the scan; stage "
                  "columns are means).\n\n",
                  r.stored_shapes, r.survivors);
}

std::string ranking_comparison_markdown(const BenchResults& r) {
  const SpeedReport& s = r.speed;
  std::string md = "### Bounded against exhaustive ranking\n\n";
  MarkdownTable ranking({"top", "complete maps scored, bounded", "exhaustive", "ratio",
                         "tree nodes visited, bounded", "seconds, bounded", "exhaustive",
                         "speed-up", "same hits"});
  for (const auto& c : s.ranking)
    ranking.rows.push_back(
        {std::to_string(c.top), std::to_string(c.bounded_maps), std::to_string(c.exhaustive_maps),
         c.bounded_maps ? fmt::format("{:.1f}×", static_cast<double>(c.exhaustive_maps) /
                                                     static_cast<double>(c.bounded_maps))
                        : "n/a",
         std::to_string(c.bounded_partial_maps), seconds_text(c.bounded_seconds),
         seconds_text(c.exhaustive_seconds),
         c.bounded_seconds > 0 ? fmt::format("{:.1f}×", c.exhaustive_seconds / c.bounded_seconds)
                               : "n/a",
         c.identical ? "yes" : "**no**"});
  md += ranking.text();
  const SpeedReport::RankingComparison* first = s.ranking.empty() ? nullptr : &s.ranking.front();
  return md + fmt::format(
                  "Summed over the first {} queries, on the same stored extremity blocks (N = "
                  "{}: the exhaustive scan scores {} maps per stored shape).\n\n",
                  first ? first->queries : 0, r.match.target_extremities,
                  first && first->queries > 0 && r.stored_shapes > 0
                      ? first->exhaustive_maps / first->queries / r.stored_shapes
                      : 0);
}

std::string speed_markdown(const BenchResults& r) {
  return "## 4. Speed\n\n" + stages_markdown(r.speed) + indexing_markdown(r.speed) +
         query_latency_markdown(r) + ranking_comparison_markdown(r);
}

std::string left_out_markdown(const std::vector<std::string>& failures) {
  std::string md = "## Left out\n\n";
  if (failures.empty()) md += "Nothing: every shape indexed, every query and pair ran.\n";
  for (const std::string& f : failures) md += "- " + f + "\n";
  return md;
}

}  // namespace

std::string report_markdown(const BenchResults& r) {
  std::string md = "# isopart benchmark report\n\n" + header_markdown(r) + pipelines_markdown(r) +
                   instance_class_markdown(r) + confidence_markdown(r);
  md += "## 1. Retrieval\n\n";
  md +=
      "Every partial scan queries the whole store; a stored shape is relevant when it has "
      "the query's class. Nearest neighbour (P@1), first and second tier, normalised DCG "
      "and mean average precision, as in the Princeton Shape Benchmark.\n\n";
  md += r.retrieval.queries.empty()
            ? "Not measured: the collection has no partial scan that ran as a query.\n\n"
            : retrieval_markdown(r.retrieval);
  return md + correspondence_markdown(r.correspondence) +
         error_curve_markdown(r.correspondence.error_curve) + speed_markdown(r) +
         left_out_markdown(r.failures);
}

std::string vertex_error_curve_svg(const BenchResults& r) {
  LinePlot plot;
  plot.title = "Vertices within per-vertex error e, per kind of pair";
  plot.x_label = "e (geodesic error / sqrt(area of the target))";
  plot.y_label = "fraction of the source's vertices";
  plot.x_max = 0.25;
  const std::vector<double> thresholds = vertex_curve_thresholds();
  const auto series = [&](const std::string& name, const std::vector<double>& curve, bool dashed,
                          int colour) {
    PlotSeries out{name, {}, dashed, colour};
    for (std::size_t i = 0; i < curve.size() && i < thresholds.size(); ++i)
      out.points.emplace_back(thresholds[i], curve[i]);
    return out;
  };
  // One colour per kind of pair, isopart solid and the paper's pipeline dashed; "all
  // partials" is the union of the partial kinds drawn already.
  int colour = 0;
  for (const PipelineRow& row : r.pipelines) {
    if (row.group == "all partials") continue;
    if (!row.isopart.vertex_curve.empty())
      plot.series.push_back(
          series(row.group + ", isopart", row.isopart.vertex_curve, false, colour));
    if (!row.paper.vertex_curve.empty())
      plot.series.push_back(series(row.group + ", paper's", row.paper.vertex_curve, true, colour));
    ++colour;
  }
  return render_svg(plot);
}

std::vector<std::pair<std::string, std::string>> pipeline_svgs(const BenchResults& r) {
  if (r.pipelines.empty()) return {};
  const auto plot_of = [&](const std::string& title, const std::string& y_label,
                           const auto& figure) {
    BarPlot plot;
    plot.title = title;
    plot.y_label = y_label;
    plot.series = {"isopart", "the paper's pipeline"};
    double largest = 0;
    for (const PipelineRow& row : r.pipelines) {
      const double a = figure(row.isopart), b = figure(row.paper);
      for (const double v : {a, b})
        if (!std::isnan(v)) largest = std::max(largest, v);
      plot.groups.push_back({row.group, {a, b}});
    }
    return plot;
  };
  const auto fraction = [](int count, int of) { return of > 0 ? double(count) / of : NAN; };
  BarPlot nearest = plot_of("P@1 per kind of query, isopart beside the paper's pipeline", "P@1",
                            [](const PipelineFigures& f) { return f.nearest_neighbour; });
  BarPlot chosen = plot_of(
      "Chosen map right (D_grd <= 0.1, no flip), per kind of pair", "fraction of pairs with truth",
      [&](const PipelineFigures& f) { return fraction(f.chosen_right, f.with_truth); });
  BarPlot kappa =
      plot_of("Scale: median |kappa / true kappa - 1|, per kind of pair", "median kappa error",
              [](const PipelineFigures& f) { return f.kappa_error_median; });
  double largest = 0;
  for (const BarGroup& g : kappa.groups)
    for (const double v : g.values)
      if (!std::isnan(v)) largest = std::max(largest, v);
  kappa.y_max = largest > 0 ? 1.25 * largest : 0.1;
  return {{"pipelines_p_at_1.svg", render_bar_svg(nearest)},
          {"pipelines_chosen_right.svg", render_bar_svg(chosen)},
          {"pipelines_kappa_error.svg", render_bar_svg(kappa)},
          {"pipelines_vertex_error_curve.svg", vertex_error_curve_svg(r)}};
}

std::string precision_recall_svg(const BenchResults& r) {
  LinePlot plot;
  plot.title = "Precision-recall (interpolated, mean over queries)";
  plot.x_label = "recall";
  plot.y_label = "precision";
  auto series = [](const std::string& name, const RetrievalScores& s, bool dashed) {
    PlotSeries out{name, {}, dashed};
    for (std::size_t i = 0; i < s.recall_levels.size(); ++i)
      out.points.emplace_back(s.recall_levels[i], s.precision[i]);
    return out;
  };
  plot.series.push_back(series("all queries", r.retrieval.overall, false));
  for (const auto& [label, s] : r.retrieval.by_class) plot.series.push_back(series(label, s, true));
  return render_svg(plot);
}

std::string error_curve_svg(const BenchResults& r) {
  LinePlot plot;
  plot.title = "Dense correspondences within geodesic error e";
  plot.x_label = "e (geodesic error / target's maximal geodesic)";
  plot.y_label = "fraction of correspondences";
  plot.x_max = 0.25;
  const ErrorCurve& curve = r.correspondence.error_curve;
  for (const auto& s : curve.series) {
    PlotSeries out{s.name, {}, s.name.find("D2") != std::string::npos};
    for (std::size_t i = 0; i < curve.thresholds.size(); ++i)
      out.points.emplace_back(curve.thresholds[i], s.fraction[i]);
    plot.series.push_back(std::move(out));
  }
  return render_svg(plot);
}

std::vector<std::filesystem::path> write_report(const BenchResults& results,
                                                const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  std::vector<std::pair<std::string, std::string>> files = {
      {"report.md", report_markdown(results)},
      {"report.json", report_json(results).dump(2) + "\n"},
      {"precision_recall.svg", precision_recall_svg(results)},
      {"error_curve.svg", error_curve_svg(results)}};
  for (auto& plot : pipeline_svgs(results)) files.push_back(std::move(plot));
  std::vector<std::filesystem::path> written;
  for (const auto& [name, text] : files) {
    const std::filesystem::path path = folder / name;
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw std::runtime_error(path.string() + ": cannot write");
    written.push_back(path);
  }
  return written;
}

}  // namespace isopart::bench
