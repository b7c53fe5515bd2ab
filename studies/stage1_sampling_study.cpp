// stage1_sampling_study: which query samples and how many stored extremities let stage 1
// keep a crop's own model (instance queries) and its class (class queries) among the R
// survivors? Every partial of a collection ranked against DB by the least D_iso^(1) of a
// map from M query samples into each shape's first N samples, for each variant: the
// query's first M samples (today's stage 1), or its first M samples at least tau x the
// scan's dense radius from its boundary; N = 16 or more. Prints, per variant and kind of
// scan, instance queries whose model is first / in the top 10 / among the R survivors, and
// class queries whose class is first / among the survivors. A measurement program.
//
// Usage: stage1_sampling_study COLLECTION DB [-R 20] [-j 2] [--tau 0,0.5,1] [--n 16,32]
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "collection_reader.hpp"
#include "mesh_io.hpp"
#include "query_run.hpp"
#include "ranking.hpp"
#include "store.hpp"

namespace {

using namespace isopart;

// The first m samples at least `min_boundary` from the boundary (fewer when too few are).
std::vector<int> samples_away_from_boundary(const ShapeDescriptor& scan, int m,
                                            double min_boundary) {
  std::vector<int> chosen;
  for (int s = 0; s < scan.samples.size() && static_cast<int>(chosen.size()) < m; ++s)
    if (scan.boundary_distance(s) >= min_boundary) chosen.push_back(s);
  return chosen;
}

struct Tally {
  int instance = 0, instance_first = 0, instance_top10 = 0, instance_survivor = 0;
  int classes = 0, class_first = 0, class_survivor = 0;
  std::vector<int> instance_ranks;  // 0-based stage-1 rank of each instance query's model
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("stage-1 recall of instance and class queries by query-sample choice and N");
  std::string collection_dir, db_path;
  int survivors = 20, threads = 2, m = 5;
  std::vector<double> taus = {0, 0.5, 1};
  std::vector<int> ns = {16, 32};
  std::vector<int> recall_at = {20, 50, 100, 200};
  int pool = 0;  // > M: the best M-subset of the first `pool` chosen samples
  app.add_option("COLLECTION", collection_dir)->required();
  app.add_option("DB", db_path)->required();
  app.add_option("-R", survivors);
  app.add_option("-j", threads);
  app.add_option("-M", m);
  app.add_option("--tau", taus)->delimiter(',');
  app.add_option("--n", ns)->delimiter(',');
  app.add_option("--recall", recall_at, "Also instance recall at these R")->delimiter(',');
  app.add_option("--pool", pool, "Score each shape by its best M-subset of this many samples");
  CLI11_PARSE(app, argc, argv);

  const synth::Collection collection = synth::read_collection(collection_dir);
  Store store = Store::open(db_path, {.create_if_missing = false, .read_only = true});
  const DescriptorParams indexing = indexing_params(store);
  std::map<int, std::vector<ExtremityBlock>> blocks_of_n;
  for (const int n : ns)
    store.scan_extremities(n, [&](const ExtremityBlock& b) { blocks_of_n[n].push_back(b); });

  // (tau, n, scan kind) -> tally
  std::map<std::tuple<double, int, std::string>, Tally> tallies;
  int done = 0;
  for (const ManifestEntry& e : collection.manifest.shapes) {
    if (e.kind != "partial") continue;
    const ShapeDescriptor scan =
        describe_shape(load_mesh(collection.path_of(e.file).string()).mesh, indexing);
    for (const double tau : taus) {
      const std::vector<int> chosen =
          samples_away_from_boundary(scan, std::max(m, pool), tau * scan.dense_radius());
      if (static_cast<int>(chosen.size()) < std::max(m, pool)) continue;
      // Every M-subset of the chosen samples (one when pool <= M).
      std::vector<std::vector<int>> subsets;
      std::vector<bool> pick(chosen.size(), false);
      std::fill(pick.begin(), pick.begin() + m, true);
      do {
        std::vector<int> subset;
        for (std::size_t i = 0; i < chosen.size(); ++i)
          if (pick[i]) subset.push_back(chosen[i]);
        subsets.push_back(subset);
      } while (std::prev_permutation(pick.begin(), pick.end()));
      for (const int n : ns) {
        RankingParams params;
        params.extremities = n;
        params.top = std::max(survivors, *std::max_element(recall_at.begin(), recall_at.end()));
        params.threads = threads;
        const std::vector<ExtremityBlock>& blocks = blocks_of_n[n];
        std::map<int, double> best_of_block;  // least distortion over the subsets
        for (const std::vector<int>& subset : subsets) {
          Eigen::MatrixXd query(m, m);
          for (int i = 0; i < m; ++i)
            for (int j = 0; j < m; ++j) query(i, j) = scan.samples.geodesics(subset[i], subset[j]);
          for (const RankedShape& r : rank_shapes(query, blocks, params)) {
            auto [it, fresh] = best_of_block.emplace(r.block, r.best.distortion);
            if (!fresh) it->second = std::min(it->second, r.best.distortion);
          }
        }
        std::vector<RankedShape> ranked;
        for (const auto& [block, distortion] : best_of_block)
          ranked.push_back({block, SparseMap{{}, distortion}});
        std::sort(ranked.begin(), ranked.end(), [&](const RankedShape& a, const RankedShape& b) {
          return a.best.distortion < b.best.distortion;
        });
        int source_rank = -1, class_rank = -1;
        for (int r = 0; r < static_cast<int>(ranked.size()); ++r) {
          const ExtremityBlock& b = blocks[ranked[r].block];
          if (source_rank < 0 && b.name == e.source) source_rank = r;
          if (class_rank < 0 && b.label == e.label) class_rank = r;
        }
        for (const std::string& kind : {e.scan, std::string("all")}) {
          Tally& t = tallies[{tau, n, kind}];
          if (e.source_stored) {
            ++t.instance;
            t.instance_first += source_rank == 0;
            t.instance_top10 += source_rank >= 0 && source_rank < 10;
            t.instance_survivor += source_rank >= 0 && source_rank < survivors;
            t.instance_ranks.push_back(source_rank < 0 ? 1 << 30 : source_rank);
          } else {
            ++t.classes;
            t.class_first += class_rank == 0;
            t.class_survivor += class_rank >= 0 && class_rank < survivors;
          }
        }
      }
    }
    fmt::print(stderr, "\r{} queries", ++done);
  }
  fmt::print(stderr, "\n");
  fmt::print("| tau | N | scans | instance first | top 10 | among R={} | class first | among R |",
             survivors);
  for (const int r : recall_at) fmt::print(" instance within {} |", r);
  fmt::print("\n|---|---|---|---|---|---|---|---|{}\n", std::string(recall_at.size() * 4, '-'));
  for (const auto& [key, t] : tallies) {
    const auto& [tau, n, kind] = key;
    fmt::print("| {} | {} | {} | {}/{} | {} | {} | {}/{} | {} |", tau, n, kind, t.instance_first,
               t.instance, t.instance_top10, t.instance_survivor, t.class_first, t.classes,
               t.class_survivor);
    for (const int r : recall_at)
      fmt::print(" {} |", std::count_if(t.instance_ranks.begin(), t.instance_ranks.end(),
                                        [&](int rank) { return rank < r; }));
    fmt::print("\n");
  }
}
