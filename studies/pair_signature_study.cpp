// pair_signature_study: can a scale-free signature of sample pairs find a crop's own model
// and class where stage 1 does not? For every pair (a, b) of a shape's samples the
// signature holds four numbers that neither scale nor a rigid motion changes:
//   rho = chord / geodesic, u = cos(n_a, d), v = cos(n_b, -d) (d the unit chord from a to
//   b; (u, v) sorted, so the pair's order does not matter), w = n_a . n_b,
// binned into a 4-D histogram (the point-pair feature of Drost et al. 2010 with the chord
// length replaced by rho). A shape's histogram is computed from what the store already
// holds (sample positions, normals, geodesics); a query's from its own samples, pairs
// near its boundary optionally left out. Shapes are ranked by a histogram distance, alone
// and fused with stage 1's rank; printed as instance first / top 10 / among R and class
// first / among R, per kind of scan; a signature over near pairs only (each sample with its
// K nearest, --neighbours K) beside it. A measurement program.
//
// Usage: pair_signature_study COLLECTION DB [-R 20] [-j 2] [--bins 8,6,6,6] [--neighbours 8]
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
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

struct Bins {
  int rho = 8, u = 6, w = 6;
};

int bin(double x, double lo, double hi, int n) {
  const int b = static_cast<int>((x - lo) / (hi - lo) * n);
  return std::clamp(b, 0, n - 1);
}

// near[a][b]: b is among the `neighbours` samples geodesically nearest to a, or a among
// b's (every pair when neighbours is 0).
std::vector<std::vector<bool>> near_pairs(const ShapeDescriptor& shape, int n, int neighbours) {
  std::vector<std::vector<bool>> near(n, std::vector<bool>(n, neighbours == 0));
  if (neighbours == 0) return near;
  for (int a = 0; a < n; ++a) {
    std::vector<int> order;
    for (int b = 0; b < n; ++b)
      if (b != a) order.push_back(b);
    const int k = std::min<int>(neighbours, static_cast<int>(order.size()));
    std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int x, int y) {
      return shape.samples.geodesics(a, x) < shape.samples.geodesics(a, y);
    });
    for (int i = 0; i < k; ++i) near[a][order[i]] = near[order[i]][a] = true;
  }
  return near;
}

// Normalised histogram of the pair signature over the pairs of samples both at least
// `min_boundary` from the boundary (every pair when 0), near pairs only when neighbours > 0.
std::vector<double> pair_histogram(const ShapeDescriptor& shape, const Bins& bins,
                                   double min_boundary, int max_samples, int neighbours = 0) {
  const int n = std::min<int>(max_samples, shape.samples.size());
  const std::vector<std::vector<bool>> near = near_pairs(shape, n, neighbours);
  std::vector<double> h(static_cast<std::size_t>(bins.rho * bins.u * bins.u * bins.w), 0.0);
  double total = 0;
  for (int a = 0; a < n; ++a) {
    if (shape.boundary_distance(a) < min_boundary) continue;
    for (int b = a + 1; b < n; ++b) {
      if (shape.boundary_distance(b) < min_boundary || !near[a][b]) continue;
      const Eigen::Vector3d chord = shape.sample_positions[b] - shape.sample_positions[a];
      const double c = chord.norm(), g = shape.samples.geodesics(a, b);
      if (c <= 0 || g <= 0) continue;
      const Eigen::Vector3d d = chord / c;
      double u = shape.sample_normals[a].dot(d), v = -shape.sample_normals[b].dot(d);
      if (u > v) std::swap(u, v);
      const double w = shape.sample_normals[a].dot(shape.sample_normals[b]);
      const int index =
          ((bin(std::min(c / g, 1.0), 0, 1, bins.rho) * bins.u + bin(u, -1, 1, bins.u)) * bins.u +
           bin(v, -1, 1, bins.u)) *
              bins.w +
          bin(w, -1, 1, bins.w);
      h[index] += 1;
      total += 1;
    }
  }
  if (total > 0)
    for (double& x : h) x /= total;
  return h;
}

