// `isopart match SOURCE TARGET`: isopart's pipeline (the paper's with --paper) on one pair of
// mesh files.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "evaluation.hpp"
#include "input_report.hpp"
#include "match.hpp"
#include "match_options.hpp"
#include "mesh_io.hpp"
#include "pair_matching.hpp"
#include "report_format.hpp"
#include "result_pages.hpp"
#include "stopwatch.hpp"
#include "vertex_map.hpp"

namespace {

// The error curve of the per-vertex map in the JSON: fractions within 0, 0.01, ..., 0.25.
constexpr int curve_steps = 25;
constexpr double curve_end = 0.25;

struct MatchOptions {
  std::string source_path, target_path, ground_truth_path, html;
  isopart_cli::MatchOptions match;
  std::string backend = "heat";
  std::optional<double> radius_factor;  // unset: pair_match_radius_factor, or the paper's
  bool open_notches = false;            // describe without closing boundary notches
  int top = 10;                         // candidate rows in the table (JSON lists every one)
  bool json = false;
};

// The pair, its match, and every figure printed or written, computed once.
struct MatchReport {
  isopart::LoadedMesh source, target;
  isopart::ShapeDescriptor source_shape, target_shape;
  isopart::MatchParams params;
  isopart::MatchResult result;
  struct Candidate {
    double d_iso1 = 0, d_iso2 = 0;  // of its sparse map (eqs. 1-5)
    isopart::FileVertexCorrespondence sparse;
  };
  std::vector<Candidate> candidates;
  isopart::FileVertexCorrespondence dense;  // of the chosen candidate
  std::vector<int> vertex_map;              // every source file vertex's target file vertex
  std::vector<int> vertex_image;            // the same in internal ids (vertex_map.hpp)
  std::optional<double> d_grd_sparse, d_grd_dense;
  std::optional<isopart::VertexMapErrors> vertex_map_errors;
  std::vector<std::pair<std::string, double>> timings;  // stage, seconds

