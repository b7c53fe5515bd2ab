// `isopart match SOURCE TARGET`: the paper's pipeline on one pair of mesh files.
#include <fmt/core.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "evaluation.hpp"
#include "match.hpp"
#include "mesh_io.hpp"
#include "report_format.hpp"
#include "stopwatch.hpp"

namespace {

struct MatchOptions {
  std::string source_path, target_path, ground_truth_path;
  int m = 5, n = 0, k = 5;  // n = 0: the default N
  std::string measure = "d1", backend = "heat";
  double radius_factor = 0.17;
  bool json = false;
  bool paper = false;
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

  MatchParams params;
  params.source_samples = options.m;
  params.target_extremities = target_extremities_for(options.n, options.paper);
  if (options.n == 0)  // the default N, at most what a small target has
    params.target_extremities = std::min(params.target_extremities, target_shape.samples.size());
  params.candidates = options.k;
  params.measure = parse_distortion_measure(options.measure);
  params.dense_radius_factor = options.radius_factor;
  params.use_orientation = !options.paper;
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
  const Eigen::MatrixXd gs_m = gs.topLeftCorner(options.m, options.m);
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
  out["parameters"] = {{"M", options.m},
                       {"N", n},
                       {"K", options.k},
                       {"measure", options.measure},
                       {"geodesics", options.backend},
                       {"radius_factor", options.radius_factor}};
  nlohmann::json candidates = nlohmann::json::array();
  for (std::size_t c = 0; c < result.candidates.size(); ++c) {
    const SampleCorrespondence pairs = sample_pairs(result.candidates[c]);
    candidates.push_back({{"d_iso1", scale_invariant_distortion(gs_m, gt_n, pairs)},
                          {"d_iso2", normalized_geodesic_distortion(gs_m, gt_n, pairs)},
                          {"kappa", result.kappas[c]},
                          {"orientation", result.orientations[c]},
                          {"mirror_composed", int(c) == int(result.candidates.size()) - 1 &&
                                                  result.mirrored_from >= 0},
                          {"dhat_iso", result.dense_maps[c].dhat_iso},
                          {"dense_size", result.dense_maps[c].pairs.size()},
                          {"sparse", to_file_vertices(pairs, source_shape, target_shape)}});
  }
  const SampleCorrespondence chosen_sparse = sample_pairs(result.sparse());
  out["candidates"] = candidates;
  out["chosen"] = result.chosen;
  out["kappa"] = result.kappa();
  out["d_iso1"] = candidates[result.chosen]["d_iso1"];
  out["d_iso2"] = candidates[result.chosen]["d_iso2"];
  out["dhat_iso"] = result.dense().dhat_iso;
  out["orientation"] = result.orientations[result.chosen];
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

  if (options.json) {
    fmt::print("{}\n", out.dump(2));
    return;
  }
  fmt::print("source {}: {} vertices, {} samples\n", options.source_path,
             source.mesh.vertex_count(), source_shape.samples.size());
  fmt::print("target {}: {} vertices, {} samples\n\n", options.target_path,
             target.mesh.vertex_count(), target_shape.samples.size());
  isopart_cli::Table table(
      {"candidate", "D_iso(1)", "D_iso(2)", "kappa", "D^_iso", "orient.", "dense", ""});
  for (std::size_t c = 0; c < candidates.size(); ++c)
    table.add({fmt::format("{}", c + 1), fmt::format("{:.4f}", double(candidates[c]["d_iso1"])),
               fmt::format("{:.4f}", double(candidates[c]["d_iso2"])),
               fmt::format("{:.4f}", double(candidates[c]["kappa"])),
               fmt::format("{:.4f}", double(candidates[c]["dhat_iso"])),
               fmt::format("{:+.2f}", double(candidates[c]["orientation"])),
               fmt::format("{}", size_t(candidates[c]["dense_size"])),
               std::string(candidates[c]["mirror_composed"] ? "mirror-composed " : "") +
                   (int(c) == result.chosen ? "<- chosen" : "")});
  table.print();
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
}

}  // namespace

void add_match_command(CLI::App& app) {
  auto options = std::make_shared<MatchOptions>();
  CLI::App* cmd = app.add_subcommand("match", "Match a (partial) source mesh into a target mesh");
  cmd->add_option("SOURCE", options->source_path, "source (query) mesh")->required();
  cmd->add_option("TARGET", options->target_path, "target (complete) mesh")->required();
  cmd->add_option("-M,--source-samples", options->m, "source samples matched (M)")
      ->check(CLI::Range(3, 8));
  cmd->add_option("-N,--extremities", options->n,
                  "target extremities (N; default 16, the paper's 10 with --paper)")
      ->check(CLI::Range(3, 20));
  cmd->add_option("-K,--candidates", options->k, "sparse candidates densified (K)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--measure", options->measure, "search measure: d1 (eq. 1) or d2 (eq. 4)")
      ->check(CLI::IsMember({"d1", "d2"}));
  cmd->add_option("--geodesics", options->backend, "geodesic backend: heat or dijkstra")
      ->check(CLI::IsMember({"heat", "dijkstra"}));
  cmd->add_option("--radius-factor", options->radius_factor, "dense radius r = f sqrt(A/pi)");
  cmd->add_option("--gt", options->ground_truth_path,
                  "ground truth: line i = target vertex of source vertex i");
  cmd->add_flag("--paper", options->paper,
                "choose by D^_iso alone, as the paper (no orientation step)");
  cmd->add_flag("--json", options->json, "print one JSON object");
  cmd->callback([options] { run_match(*options); });
}
