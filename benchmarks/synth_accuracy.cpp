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
#include "evaluation.hpp"
#include "match.hpp"
#include "mesh_io.hpp"

namespace {

using namespace isopart;
using namespace isopart::synth;

struct Options {
  std::string collection;
  std::string backend = "heat";
  std::string measure = "d1";
  int m = 5, n = 10, k = 5;
  int max_partials = -1;        // -1: all
  int max_complete_pairs = -1;  // -1: all
  bool paper_rule = false;      // choose by least D^_iso only (no orientation step)
  std::string json_path;
};

struct Job {
  const ManifestEntry* source;
  const ManifestEntry* target;
  bool partial;
};

struct Outcome {
  double d_sparse = NAN, d_sparse_mirrored = NAN, d_dense = NAN, d_dense_mirrored = NAN;
  double best_candidate_sparse = NAN;  // the least D_grd among the K sparse candidates
  double kappa = NAN, kappa_true = NAN, dhat_iso = NAN, seconds = 0;
  int dense_size = 0;
  bool sparse_flip() const { return d_sparse_mirrored < d_sparse; }
  bool dense_flip() const { return d_dense_mirrored < d_dense; }
};

std::vector<Job> plan(const Manifest& manifest, const Options& options) {
  std::map<std::string, std::vector<const ManifestEntry*>> completes;  // label -> by pose
  for (const auto& e : manifest.shapes)
    if (e.kind == "complete") completes[e.label].push_back(&e);
  for (auto& [label, list] : completes)
    std::stable_sort(list.begin(), list.end(),
                     [](const auto* a, const auto* b) { return a->pose < b->pose; });
  std::vector<Job> jobs;
  int partials = 0;
  for (const auto& e : manifest.shapes) {
    if (e.kind != "partial" || !completes.count(e.label)) continue;
    if (options.max_partials >= 0 && partials >= options.max_partials) break;
    const auto& list = completes[e.label];
    std::size_t target = static_cast<std::size_t>(e.source_pose) % list.size();
    for (std::size_t i = 0; i < list.size(); ++i)
      if (list[i]->name == e.source) target = (i + 1) % list.size();  // another pose
    jobs.push_back({&e, list[target], true});
    ++partials;
  }
  int pairs = 0;
  for (const auto& [label, list] : completes) {
    if (list.size() < 2) continue;
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (options.max_complete_pairs >= 0 && pairs >= options.max_complete_pairs) break;
      if (list.size() == 2 && i == 1) break;  // the only pair, once
      jobs.push_back({list[i], list[(i + 1) % list.size()], false});
      ++pairs;
    }
  }
  return jobs;
}

std::vector<int> mirrored(const std::vector<int>& truth, const std::vector<int>& mirror) {
  std::vector<int> result;
  for (const int t : truth)
    result.push_back(t >= 0 && t < static_cast<int>(mirror.size()) ? mirror[t] : -1);
  return result;
}

double median(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const std::size_t h = values.size() / 2;
  return values.size() % 2 ? values[h] : 0.5 * (values[h - 1] + values[h]);
}

double mean(const std::vector<double>& values) {
  double sum = 0;
  int count = 0;
  for (const double v : values)
    if (!std::isnan(v)) {
      sum += v;
      ++count;
    }
  return count ? sum / count : NAN;
}

// Flips as "flipped/measured" (measured: the target has a mirror map).
std::string flips_text(int flipped, int measured) {
  return measured ? fmt::format("{}/{}", flipped, measured) : std::string("n/a");
}