  const Candidate& chosen() const { return candidates[result.chosen]; }
};

// The options as match_meshes takes them (an unset radius factor: pair_radius_factor).
isopart::PairMatchOptions pair_options(const MatchOptions& options) {
  isopart::PairMatchOptions pair;
  pair.match = isopart_cli::match_choices(options.match);
  pair.backend = isopart::parse_geodesic_backend(options.backend);
  pair.radius_factor = options.radius_factor;
  pair.close_notches = !options.open_notches;
  return pair;
}

// D_iso^(1), D_iso^(2) and file vertex pairs of every candidate's sparse map.
std::vector<MatchReport::Candidate> candidate_figures(const MatchReport& r) {
  using namespace isopart;
  const int m = r.params.source_samples, n = r.params.target_extremities;
  const Eigen::MatrixXd gs_m = r.source_shape.samples.geodesics.topLeftCorner(m, m);
  std::vector<MatchReport::Candidate> figures;
  for (const MatchCandidate& c : r.result.candidates) {
    const SampleCorrespondence pairs = sample_pairs(c.sparse);
    const int extent = reached_target_samples(pairs, n);
    const Eigen::MatrixXd gt_extent =
        r.target_shape.samples.geodesics.topLeftCorner(extent, extent);
    figures.push_back({scale_invariant_distortion(gs_m, gt_extent, pairs),
                       normalized_geodesic_distortion(gs_m, gt_extent, pairs),
                       to_file_vertices(pairs, r.source_shape, r.target_shape)});
  }
  return figures;
}

MatchReport match_report(const MatchOptions& options) {
  using namespace isopart;
  MatchReport r;
  auto start = std::chrono::steady_clock::now();
  r.source = load_mesh(options.source_path);
  r.target = load_mesh(options.target_path);
  r.timings.emplace_back("load", seconds_since(start));

  const PairMatchOptions pair_matching = pair_options(options);
  PairMatch pair = match_meshes(r.source.mesh, options.source_path, r.target.mesh,
                                options.target_path, pair_matching);
  r.source_shape = std::move(pair.source_shape);
  r.target_shape = std::move(pair.target_shape);
  r.params = pair.params;
  r.result = std::move(pair.result);
  r.timings.emplace_back("feature_selection", pair.describe_seconds);
  r.timings.emplace_back("combinatorial", r.result.seconds_combinatorial);
  r.timings.emplace_back("dense", r.result.seconds_dense);
  r.timings.emplace_back("vertex_map", pair.vertex_map_seconds);
  r.vertex_map =
      file_vertex_map(pair.vertex_image, r.source.mesh, vertex_map_length(r.source), r.target.mesh);
  r.vertex_image = std::move(pair.vertex_image);
  r.candidates = candidate_figures(r);
  r.dense = to_file_vertices(r.result.dense().pairs, r.source_shape, r.target_shape);

  if (!options.ground_truth_path.empty()) {
    start = std::chrono::steady_clock::now();
    const std::vector<int> truth = read_ground_truth(options.ground_truth_path);
    const auto solver = make_geodesic_solver(r.target.mesh, pair_matching.backend);
    const double max_geodesic = r.target_shape.samples.max_geodesic;
    r.d_grd_sparse =
        ground_truth_distortion(r.chosen().sparse, truth, r.target.mesh, *solver, max_geodesic);
    r.d_grd_dense = ground_truth_distortion(r.dense, truth, r.target.mesh, *solver, max_geodesic);
    r.vertex_map_errors = vertex_map_errors(r.vertex_map, truth, r.target.mesh);
    r.timings.emplace_back("evaluation", seconds_since(start));
  }
  return r;
}

nlohmann::json report_json(const MatchReport& r, const MatchOptions& options) {
  using namespace isopart;
  const auto mesh_json = [](const std::string& file, const LoadedMesh& mesh,
                            const ShapeDescriptor& shape) {
    return nlohmann::json{
        {"file", file},
        {"vertices", mesh.mesh.vertex_count()},
        {"components", mesh.report.components},
        {"samples", shape.samples.size()},
        {"input", isopart_cli::input_json(input_changes(mesh, shape.measured_vertex_count,
                                                        shape.measured_notch_faces))}};
  };
  nlohmann::json out;
  out["source"] = mesh_json(options.source_path, r.source, r.source_shape);
  out["target"] = mesh_json(options.target_path, r.target, r.target_shape);
  out["parameters"] = {{"M", r.params.source_samples},
                       {"N", r.params.target_extremities},
                       {"K", r.params.candidates},
                       {"measure", options.match.measure},
                       {"verify", r.params.verify},
                       {"orientation_step", r.params.use_orientation},
                       {"geodesics", options.backend},
                       {"radius_factor", pair_options(options).dense_radius_factor()},
                       {"close_notches", pair_options(options).closes_notches()}};
  nlohmann::json candidates = nlohmann::json::array();
  for (std::size_t i = 0; i < r.candidates.size(); ++i) {
    const MatchCandidate& c = r.result.candidates[i];
    candidates.push_back({{"candidate", i},
                          {"d_iso1", r.candidates[i].d_iso1},
                          {"d_iso2", r.candidates[i].d_iso2},
                          {"kappa", c.kappa},
                          {"orientation", c.orientation},
                          {"mirror_composed", c.mirror_composed},
                          {"shortlisted", c.shortlisted},
                          {"verification_score", c.verification.score},
                          {"pair_consistency", c.verification.pair_consistency},
                          {"fit", c.verification.fit},
                          {"dhat_iso", c.dense.dhat_iso},
                          {"dense_size", c.dense.pairs.size()},
                          {"sparse", r.candidates[i].sparse}});
  }
  out["candidates"] = candidates;
  out["chosen"] = r.result.chosen;
  out["kappa"] = r.result.kappa();
  out["d_iso1"] = r.chosen().d_iso1;
  out["d_iso2"] = r.chosen().d_iso2;
  out["dhat_iso"] = r.result.dense().dhat_iso;
  out["verification_score"] = r.result.score();
  out["orientation"] = r.result.best().orientation;
  out["sparse"] = r.chosen().sparse;
  out["dense"] = r.dense;
  out["vertex_map"] = r.vertex_map;
  if (r.d_grd_sparse) {
    out["d_grd_sparse"] = *r.d_grd_sparse;
    out["d_grd_dense"] = *r.d_grd_dense;
    const VertexMapScore score = vertex_map_score(*r.vertex_map_errors);
    std::vector<double> thresholds;
    for (int i = 0; i <= curve_steps; ++i) thresholds.push_back(curve_end * i / curve_steps);
    const std::vector<double> within = fraction_within(*r.vertex_map_errors, thresholds);
    nlohmann::json curve = nlohmann::json::array();
    for (int i = 0; i <= curve_steps; ++i) curve.push_back({thresholds[i], within[i]});
    // NaN (no mapped vertex with a truth) is written as null.
    out["vertex_map_error"] = {
        {"mean_x100", std::isnan(score.mean_error_x100) ? nlohmann::json(nullptr)
                                                        : nlohmann::json(score.mean_error_x100)},
        {"within_0.05", score.within_005},
        {"within_0.1", score.within_01},
        {"within_0.25", score.within_025},
        {"mapped", score.mapped_fraction},
        {"vertices_with_truth", score.with_truth},
        {"curve", curve}};
  }
  nlohmann::json timings;
  for (const auto& [stage, seconds] : r.timings) timings[stage] = seconds;
  out["timings"] = timings;
  return out;
}

void print_report(const MatchReport& r, const MatchOptions& options) {
  const auto changes = [](const isopart::LoadedMesh& mesh, const isopart::ShapeDescriptor& shape) {
    return input_changes_text(
        input_changes(mesh, shape.measured_vertex_count, shape.measured_notch_faces));
  };
  fmt::print("source {}: {} vertices, {} samples\n  input: {}\n",
             isopart_cli::printable(options.source_path), r.source.mesh.vertex_count(),
             r.source_shape.samples.size(), changes(r.source, r.source_shape));
  fmt::print("target {}: {} vertices, {} samples\n  input: {}\n\n",
             isopart_cli::printable(options.target_path), r.target.mesh.vertex_count(),
             r.target_shape.samples.size(), changes(r.target, r.target_shape));
  isopart_cli::Table table({"candidate", "D_iso(1)", "D_iso(2)", "kappa", "verification", "D^_iso",
                            "orient.", "dense", ""});
  const std::size_t shown = std::min(r.candidates.size(), static_cast<std::size_t>(options.top));
  for (std::size_t c = 0; c < r.candidates.size(); ++c) {
    if (c >= shown && static_cast<int>(c) != r.result.chosen) continue;
    const isopart::MatchCandidate& candidate = r.result.candidates[c];
    table.add(
        {fmt::format("{}", c), fmt::format("{:.4f}", r.candidates[c].d_iso1),
         fmt::format("{:.4f}", r.candidates[c].d_iso2), fmt::format("{:.4f}", candidate.kappa),
         fmt::format("{:.3f}{}", candidate.verification.score, candidate.shortlisted ? "" : "*"),
         fmt::format("{:.4f}", candidate.dense.dhat_iso),
         fmt::format("{:+.2f}", candidate.orientation),
         fmt::format("{}", candidate.dense.pairs.size()),
         std::string(candidate.mirror_composed ? "mirror-composed " : "") +
             (int(c) == r.result.chosen ? "<- chosen" : "")});
  }
  table.print();
  const std::size_t hidden =
      r.candidates.size() - shown - (r.result.chosen >= static_cast<int>(shown) ? 1 : 0);
  if (hidden > 0)
    fmt::print("... {} more candidates (--top {} shows every one; --json lists them all)\n", hidden,
               r.candidates.size());
  fmt::print(
      "(candidates numbered as in --json's candidates[i] and chosen; verification: the "
      "verification score, inliers / (source dense samples + unexplained target samples); * "
      "screened only, not shortlisted)\n");
  fmt::print("\nsparse map (source vertex -> target vertex):");
  for (const auto& [s, t] : r.chosen().sparse) fmt::print(" {}->{}", s, t);
  fmt::print("\nkappa (source scale / target scale) = {:.4f}\n", r.result.kappa());
  if (r.d_grd_sparse) {
    fmt::print("D_grd sparse = {:.4f}, dense = {:.4f}\n", *r.d_grd_sparse, *r.d_grd_dense);
    const isopart::VertexMapScore s = isopart::vertex_map_score(*r.vertex_map_errors);
    fmt::print(
        "per-vertex error x100 / sqrt(area) = {:.2f} (mean over mapped vertices); within "
        "0.05 {:.1f} %, 0.1 {:.1f} %, 0.25 {:.1f} %; mapped {:.1f} % of {} vertices with a "
        "truth\n",
        s.mean_error_x100, 100 * s.within_005, 100 * s.within_01, 100 * s.within_025,
        100 * s.mapped_fraction, s.with_truth);
  }
  // In the JSON's order (its keys sort), so that both list the stages alike.
  std::vector<std::pair<std::string, double>> timings = r.timings;
  std::sort(timings.begin(), timings.end());
  fmt::print("timings (s):");
  for (const auto& [stage, seconds] : timings) fmt::print(" {} {:.3f}", stage, seconds);
  fmt::print("\n");
}

// The page beside the report; an empty string when written, else the reason.
std::string write_page(const MatchReport& r, const MatchOptions& options) {
  try {
    isopart_cli::write_match_page(
        {options.source_path, options.target_path, r.source.mesh, r.source_shape, r.target.mesh,
         r.target_shape, r.result, r.vertex_image, r.chosen().d_iso1, r.d_grd_dense.value_or(-1.0)},
        options.html);
    return {};
  } catch (const std::exception& e) {
    return e.what();
  }
}

void run_match(const MatchOptions& options) {
  const MatchReport report = match_report(options);
  // The report is printed all the same when the view cannot be written.
  const std::string view_error = options.html.empty() ? "" : write_page(report, options);
  if (options.json)
    isopart_cli::print_json(report_json(report, options));
  else
    print_report(report, options);
  if (!view_error.empty()) {
    fmt::print(stderr, "isopart match: view not written: {}\n", isopart_cli::printable(view_error));
    throw ExitStatus{1};
  }
  if (!options.html.empty() && !options.json)
    fmt::print("view: {} (open it in a browser)\n", isopart_cli::printable(options.html));
}

}  // namespace

