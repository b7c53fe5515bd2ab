// `isopart match SOURCE TARGET`: the paper's pipeline on one pair of mesh files.
#include <fmt/core.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "evaluation.hpp"
#include "match.hpp"
#include "match_options.hpp"
#include "mesh_io.hpp"
#include "report_format.hpp"
#include "result_pages.hpp"
#include "stopwatch.hpp"

namespace {

struct MatchOptions {
  std::string source_path, target_path, ground_truth_path, html;
  isopart_cli::MatchOptions match;
  std::string backend = "heat";
  double radius_factor = isopart::DescriptorParams{}.dense_radius_factor;
  bool json = false;
};

void run_match(const MatchOptions& options) {
  using namespace isopart;
  nlohmann::json timings;
  auto start = std::chrono::steady_clock::now();
  const LoadedMesh source = load_mesh(options.source_path);
  const LoadedMesh target = load_mesh(options.target_path);
  timings["load"] = seconds_since(start);

  DescriptorParams descriptor_params;
  descriptor_params.backend = parse_geodesic_backend(options.backend);
  descriptor_params.dense_radius_factor = options.radius_factor;
  start = std::chrono::steady_clock::now();
  // A mesh the geodesics refuse is the file's problem: say which file.
  const auto describe = [&](const Mesh& mesh, const std::string& path) {
    try {
      return describe_shape(mesh, descriptor_params);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("{}: {}", path, e.what()));
    }
  };
  const ShapeDescriptor source_shape = describe(source.mesh, options.source_path);
  const ShapeDescriptor target_shape = describe(target.mesh, options.target_path);
  timings["feature_selection"] = seconds_since(start);

  const MatchParams params = isopart_cli::match_params(options.match, target_shape.samples.size());
  // Too small a mesh is the file's problem: say which file.
  if (source_shape.samples.size() < params.source_samples)
    throw std::invalid_argument(
        fmt::format("{}: too small, yields {} samples where M = {} are needed", options.source_path,
                    source_shape.samples.size(), params.source_samples));
  if (target_shape.samples.size() < params.target_extremities)
    throw std::invalid_argument(
        fmt::format("{}: too small, yields {} samples where N = {} are needed", options.target_path,
                    target_shape.samples.size(), params.target_extremities));
  const MatchResult result = match_shapes(source_shape, target_shape, params);
  timings["combinatorial"] = result.seconds_combinatorial;
  timings["dense"] = result.seconds_dense;

  const auto& gs = source_shape.samples.geodesics;
  const auto& gt = target_shape.samples.geodesics;
  const int m = params.source_samples;
  const Eigen::MatrixXd gs_m = gs.topLeftCorner(m, m);
  const int n = params.target_extremities;
  const Eigen::MatrixXd gt_n = gt.topLeftCorner(n, n);

  nlohmann::json out;
  out["source"] = {{"file", options.source_path},
                   {"vertices", source.mesh.vertex_count()},
                   {"components", source.report.components},
                   {"samples", source_shape.samples.size()}};
  out["target"] = {{"file", options.target_path},
                   {"vertices", target.mesh.vertex_count()},
                   {"components", target.report.components},
                   {"samples", target_shape.samples.size()}};
  out["parameters"] = {{"M", m},
                       {"N", n},
                       {"K", params.candidates},
                       {"measure", options.match.measure},
                       {"verify", params.verify},
                       {"orientation_step", params.use_orientation},
                       {"geodesics", options.backend},
                       {"radius_factor", options.radius_factor}};
  nlohmann::json candidates = nlohmann::json::array();
  for (const MatchCandidate& c : result.candidates) {
    const SampleCorrespondence pairs = sample_pairs(c.sparse);
    // A mirror-composed map may reach beyond the first N target samples.
    int extent = n;
    for (const auto& [s, t] : pairs) extent = std::max(extent, t + 1);
    const Eigen::MatrixXd gt_extent = gt.topLeftCorner(extent, extent);
    candidates.push_back({{"d_iso1", scale_invariant_distortion(gs_m, gt_extent, pairs)},
                          {"d_iso2", normalized_geodesic_distortion(gs_m, gt_extent, pairs)},
                          {"kappa", c.kappa},
                          {"orientation", c.orientation},
                          {"mirror_composed", c.mirror_composed},
                          {"refined", c.refined},
                          {"verification", c.verification.score},
                          {"pair_consistency", c.verification.pair_consistency},
                          {"fit", c.verification.fit},
                          {"dhat_iso", c.dense.dhat_iso},
                          {"dense_size", c.dense.pairs.size()},
                          {"sparse", to_file_vertices(pairs, source_shape, target_shape)}});
  }
  const SampleCorrespondence chosen_sparse = sample_pairs(result.sparse());
  out["candidates"] = candidates;
  out["chosen"] = result.chosen;
  out["kappa"] = result.kappa();
  out["d_iso1"] = candidates[result.chosen]["d_iso1"];
  out["d_iso2"] = candidates[result.chosen]["d_iso2"];
  out["dhat_iso"] = result.dense().dhat_iso;
  out["verification"] = result.score();
  out["orientation"] = result.best().orientation;
  out["sparse"] = to_file_vertices(chosen_sparse, source_shape, target_shape);
  out["dense"] = to_file_vertices(result.dense().pairs, source_shape, target_shape);