// 1 - Bhattacharyya coefficient, L1 and chi-square: lower is closer.
double histogram_distance(const std::vector<double>& p, const std::vector<double>& q, int kind) {
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (kind == 0) s += std::sqrt(p[i] * q[i]);
    if (kind == 1) s += std::abs(p[i] - q[i]);
    if (kind == 2 && p[i] + q[i] > 0) s += (p[i] - q[i]) * (p[i] - q[i]) / (p[i] + q[i]);
  }
  return kind == 0 ? 1 - s : s;
}

struct Tally {
  int instance = 0, instance_first = 0, instance_top10 = 0, instance_survivor = 0;
  int classes = 0, class_first = 0, class_top10 = 0, class_survivor = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("retrieval by a scale-free pair signature, alone and fused with stage 1");
  std::string collection_dir, db_path;
  int survivors = 20, threads = 2, max_samples = 400;
  std::vector<int> bin_counts = {8, 6, 6};
  std::vector<double> boundary_factors = {0, 1};
  app.add_option("COLLECTION", collection_dir)->required();
  app.add_option("DB", db_path)->required();
  app.add_option("-R", survivors);
  app.add_option("-j", threads);
  app.add_option("--bins", bin_counts, "rho, u = v, w bins")->delimiter(',');
  app.add_option("--boundary", boundary_factors,
                 "query pairs kept at least this many dense radii from the boundary")
      ->delimiter(',');
  app.add_option("--max-samples", max_samples, "samples per shape in the signature");
  int neighbours = 8;
  app.add_option("--neighbours", neighbours,
                 "the near-pair signature's pairs: each sample with its K nearest");
  CLI11_PARSE(app, argc, argv);
  const Bins bins{bin_counts.at(0), bin_counts.at(1), bin_counts.at(2)};

  const synth::Collection collection = synth::read_collection(collection_dir);
  Store store = Store::open(db_path, {.create_if_missing = false, .read_only = true});
  const DescriptorParams indexing = indexing_params(store);
  std::vector<std::string> names, labels;
  std::vector<std::vector<double>> histograms, near_histograms;
  store.for_each_shape([&](const StoredShape& s) {
    names.push_back(s.name);
    labels.push_back(s.label);
    histograms.push_back(pair_histogram(s.descriptor, bins, 0, max_samples));
    near_histograms.push_back(pair_histogram(s.descriptor, bins, 0, max_samples, neighbours));
  });
  std::vector<ExtremityBlock> blocks;
  store.scan_extremities(16, [&](const ExtremityBlock& b) { blocks.push_back(b); });
  std::map<std::string, int> histogram_of_name;
  for (std::size_t i = 0; i < names.size(); ++i) histogram_of_name[names[i]] = static_cast<int>(i);
  fmt::print(stderr, "{} stored shapes\n", names.size());

