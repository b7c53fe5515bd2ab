// synth_accuracy: D_grd (eq. 8) of the engine's matcher on a collection with ground
// truth — partial -> complete matches within a class (target: another pose than the
// partial's source) and complete pairs (each pose to the next pose of its class) — with
// left/right flips counted through the class mirror map: a result is a flip when D_grd
// against the mirrored ground truth is smaller than against the ground truth.
#include <fmt/core.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>

#include "collection_reader.hpp"
#include "correspondence_evaluation.hpp"
#include "match.hpp"
#include "mesh_io.hpp"
#include "stopwatch.hpp"
#include "summary_statistics.hpp"

namespace {

using namespace isopart;
using namespace isopart::synth;

struct Options {
  std::string collection;
  std::string backend = "heat";
  std::string measure = "d1";
  int m = 5, n = 0, k = 5;      // n = 0: the default N
  int max_partials = -1;        // -1: all
  int max_complete_pairs = -1;  // -1: all
  bool paper_rule = false;      // choose by least D^_iso only (no orientation step)
  std::string json_path;
};

using bench::CorrespondencePair;
using bench::MatchEvaluation;

using bench::mean_of;
using bench::median_of;

// Flips as "flipped/measured" (measured: the target has a mirror map).
std::string flips_text(int flipped, int measured) {
  return measured ? fmt::format("{}/{}", flipped, measured) : std::string("n/a");
}

void summarize(const std::string& group, const std::vector<CorrespondencePair>& jobs,
               const std::vector<MatchEvaluation>& outcomes, bool partial,
               nlohmann::json& summary) {
  std::vector<double> sparse, dense, dense_unflipped, best, kappa_error;
  int sparse_flips = 0, dense_flips = 0, flips_measured = 0, dense_good = 0, count = 0;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if ((jobs[j].type == bench::PairType::partial) != partial) continue;
    const MatchEvaluation& o = outcomes[j];
    ++count;
    sparse.push_back(o.d_grd_sparse);
    dense.push_back(o.d_grd_dense);
    dense_unflipped.push_back(std::isnan(o.d_grd_dense_mirrored)
                                  ? o.d_grd_dense
                                  : std::min(o.d_grd_dense, o.d_grd_dense_mirrored));
    best.push_back(o.best_candidate_d_grd_sparse);
    kappa_error.push_back(std::abs(o.kappa / o.kappa_true - 1));
    flips_measured += o.flip_known();
    sparse_flips += o.sparse_flip();
    dense_flips += o.dense_flip();
    dense_good += o.d_grd_dense <= 0.1;
  }
  if (count == 0) return;
  fmt::print(
      "{:<18} {:>3} | {:>6.3f} {:>6.3f} {:>6} | {:>6.3f} {:>6.3f} {:>6} {:>6} | {:>6.3f} | "
      "{:>6.3f} "
      "| {:>6.3f}\n",
      group, count, mean_of(sparse), median_of(sparse), flips_text(sparse_flips, flips_measured),
      mean_of(dense), median_of(dense), flips_text(dense_flips, flips_measured), dense_good,
      mean_of(dense_unflipped), mean_of(best), median_of(kappa_error));
  summary[group] = {{"count", count},
                    {"sparse_mean", mean_of(sparse)},
                    {"sparse_median", median_of(sparse)},
                    {"sparse_flips", sparse_flips},
                    {"dense_mean", mean_of(dense)},
                    {"dense_median", median_of(dense)},
                    {"dense_flips", dense_flips},
                    {"flips_measured", flips_measured},
                    {"dense_at_most_0.1", dense_good},
                    {"dense_mean_up_to_mirror", mean_of(dense_unflipped)},
                    {"best_candidate_sparse_mean", mean_of(best)},
                    {"kappa_relative_error_median", median_of(kappa_error)}};
}

