// `isopart bench [COLLECTION] --out DIR`: the benchmark reports of a labelled collection
// (retrieval, correspondence in the form of the paper's Table 1, dense error curve,
// speed) written to DIR as report.md, report.json and SVG plots. Without a collection,
// the preset's synthetic collection is generated into DIR/collection.
#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "bench_pages.hpp"
#include "bench_report.hpp"
#include "bench_run.hpp"
#include "commands.hpp"
#include "match_options.hpp"
#include "progress_line.hpp"
#include "report_format.hpp"

namespace {

struct BenchCommandOptions {
  std::string collection;
  std::string out = "bench-report";
  std::string database;
  isopart_cli::MatchOptions match;
  bool json = false;
  bool no_probes = false;
  bool html = false;
  int partials = 0, range_scans = 0, hold_out = 0;
  unsigned query_seed = 1;
  std::string classes_from;
  std::string symmetry_from;
  isopart::bench::BenchOptions bench;
};

void print_summary(const isopart::bench::BenchResults& r,
                   const std::vector<std::filesystem::path>& files) {
  using isopart::bench::PairType;
  const auto& s = r.retrieval.overall;
  if (s.queries == 0)
    fmt::print("retrieval: not measured (no partial scan ran as a query)\n");
  else
    fmt::print(
        "retrieval, {} queries over {} stored shapes: P@1 {:.3f}  FT {:.3f}  ST {:.3f}  "
        "DCG {:.3f}  mAP {:.3f}\n",
        s.queries, r.stored_shapes, s.nearest_neighbour, s.first_tier, s.second_tier, s.dcg,
        s.mean_average_precision);
  for (const auto& row : r.correspondence.rows) {
    if (row.group != "all" || row.type == PairType::hybrid) continue;
    fmt::print(
        "{} pairs ({}), D1 search: dense D_grd {} (without flips {}, {} pairs), "
        "dense flips {}/{} (of pairs with a mirror map)\n",
        to_string(row.type), row.d1.pairs, isopart::bench::figure_text(row.d1.dense_d_grd),
        isopart::bench::figure_text(row.d1.dense_d_grd_unflipped), row.d1.unflipped,
        row.d1.dense_flips, row.d1.flips_known);
  }
  for (const auto& row : r.pipelines) {
    const auto& a = row.isopart;
    const auto& b = row.paper;
    fmt::print(
        "{:<15} isopart / paper: P@1 {} / {}, mAP {} / {}, stage-1 recall {} / {}; chosen map "
        "right {} / {} of {}, right candidate {} / {}; per-vertex error x100 {} / {}, within "
        "0.1 {} / {}\n",
        row.group, isopart::bench::figure_text(a.nearest_neighbour),
        isopart::bench::figure_text(b.nearest_neighbour),
        isopart::bench::figure_text(a.mean_average_precision),
        isopart::bench::figure_text(b.mean_average_precision),
        isopart::bench::figure_text(a.stage1_recall), isopart::bench::figure_text(b.stage1_recall),
        a.chosen_right, b.chosen_right, a.with_truth, a.right_candidate, b.right_candidate,
        isopart::bench::figure_text(a.vertex_error_x100, 2),
        isopart::bench::figure_text(b.vertex_error_x100, 2),
        isopart::bench::figure_text(a.vertex_within_0_1),
        isopart::bench::figure_text(b.vertex_within_0_1));
  }
  fmt::print("{:.1f} s in all; report: {}\n", r.total_seconds, files.front().string());
}

// The progress line of a terminal: the stage, done/total, its elapsed time and the time
// left at its rate so far.
class StageProgress {
 public:
  void operator()(const std::string& stage, int done, int total) {
    const auto now = std::chrono::steady_clock::now();
    if (stage != stage_) stage_ = stage, start_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const std::string eta = done > 0 && done < total
                                ? isopart::format_duration(elapsed / done * (total - done))
                                : "-:--";
    fmt::print(stderr, "\rbench: {} {}/{}  {} elapsed  ETA {}\033[K", stage, done, total,
               isopart::format_duration(elapsed), eta);
    if (done == total) fmt::print(stderr, "\n");
  }

