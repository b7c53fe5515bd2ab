// stage1_study: how well does stage 1 keep the right class, and would a per-shape baseline
// help? Every partial of a collection ranked against every stored shape of DB (and of any
// EXTRA databases, pooled: a larger store of the same classes) by stage 1's score, the least
// D_iso^(1) (eq. 1) of a map from the partial's first M samples into the shape's N
// extremities, and side by side by that score divided by the shape's baseline: the median
// least D_iso^(1) of six generic M-sample sets of the shape's own sequence (samples N to
// N + 6M - 1, M at a time) mapped into its N extremities. A shape whose few distinct
// extremities fit nothing well (the synthetic cat: four paws, a head and a tail) scores
// badly against every query, its own class's included; the baseline says how badly it
// fits its own non-extremity points. Prints, per ranking, the right class at rank 1,
// within the first R (stage-1 recall@R) and the mean rank of its first shape, split by
// plane cuts and range scans. A measurement program, not a test.
//
// Usage: stage1_study COLLECTION DB [EXTRA_DB...] [-R 20] [-j 2]
#include <fmt/core.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "collection_reader.hpp"
#include "combinatorial_search.hpp"
#include "match.hpp"
#include "mesh_io.hpp"
#include "query_run.hpp"
#include "store.hpp"
#include "summary_statistics.hpp"

namespace {

using namespace isopart;

constexpr int generic_sets = 6;

double least_distortion(const Eigen::MatrixXd& source, const Eigen::MatrixXd& target) {
  SearchProblem problem;
  problem.source_geodesics = source;
  problem.target_geodesics = target;
  problem.k = 1;
  return k_best_maps_branch_and_bound(problem)[0].distortion;
}

// The median least distortion of the shape's generic M-sample sets into its N
// extremities; NaN when the sequence is too short for one set.
double baseline(const Eigen::MatrixXd& g, int n, int m) {
  std::vector<double> values;
  for (int first = n; first + m <= std::min<int>(g.rows(), n + generic_sets * m); first += m)
    values.push_back(least_distortion(g.block(first, first, m, m), g.topLeftCorner(n, n)));
  return bench::median_of(values);
}

struct Stored {
  std::string label;
  Eigen::MatrixXd extremities;  // N x N
  double baseline = 0;          // NaN: too few samples, ranked by D_iso^(1) alone
};

struct Tally {
  int queries = 0, first = 0, within = 0;
  double rank_sum = 0;
  void add(int rank, int r) {
    ++queries;
    first += rank == 0;
    within += rank < r;
    rank_sum += rank;
  }
  std::string text() const {
    return fmt::format("rank 1 {:>3}/{:<3}  recall@R {:>3}/{:<3}  mean rank {:5.2f}", first,
                       queries, within, queries, queries ? rank_sum / queries : 0.0);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Stage-1 recall: D_iso^(1) against D_iso^(1) over a per-shape baseline"};
  std::string collection_path, database;
  std::vector<std::string> extra;
  int r = QueryParams{}.survivors, threads = 2;
  app.add_option("COLLECTION", collection_path)->required();
  app.add_option("DB", database, "index of the collection's complete shapes")->required();
  app.add_option("EXTRA", extra, "more indexes, pooled with DB");
  app.add_option("-R", r, "stage-1 survivors");
  app.add_option("-j", threads);
  CLI11_PARSE(app, argc, argv);

  const int n = MatchParams{}.target_extremities, m = MatchParams{}.source_samples;
  const synth::Collection collection = synth::read_collection(collection_path);
  Store store = Store::open(database, {.create_if_missing = false});
  const DescriptorParams indexing = indexing_params(store);
  std::vector<std::string> databases{database};
  databases.insert(databases.end(), extra.begin(), extra.end());
  std::vector<Stored> stored;
  for (const std::string& path : databases)
    Store::open(path, {.create_if_missing = false}).for_each_shape([&](const StoredShape& s) {
      const Eigen::MatrixXd& g = s.descriptor.samples.geodesics;
      if (g.rows() < n) return;
      stored.push_back({s.label, g.topLeftCorner(n, n), baseline(g, n, m)});
    });

  std::vector<const ManifestEntry*> partials;
  for (const ManifestEntry& e : collection.manifest.shapes)
    if (e.kind == "partial") partials.push_back(&e);
  // Per partial: the rank of its class's first shape under each ranking.
  std::vector<std::array<int, 2>> ranks(partials.size());
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, partials.size(), [&](std::size_t i) {
      const ShapeDescriptor scan =
          describe_shape(load_mesh(collection.path_of(partials[i]->file).string()).mesh, indexing);
      const Eigen::MatrixXd query = scan.samples.geodesics.topLeftCorner(m, m);
      std::vector<double> plain(stored.size()), relative(stored.size());
      for (std::size_t s = 0; s < stored.size(); ++s) {
        plain[s] = least_distortion(query, stored[s].extremities);
        relative[s] = stored[s].baseline > 0 ? plain[s] / stored[s].baseline : plain[s];
      }
      for (int which = 0; which < 2; ++which) {
        const std::vector<double>& score = which == 0 ? plain : relative;
        const auto right = [&](std::size_t s) { return stored[s].label == partials[i]->label; };
        double best_right = std::numeric_limits<double>::infinity();
        for (std::size_t s = 0; s < stored.size(); ++s)
          if (right(s)) best_right = std::min(best_right, score[s]);
        int rank = 0;
        for (std::size_t s = 0; s < stored.size(); ++s) rank += !right(s) && score[s] < best_right;
        ranks[i][which] = rank;
      }
    });
  });

  std::array<std::array<Tally, 3>, 2> tallies{};  // ranking x (cut, scan, all)
  for (std::size_t i = 0; i < partials.size(); ++i) {
    const int kind = partials[i]->cut.find("range") != std::string::npos ? 1 : 0;
    for (int which = 0; which < 2; ++which) {
      tallies[which][kind].add(ranks[i][which], r);
      tallies[which][2].add(ranks[i][which], r);
    }
  }
  fmt::print("{} partials against {} stored shapes, R = {}, N = {}, M = {}\n", partials.size(),
             stored.size(), r, n, m);
  const std::array<const char*, 3> kinds{"plane cuts", "range scans", "all"};
  for (int which = 0; which < 2; ++which)
    for (int kind = 0; kind < 3; ++kind)
      fmt::print("{:<22} {:<12} {}\n", which == 0 ? "D_iso^(1)" : "D_iso^(1) / baseline",
                 kinds[kind], tallies[which][kind].text());
  return 0;
}