// N for a run: `requested` when > 0, else the paper's 10 with its rule, else the default.
int target_extremities_for(int requested, bool paper_rule) {
  if (requested > 0) return requested;
  return paper_rule ? paper_target_extremities : MatchParams{}.target_extremities;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{
      "D_grd of isopart's matcher on a collection with ground truth (synth or TOSCA-style)"};
  app.add_option("COLLECTION", options.collection, "Folder with manifest.json, or of OFF files")
      ->required();
  app.add_option("--geodesics", options.backend, "heat or dijkstra")->capture_default_str();
  app.add_option("--measure", options.measure, "d1 or d2")->capture_default_str();
  app.add_option("-M", options.m, "Source samples")->capture_default_str();
  app.add_option("-N", options.n,
                 fmt::format("Target extremities (default {}, {} with --paper-rule)",
                             stored_extremity_count, paper_target_extremities));
  app.add_option("-K", options.k, "Sparse candidates")->capture_default_str();
  app.add_option("--partials", options.max_partials, "At most this many partial matches (-1: all)")
      ->capture_default_str();
  app.add_option("--complete-pairs", options.max_complete_pairs,
                 "At most this many complete pairs (-1: all)")
      ->capture_default_str();
  app.add_flag("--paper-rule", options.paper_rule,
               "Choose among the K candidates by least D^_iso only (eq. 7), without the "
               "engine's orientation step");
  app.add_option("--json", options.json_path, "Also write every match and the summary here");
  CLI11_PARSE(app, argc, argv);

  const Collection collection = read_collection(options.collection);
  bench::PairPlanOptions plan;
  plan.max_partials = options.max_partials;
  plan.max_complete_pairs = options.max_complete_pairs;
  const std::vector<CorrespondencePair> jobs =
      bench::plan_correspondence_pairs(collection.manifest, plan);
  DescriptorParams descriptor_params;
  descriptor_params.backend = parse_geodesic_backend(options.backend);
  MatchParams match_params;
  match_params.source_samples = options.m;
  match_params.target_extremities = target_extremities_for(options.n, options.paper_rule);
  match_params.candidates = options.k;
  match_params.measure = parse_distortion_measure(options.measure);
  match_params.use_orientation = !options.paper_rule;

  // Load and describe every shape involved once.
  std::vector<const ManifestEntry*> files;
  for (const CorrespondencePair& job : jobs)
    for (const ManifestEntry* e : {job.source, job.target})
      if (std::find(files.begin(), files.end(), e) == files.end()) files.push_back(e);
  std::vector<Mesh> meshes(files.size());
  std::vector<ShapeDescriptor> descriptors(files.size());
  tbb::parallel_for(std::size_t{0}, files.size(), [&](std::size_t f) {
    meshes[f] = load_mesh(collection.path_of(files[f]->file).string()).mesh;
    descriptors[f] = describe_shape(meshes[f], descriptor_params);
  });
  auto index_of = [&](const ManifestEntry* e) {
    return static_cast<std::size_t>(std::find(files.begin(), files.end(), e) - files.begin());
  };

  std::vector<MatchEvaluation> outcomes(jobs.size());
  std::vector<double> match_seconds(jobs.size());
  tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t j) {
    const CorrespondencePair& job = jobs[j];
    const std::size_t s = index_of(job.source), t = index_of(job.target);
    const auto start = std::chrono::steady_clock::now();
    const MatchResult result = match_shapes(descriptors[s], descriptors[t], match_params);
    const double seconds = seconds_since(start);
    const auto solver = make_geodesic_solver(meshes[t], descriptor_params.backend);
    const bench::PairTruth truth =
        bench::pair_truth(collection, job, meshes[s].vertex_count(), meshes[t].vertex_count());
    outcomes[j] =
        bench::evaluate_match(result, descriptors[s], descriptors[t], meshes[t], *solver, truth);
    outcomes[j].kappa_true = job.source->scale / job.target->scale;
    match_seconds[j] = seconds;
  });

  fmt::print("collection {}: {} matches, geodesics {}, measure {}, M={} N={} K={}, choice by {}\n",
             options.collection, jobs.size(), options.backend, options.measure, options.m,
             options.n, options.k,
             options.paper_rule ? "least D^_iso (paper)" : "orientation, then D^_iso (engine)");
  fmt::print("{:<16} {:<16} {:>5} {:>6} | {:>7} {:>7} {:>6} | {:>7} {:>4} | {:>7} {:>4} | {:>5}\n",
             "source", "target", "area", "scale", "kappa", "k_err", "dhat", "D_sp", "flip", "D_dn",
             "flip", "sec");
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const CorrespondencePair& job = jobs[j];
    const MatchEvaluation& o = outcomes[j];
    auto flip_text = [](double d, double mirrored_d) {
      return std::isnan(mirrored_d) ? std::string("?")
             : mirrored_d < d       ? std::string("yes")
                                    : std::string("");
    };
    fmt::print(
        "{:<16} {:<16} {:>5.2f} {:>6.3f} | {:>7.4f} {:>7.4f} {:>6.4f} | {:>7.4f} {:>4} | {:>7.4f} "
        "{:>4} | {:>5.2f}\n",
        job.source->name, job.target->name, job.source->area_fraction, job.source->scale, o.kappa,
        std::abs(o.kappa / o.kappa_true - 1), o.dhat_iso, o.d_grd_sparse,
        flip_text(o.d_grd_sparse, o.d_grd_sparse_mirrored), o.d_grd_dense,
        flip_text(o.d_grd_dense, o.d_grd_dense_mirrored), match_seconds[j]);
    rows.push_back({{"source", job.source->name},
                    {"target", job.target->name},
                    {"partial", job.type == bench::PairType::partial},
                    {"area_fraction", job.source->area_fraction},
                    {"scale", job.source->scale},
                    {"remeshed", job.source->remeshed},
                    {"cut", job.source->cut},
                    {"kappa", o.kappa},
                    {"kappa_true", o.kappa_true},
                    {"dhat_iso", o.dhat_iso},
                    {"dense_size", o.dense_size},
                    {"d_grd_sparse", o.d_grd_sparse},
                    {"d_grd_sparse_mirrored", o.d_grd_sparse_mirrored},
                    {"d_grd_dense", o.d_grd_dense},
                    {"d_grd_dense_mirrored", o.d_grd_dense_mirrored},
                    {"best_candidate_d_grd_sparse", o.best_candidate_d_grd_sparse},
                    {"seconds", match_seconds[j]}});
  }
  fmt::print(
      "\n{:<18} {:>3} | {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6} {:>6} | {:>6} | {:>6} | {:>6}\n",
      "group", "n", "sp:avg", "sp:med", "flips", "dn:avg", "dn:med", "flips", "dn<=.1", "dn:mir",
      "bestK", "k_err");
  nlohmann::json summary = nlohmann::json::object();
  summarize("partial->complete", jobs, outcomes, true, summary);
  summarize("complete pairs", jobs, outcomes, false, summary);
  fmt::print(
      "(sp/dn: sparse/dense D_grd; flips: mirrored truth fits better; dn:mir: dense D_grd up to "
      "mirror; bestK: least sparse D_grd among the K candidates; k_err: median |kappa/true - "
      "1|)\n");
  if (!options.json_path.empty()) {
    std::ofstream out(options.json_path);
    out << nlohmann::json{{"matches", rows}, {"summary", summary}}.dump(2) << '\n';
  }
  return 0;
}