 private:
  std::string stage_;
  std::chrono::steady_clock::time_point start_{};
};

// The queries `isopart bench DIR --partials P ...` cuts from a folder of real meshes, by
// the project owner's protocol: crops keep 45-75 % of the area in one piece, range scans
// are one view without depth noise in the original triangulation, both rescaled by a
// log-uniform factor in 0.2-3.
isopart::synth::FolderQueryOptions folder_queries(const BenchCommandOptions& options) {
  isopart::synth::FolderQueryOptions q;
  q.partials = options.partials;
  q.range_scans = options.range_scans;
  q.hold_out = options.hold_out;
  q.seed = options.query_seed;
  if (!options.classes_from.empty())
    q.classes = isopart::synth::read_classes_file(options.classes_from);
  if (!options.symmetry_from.empty())
    q.symmetry = isopart::synth::read_symmetry_file(options.symmetry_from);
  q.partial.min_fraction = 0.45;
  q.partial.max_fraction = 0.75;
  q.partial.hole_probability = 0;
  q.partial.remesh_probability = 0;
  q.partial.min_scale = q.range_scan.min_scale = 0.2;
  q.partial.max_scale = q.range_scan.max_scale = 3;
  q.range_scan.depth_noise = 0;
  q.range_scan.remesh_probability = 0;
  return q;
}

void run_bench(BenchCommandOptions& options) {
  auto& bench = options.bench;
  if (options.partials + options.range_scans + options.hold_out > 0)
    bench.folder_queries = folder_queries(options);
  bench.collection = options.collection;
  bench.out = options.out;
  bench.database = options.database;
  bench.match = isopart_cli::match_params(options.match);
  if (options.match.paper) bench.survivors_by = isopart::SurvivorSelection::distortion;
  if (options.no_probes) bench.speed_probe_vertices = {0};
  const bool show_progress = !options.json && isatty(STDERR_FILENO) == 1;
  if (show_progress) bench.progress = StageProgress{};
  const isopart::bench::BenchResults results = isopart::bench::run_bench(bench);
  auto files = isopart::bench::write_report(results, bench.out);
  if (options.html) files.push_back(isopart_cli::write_bench_pages(results, bench.out));
  if (options.json) {
    isopart_cli::print_json(isopart::bench::report_json(results));
  } else {
    print_summary(results, files);
    if (options.html) fmt::print("HTML report with 3D views: {}\n", files.back().string());
  }
  // The report is written either way; what was left out is named, one line each.
  for (const std::string& failure : results.failures) fmt::print(stderr, "{}\n", failure);
  if (!results.failures.empty()) throw ExitStatus{1};
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto options = std::make_shared<BenchCommandOptions>();
  auto& bench = options->bench;
  CLI::App* command = app.add_subcommand(
      "bench",
      "Benchmark reports of a labelled collection: retrieval (P@1, tiers, DCG, mAP, "
      "precision-recall), correspondence (the paper's Table 1, flips, error curve) and speed");
  CLI::Option* collection =
      command
          ->add_option("COLLECTION", options->collection,
                       "Folder with manifest.json (isopart synth) or TOSCA/SCAPE-style OFF files; "
                       "default: generate the preset's synthetic collection")
          ->check(CLI::ExistingDirectory);
  command->add_option("-o,--out", options->out, "Report folder")->capture_default_str();
  command->add_option("--db", options->database, "Index database (default OUT/index.db)");
  command
      ->add_option("--preset", bench.preset,
                   "small (about 15 s on 2 cores), medium (about 30 s), large (about 2 min) or "
                   "real-like (10 classes with near duplicates, plane cuts and range scans; "
                   "about 3 min)")
      ->check(CLI::IsMember(isopart::bench::bench_preset_names()))
      ->capture_default_str();
  command
      ->add_option("--seed", bench.seed,
                   "Seed of the preset's collection (default: the preset's own, 1); other "
                   "seeds give other poses, cuts and scans of the same classes")
      ->excludes(collection);
  const auto needs_folder = [&](CLI::Option* option) {
    option->needs(collection)->check(CLI::NonNegativeNumber);
  };
  needs_folder(command->add_option(
      "--partials", options->partials,
      "With a folder of meshes: cut this many plane-cut crops per class from its stored "
      "models (instance queries), and as many from its held-out ones (class queries), into "
      "OUT/collection (45-75 % of the area, scale 0.2-3), and benchmark those"));
  needs_folder(command->add_option(
      "--range-scans", options->range_scans,
      "With a folder of meshes: the same for single-view range scans (no depth noise, the "
      "original triangulation)"));
  needs_folder(command->add_option(
      "--hold-out", options->hold_out,
      "With a folder of meshes: models per class kept out of the store as the sources of "
      "class queries"));
  command
      ->add_option("--classes-from", options->classes_from,
                   "With a folder of meshes: a file of \"NAME CLASS\" lines (default: the "
                   "name without trailing digits)")
      ->check(CLI::ExistingFile)
      ->needs(collection);
  command
      ->add_option("--symmetry-from", options->symmetry_from,
                   "With a folder of meshes: a file of \"NAME A B\" lines, symmetric pairs of "
                   "landmark vertices (NAME a shape or a prefix ending in '*'): those shapes "
                   "get mirror maps, and flipped maps are told from wrong ones")
      ->check(CLI::ExistingFile)
      ->needs(collection);
  command->add_option("--query-seed", options->query_seed, "Seed of the cut queries")
      ->needs(collection)
      ->capture_default_str();
  isopart_cli::add_match_options(*command, options->match);
  command->add_option("--survivors", bench.survivors, "Stage-1 survivors matched per query (R)")
      ->capture_default_str();
  isopart_cli::add_hidden_alias(*command, "--refine", bench.survivors);
  isopart_cli::add_threads_option(*command, "-j,--threads", bench.threads,
                                  "Indexing and matching workers")
      ->capture_default_str();
  command->add_flag("--force-index", bench.force_index, "Reindex every shape (measures indexing)");
  command->add_option("--probe-vertices", bench.speed_probe_vertices,
                      "Mesh sizes of the speed probes (default: the preset's)");
  command->add_flag("--no-probes", options->no_probes, "Skip the speed probes");
  command->add_flag("!--no-paper", bench.compare_paper,
                    "Do not run the paper's pipeline beside isopart's");
  command->add_flag("--html", options->html,
                    "Also write report.html, linking 3D views of the best and worst query");
  command->add_flag("--json", options->json, "No progress; print report.json to stdout");
  command->callback([options] { run_bench(*options); });
}