void add_match_command(CLI::App& app) {
  auto options = std::make_shared<MatchOptions>();
  CLI::App* cmd = app.add_subcommand("match", "Match a (partial) source mesh into a target mesh");
  cmd->add_option("SOURCE", options->source_path, "source (query) mesh")->required();
  cmd->add_option("TARGET", options->target_path, "target (complete) mesh")->required();
  isopart_cli::add_match_options(*cmd, options->match);
  cmd->add_option("--geodesics", options->backend, "geodesic backend: heat or dijkstra")
      ->check(CLI::IsMember({"heat", "dijkstra"}));
  cmd->add_option("--radius-factor", options->radius_factor,
                  fmt::format("dense radius r = f sqrt(A/pi) of both descriptors (default {}, the "
                              "paper's {} with --paper)",
                              isopart::pair_match_radius_factor,
                              isopart::DescriptorParams{}.dense_radius_factor))
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--open-notches", options->open_notches,
                "measure an open mesh's paths as a store does, without closing its boundary "
                "notches first (closed by default, not with --paper)");
  cmd->add_option(
      "--gt", options->ground_truth_path,
      "ground truth: line i = target vertex of source vertex i (D_grd and the per-vertex "
      "error)");
  cmd->add_option("--html", options->html,
                  "write a self-contained HTML page: the source beside the target in 3D");
  cmd->add_option("--top", options->top,
                  "candidates listed in the table, in search order, and the chosen one (--json "
                  "lists every one)")
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "print one JSON object");
  cmd->callback([options] {
    isopart_cli::require_at_least("--top", options->top, 1);
    run_match(*options);
  });
}