void summarize(const std::string& group, const std::vector<Job>& jobs,
               const std::vector<Outcome>& outcomes, bool partial, nlohmann::json& summary) {
  std::vector<double> sparse, dense, dense_unflipped, best, kappa_error;
  int sparse_flips = 0, dense_flips = 0, flips_measured = 0, dense_good = 0, count = 0;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (jobs[j].partial != partial) continue;
    const Outcome& o = outcomes[j];
    ++count;
    sparse.push_back(o.d_sparse);
    dense.push_back(o.d_dense);
    dense_unflipped.push_back(
        std::isnan(o.d_dense_mirrored) ? o.d_dense : std::min(o.d_dense, o.d_dense_mirrored));
    best.push_back(o.best_candidate_sparse);
    kappa_error.push_back(std::abs(o.kappa / o.kappa_true - 1));
    flips_measured += !std::isnan(o.d_dense_mirrored);
    sparse_flips += o.sparse_flip();
    dense_flips += o.dense_flip();
    dense_good += o.d_dense <= 0.1;
  }
  if (count == 0) return;
  fmt::print(
      "{:<18} {:>3} | {:>6.3f} {:>6.3f} {:>6} | {:>6.3f} {:>6.3f} {:>6} {:>6} | {:>6.3f} | "
      "{:>6.3f} "
      "| {:>6.3f}\n",
      group, count, mean(sparse), median(sparse), flips_text(sparse_flips, flips_measured),
      mean(dense), median(dense), flips_text(dense_flips, flips_measured), dense_good,
      mean(dense_unflipped), mean(best), median(kappa_error));
  summary[group] = {{"count", count},
                    {"sparse_mean", mean(sparse)},
                    {"sparse_median", median(sparse)},
                    {"sparse_flips", sparse_flips},
                    {"dense_mean", mean(dense)},
                    {"dense_median", median(dense)},
                    {"dense_flips", dense_flips},
                    {"flips_measured", flips_measured},
                    {"dense_at_most_0.1", dense_good},
                    {"dense_mean_up_to_mirror", mean(dense_unflipped)},
                    {"best_candidate_sparse_mean", mean(best)},
                    {"kappa_relative_error_median", median(kappa_error)}};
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
  app.add_option("-N", options.n, "Target extremities")->capture_default_str();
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
  const std::vector<Job> jobs = plan(collection.manifest, options);
  DescriptorParams descriptor_params;
  descriptor_params.backend = parse_geodesic_backend(options.backend);
  MatchParams match_params;
  match_params.source_samples = options.m;
  match_params.target_extremities = options.n;
  match_params.candidates = options.k;
  match_params.measure = parse_distortion_measure(options.measure);
  match_params.use_orientation = !options.paper_rule;

  // Load and describe every shape involved once.
  std::vector<const ManifestEntry*> files;
  for (const Job& job : jobs)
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

  std::vector<Outcome> outcomes(jobs.size());
  tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t j) {
    const Job& job = jobs[j];
    const std::size_t s = index_of(job.source), t = index_of(job.target);
    const ShapeDescriptor &source = descriptors[s], &target = descriptors[t];
    Outcome& o = outcomes[j];
    const auto start = std::chrono::steady_clock::now();
    const MatchResult result = match_shapes(source, target, match_params);
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    o.kappa = result.kappa();
    o.kappa_true = job.source->scale / job.target->scale;
    o.dhat_iso = result.dense().dhat_iso;
    o.dense_size = static_cast<int>(result.dense().pairs.size());

    std::vector<int> truth;
    if (job.partial) {
      truth = read_ground_truth(collection.path_of(job.source->ground_truth).string());
    } else if (meshes[s].vertex_count() == meshes[t].vertex_count()) {
      truth.resize(meshes[s].vertex_count());
      std::iota(truth.begin(), truth.end(), 0);  // same connectivity: same ids
    } else {
      return;  // no ground truth
    }
    const auto solver = make_geodesic_solver(meshes[t], descriptor_params.backend);
    const double max_geodesic = target.samples.max_geodesic;
    auto d_grd = [&](const SampleCorrespondence& pairs, const std::vector<int>& map) {
      return ground_truth_distortion(to_file_vertices(pairs, source, target), map, meshes[t],
                                     *solver, max_geodesic);
    };
    o.d_sparse = d_grd(sample_pairs(result.sparse()), truth);
    o.d_dense = d_grd(result.dense().pairs, truth);
    o.best_candidate_sparse = o.d_sparse;
    for (const SparseMap& candidate : result.candidates)
      o.best_candidate_sparse =
          std::min(o.best_candidate_sparse, d_grd(sample_pairs(candidate), truth));
    if (!job.target->mirror.empty()) {
      const std::vector<int> mirror =
          read_ground_truth(collection.path_of(job.target->mirror).string());
      const std::vector<int> flipped = mirrored(truth, mirror);
      o.d_sparse_mirrored = d_grd(sample_pairs(result.sparse()), flipped);
      o.d_dense_mirrored = d_grd(result.dense().pairs, flipped);
    }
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
    const Job& job = jobs[j];
    const Outcome& o = outcomes[j];
    auto flip_text = [](double d, double mirrored_d) {
      return std::isnan(mirrored_d) ? std::string("?")
             : mirrored_d < d       ? std::string("yes")
                                    : std::string("");
    };
    fmt::print(
        "{:<16} {:<16} {:>5.2f} {:>6.3f} | {:>7.4f} {:>7.4f} {:>6.4f} | {:>7.4f} {:>4} | {:>7.4f} "
        "{:>4} | {:>5.2f}\n",
        job.source->name, job.target->name, job.source->area_fraction, job.source->scale, o.kappa,
        std::abs(o.kappa / o.kappa_true - 1), o.dhat_iso, o.d_sparse,
        flip_text(o.d_sparse, o.d_sparse_mirrored), o.d_dense,
        flip_text(o.d_dense, o.d_dense_mirrored), o.seconds);
    rows.push_back({{"source", job.source->name},
                    {"target", job.target->name},
                    {"partial", job.partial},
                    {"area_fraction", job.source->area_fraction},
                    {"scale", job.source->scale},
                    {"remeshed", job.source->remeshed},
                    {"cut", job.source->cut},
                    {"kappa", o.kappa},
                    {"kappa_true", o.kappa_true},
                    {"dhat_iso", o.dhat_iso},
                    {"dense_size", o.dense_size},
                    {"d_grd_sparse", o.d_sparse},
                    {"d_grd_sparse_mirrored", o.d_sparse_mirrored},
                    {"d_grd_dense", o.d_dense},
                    {"d_grd_dense_mirrored", o.d_dense_mirrored},
                    {"best_candidate_d_grd_sparse", o.best_candidate_sparse},
                    {"seconds", o.seconds}});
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