  if (!options.ground_truth_path.empty()) {
    start = std::chrono::steady_clock::now();
    const std::vector<int> truth = read_ground_truth(options.ground_truth_path);
    const auto solver = make_geodesic_solver(target.mesh, descriptor_params.backend);
    const double max_geodesic = target_shape.samples.max_geodesic;
    out["d_grd_sparse"] =
        ground_truth_distortion(out["sparse"], truth, target.mesh, *solver, max_geodesic);
    out["d_grd_dense"] =
        ground_truth_distortion(out["dense"], truth, target.mesh, *solver, max_geodesic);
    timings["evaluation"] = seconds_since(start);
  }
  out["timings"] = timings;
  // The report is printed all the same when the view cannot be written.
  std::string view_error;
  if (!options.html.empty()) {
    try {
      isopart_cli::write_match_page(
          {options.source_path, options.target_path, source.mesh, source_shape, target.mesh,
           target_shape, result, out["d_iso1"],
           out.contains("d_grd_dense") ? double(out["d_grd_dense"]) : -1.0},
          options.html);
    } catch (const std::exception& e) {
      view_error = e.what();
    }
  }
  const auto report_view = [&] {
    if (view_error.empty()) return;
    fmt::print(stderr, "isopart match: view not written: {}\n", isopart_cli::printable(view_error));
    throw ExitStatus{1};
  };

  if (options.json) {
    fmt::print("{}\n", out.dump(2));
    report_view();
    return;
  }
  fmt::print("source {}: {} vertices, {} samples\n", options.source_path,
             source.mesh.vertex_count(), source_shape.samples.size());
  fmt::print("target {}: {} vertices, {} samples\n\n", options.target_path,
             target.mesh.vertex_count(), target_shape.samples.size());
  isopart_cli::Table table(
      {"candidate", "D_iso(1)", "D_iso(2)", "kappa", "verified", "D^_iso", "orient.", "dense", ""});
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const MatchCandidate& candidate = result.candidates[c];
    table.add({fmt::format("{}", c + 1), fmt::format("{:.4f}", double(candidates[c]["d_iso1"])),
               fmt::format("{:.4f}", double(candidates[c]["d_iso2"])),
               fmt::format("{:.4f}", candidate.kappa),
               fmt::format("{:.3f}{}", candidate.verification.score, candidate.refined ? "" : "*"),
               fmt::format("{:.4f}", candidate.dense.dhat_iso),
               fmt::format("{:+.2f}", candidate.orientation),
               fmt::format("{}", candidate.dense.pairs.size()),
               std::string(candidate.mirror_composed ? "mirror-composed " : "") +
                   (int(c) == result.chosen ? "<- chosen" : "")});
  }
  table.print();
  fmt::print(
      "(verified: fraction of the source's dense samples in a geodesically consistent map; "
      "* screened only, not fully refined)\n");
  fmt::print("\nsparse map (source vertex -> target vertex):");
  for (const auto& pair : out["sparse"]) fmt::print(" {}->{}", int(pair[0]), int(pair[1]));
  fmt::print("\nkappa (source scale / target scale) = {:.4f}\n", double(out["kappa"]));
  if (out.contains("d_grd_sparse"))
    fmt::print("D_grd sparse = {:.4f}, dense = {:.4f}\n", double(out["d_grd_sparse"]),
               double(out["d_grd_dense"]));
  fmt::print("timings (s):");
  for (const auto& [stage, seconds] : timings.items())
    fmt::print(" {} {:.3f}", stage, double(seconds));
  fmt::print("\n");
  report_view();
  if (!options.html.empty())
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
                  "dense radius r = f sqrt(A/pi) of both descriptors");
  cmd->add_option("--gt", options->ground_truth_path,
                  "ground truth: line i = target vertex of source vertex i");
  cmd->add_option("--html", options->html,
                  "write a self-contained HTML page: the source beside the target in 3D");
  cmd->add_flag("--json", options->json, "print one JSON object");
  cmd->callback([options] { run_match(*options); });
}
