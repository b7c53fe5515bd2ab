#include "ranking.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>

#include "worker_threads.hpp"

namespace isopart {
namespace {

// The best `top` shape scores so far; its worst is the bound every later shape must meet.
class SharedBound {
 public:
  SharedBound(int top, double max_distortion, ExternalBound* external)
      : top_(top), bound_(max_distortion), external_(external) {}

  double bound() const {
    const double own = bound_.load(std::memory_order_relaxed);
    return external_ ? std::min(own, external_->outside.load(std::memory_order_relaxed)) : own;
  }

  void offer(double score) {
    std::lock_guard lock(mutex_);
    scores_.insert(std::upper_bound(scores_.begin(), scores_.end(), score), score);
    if (static_cast<int>(scores_.size()) > top_) scores_.pop_back();
    // Ties with the k-th score must still be scored (names break them), so the bound is
    // the k-th score itself: only strictly worse shapes are abandoned.
    if (static_cast<int>(scores_.size()) == top_ && scores_.back() < bound_.load()) {
      bound_.store(scores_.back());
      if (external_) external_->own.store(scores_.back());
    }
  }

 private:
  int top_;
  std::atomic<double> bound_;
  ExternalBound* external_;
  std::mutex mutex_;
  std::vector<double> scores_;
};

}  // namespace

bool ranks_before(double distortion_a, const std::string& name_a, double distortion_b,
                  const std::string& name_b) {
  if (distortion_a != distortion_b) return distortion_a < distortion_b;
  return name_a < name_b;
}

std::vector<RankedShape> rank_shapes(const Eigen::MatrixXd& query_geodesics,
                                     const std::vector<ExtremityBlock>& blocks,
                                     const RankingParams& params, RankingStats* stats) {
  const int m = static_cast<int>(query_geodesics.rows());
  SharedBound shared(params.top, params.max_distortion,
                     params.exhaustive ? nullptr : params.external);
  std::vector<std::optional<SparseMap>> best(blocks.size());
  std::atomic<int> next{0};
  std::mutex stats_mutex;
  RankingStats totals;

  auto work = [&] {
    RankingStats local;
    // One problem and one set of search buffers per worker: they keep their storage from
    // shape to shape.
    SearchProblem problem;
    SearchBuffers buffers;
    problem.source_geodesics = query_geodesics;
    problem.measure = params.measure;
    problem.k = 1;
    for (int b = next++; b < static_cast<int>(blocks.size()); b = next++) {
      const int n = std::min<int>(params.extremities, static_cast<int>(blocks[b].geodesics.rows()));
      if (n < m) continue;
      problem.target_geodesics = blocks[b].geodesics.topLeftCorner(n, n);
      problem.worst_wanted = params.exhaustive ? params.max_distortion : shared.bound();
      SearchStats search;
      std::vector<SparseMap> maps = params.exhaustive
                                        ? k_best_maps_brute_force(problem, &search)
                                        : k_best_maps_branch_and_bound(problem, buffers, &search);
      ++local.shapes_scanned;
      local.complete_maps_scored += search.complete_maps_scored;
      local.partial_maps_visited += search.partial_maps_visited;
      if (maps.empty()) {
        ++local.shapes_abandoned;
        continue;
      }
      if (!params.exhaustive) shared.offer(maps[0].distortion);
      best[b] = std::move(maps[0]);
    }
    std::lock_guard lock(stats_mutex);
    totals.shapes_scanned += local.shapes_scanned;
    totals.shapes_abandoned += local.shapes_abandoned;
    totals.complete_maps_scored += local.complete_maps_scored;
    totals.partial_maps_visited += local.partial_maps_visited;
  };
  {
    // This thread is one of the workers; those the system refuses are not waited for (the
    // scan needs none but this one), and the others are joined even if this one throws.
    WorkerThreads workers(worker_count(params.threads) - 1, work);
    work();
  }

  std::vector<RankedShape> ranked;
  for (std::size_t b = 0; b < blocks.size(); ++b)
    if (best[b]) ranked.push_back({static_cast<int>(b), *best[b]});
  std::sort(ranked.begin(), ranked.end(), [&](const RankedShape& x, const RankedShape& y) {
    return ranks_before(x.best.distortion, blocks[x.block].name, y.best.distortion,
                        blocks[y.block].name);
  });
  if (static_cast<int>(ranked.size()) > params.top) ranked.resize(params.top);
  if (stats) *stats = totals;
  return ranked;
}

}  // namespace isopart