  const std::vector<std::string> methods = {"stage 1",
                                            "bhattacharyya",
                                            "L1",
                                            "chi2",
                                            "stage 1 x bhattacharyya (rank product)",
                                            "chi2 near pairs",
                                            "chi2 + chi2 near pairs",
                                            "chi2 in turn with stage 1",
                                            "chi2 near pairs in turn with stage 1",
                                            "chi2 + chi2 near in turn with stage 1"};
  // The order of taking the shapes by `first` and by `second` in turn (each shape once),
  // as a rank per shape.
  const auto in_turn = [&](const std::vector<double>& first, const std::vector<double>& second) {
    std::vector<int> a(names.size()), b(names.size());
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = b[i] = static_cast<int>(i);
    std::sort(a.begin(), a.end(), [&](int x, int y) { return first[x] < first[y]; });
    std::sort(b.begin(), b.end(), [&](int x, int y) { return second[x] < second[y]; });
    std::vector<double> rank(names.size(), -1);
    int next = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      for (const int s : {a[i], b[i]})
        if (rank[s] < 0) rank[s] = next++;
    return rank;
  };
  std::map<std::tuple<double, std::string, std::string>, Tally> tallies;
  int done = 0;
  for (const ManifestEntry& e : collection.manifest.shapes) {
    if (e.kind != "partial") continue;
    const ShapeDescriptor scan =
        describe_shape(load_mesh(collection.path_of(e.file).string()).mesh, indexing);
    // Stage 1 over every shape: rank of each name.
    Eigen::MatrixXd query = scan.samples.geodesics.topLeftCorner(5, 5);
    RankingParams params;
    params.top = static_cast<int>(blocks.size());
    params.threads = threads;
    std::vector<double> stage1_rank(names.size(), static_cast<double>(names.size()));
    {
      const std::vector<RankedShape> ranked = rank_shapes(query, blocks, params);
      for (std::size_t r = 0; r < ranked.size(); ++r)
        stage1_rank[histogram_of_name[blocks[ranked[r].block].name]] = static_cast<double>(r);
    }
    for (const double factor : boundary_factors) {
      const std::vector<double> hq =
          pair_histogram(scan, bins, factor * scan.dense_radius(), max_samples);
      const std::vector<double> hq_near =
          pair_histogram(scan, bins, factor * scan.dense_radius(), max_samples, neighbours);
      std::vector<std::vector<double>> scores(methods.size(), std::vector<double>(names.size()));
      std::vector<double> bhattacharyya_rank(names.size());
      for (std::size_t s = 0; s < names.size(); ++s) {
        scores[0][s] = stage1_rank[s];
        for (int k = 0; k < 3; ++k) scores[1 + k][s] = histogram_distance(hq, histograms[s], k);
        scores[5][s] = histogram_distance(hq_near, near_histograms[s], 2);
        scores[6][s] = scores[3][s] + scores[5][s];
      }
      scores[7] = in_turn(scores[3], scores[0]);
      scores[8] = in_turn(scores[5], scores[0]);
      scores[9] = in_turn(scores[6], scores[0]);
      {
        std::vector<int> order(names.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
        std::sort(order.begin(), order.end(),
                  [&](int a, int b) { return scores[1][a] < scores[1][b]; });
        for (std::size_t r = 0; r < order.size(); ++r)
          bhattacharyya_rank[order[r]] = static_cast<double>(r);
      }
      for (std::size_t s = 0; s < names.size(); ++s)
        scores[4][s] = std::log1p(stage1_rank[s]) + std::log1p(bhattacharyya_rank[s]);
      for (std::size_t k = 0; k < methods.size(); ++k) {
        std::vector<int> order(names.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
        std::sort(order.begin(), order.end(), [&](int a, int b) {
          return scores[k][a] != scores[k][b] ? scores[k][a] < scores[k][b] : names[a] < names[b];
        });
        int source_rank = -1, class_rank = -1;
        for (int r = 0; r < static_cast<int>(order.size()); ++r) {
          if (source_rank < 0 && names[order[r]] == e.source) source_rank = r;
          if (class_rank < 0 && labels[order[r]] == e.label) class_rank = r;
        }
        for (const std::string& kind : {e.scan, std::string("all")}) {
          Tally& t = tallies[{factor, methods[k], kind}];
          if (e.source_stored) {
            ++t.instance;
            t.instance_first += source_rank == 0;
            t.instance_top10 += source_rank >= 0 && source_rank < 10;
            t.instance_survivor += source_rank >= 0 && source_rank < survivors;
          } else {
            ++t.classes;
            t.class_first += class_rank == 0;
            t.class_top10 += class_rank >= 0 && class_rank < 10;
            t.class_survivor += class_rank >= 0 && class_rank < survivors;
          }
        }
      }
    }
    fmt::print(stderr, "\r{} queries", ++done);
  }
  fmt::print(stderr, "\n");
  fmt::print(
      "| boundary | method | scans | instance first | top 10 | among R={} | class first | top 10 | "
      "among R |\n|---|---|---|---|---|---|---|---|---|\n",
      survivors);
  for (const auto& [key, t] : tallies) {
    const auto& [factor, method, kind] = key;
    fmt::print("| {} | {} | {} | {}/{} | {} | {} | {}/{} | {} | {} |\n", factor, method, kind,
               t.instance_first, t.instance, t.instance_top10, t.instance_survivor, t.class_first,
               t.classes, t.class_top10, t.class_survivor);
  }
}
