#include "combinatorial_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace isopart {

bool better_map(const SparseMap& a, const SparseMap& b) {
  if (a.distortion != b.distortion) return a.distortion < b.distortion;
  return a.target_of < b.target_of;
}

namespace {

void check(const SearchProblem& problem) {
  const auto m = problem.source_geodesics.rows(), n = problem.target_geodesics.rows();
  const int minimum = problem.measure == DistortionMeasure::scale_invariant ? 3 : 2;
  if (m < minimum) throw std::invalid_argument("combinatorial search: too few source samples");
  if (n < m) throw std::invalid_argument("combinatorial search: fewer target than source samples");
  if (problem.k < 1) throw std::invalid_argument("combinatorial search: k must be >= 1");
}

// The K best maps so far, kept sorted by better_map.
class BestMaps {
 public:
  BestMaps(int k, double worst_wanted) : k_(k), worst_wanted_(worst_wanted) {}

  // Scores at or below this may still enter.
  double threshold() const {
    return static_cast<int>(maps_.size()) < k_ ? worst_wanted_ : maps_.back().distortion;
  }
  void offer(SparseMap map) {
    if (map.distortion > worst_wanted_) return;
    if (static_cast<int>(maps_.size()) == k_ && !better_map(map, maps_.back())) return;
    maps_.insert(std::upper_bound(maps_.begin(), maps_.end(), map, better_map), std::move(map));
    if (static_cast<int>(maps_.size()) > k_) maps_.pop_back();
  }
  std::vector<SparseMap> take() { return std::move(maps_); }

 private:
  int k_;
  double worst_wanted_;
  std::vector<SparseMap> maps_;
};

double score(const SearchProblem& problem, const std::vector<int>& target_of) {
  IndexPairs map(target_of.size());
  for (std::size_t i = 0; i < target_of.size(); ++i) map[i] = {static_cast<int>(i), target_of[i]};
  return distortion(problem.measure, problem.source_geodesics, problem.target_geodesics, map);
}

void enumerate(const SearchProblem& problem, std::vector<int>& target_of, std::vector<bool>& used,
               BestMaps& best, SearchStats& stats) {
  const int depth = static_cast<int>(target_of.size());
  if (depth == problem.source_geodesics.rows()) {
    ++stats.complete_maps_scored;
    best.offer({target_of, score(problem, target_of)});
    return;
  }
  for (int t = 0; t < problem.target_geodesics.rows(); ++t) {
    if (used[t]) continue;
    used[t] = true;
    target_of.push_back(t);
    enumerate(problem, target_of, used, best, stats);
    target_of.pop_back();
    used[t] = false;
  }
}

// eq. 3 for normalised distances s and g already floored as geodesic_ratio floors them:
// the quotient that is >= 1 is the larger of s / g and g / s, so one division (and no
// branch) gives geodesic_ratio's value.
double floored_ratio(double s, double g) {
  return std::max(s, g) / std::min(s, g);
}

constexpr double distance_floor = std::numeric_limits<double>::min();  // geodesic_ratio's
constexpr double infinity = std::numeric_limits<double>::infinity();

// A row of a table, for Eigen's vectorised array operations.
using Row = Eigen::Map<const Eigen::ArrayXd>;

// Branch and bound. `partial` is the raw sum of the eq. 2 (or eq. 5) terms among the
// assigned source samples 0..depth-1; dividing by `normaliser` gives a lower bound of
// the distortion of every completion, since the remaining terms are all >= 0.
//
// For D_iso^(1) the terms fall into disjoint triples of samples {a, b, c}: the terms
// (c; a, b), (a; b, c) and (b; a, c) of eq. 2, |rho_ca - rho_cb| + |rho_ab - rho_ac| +
// |rho_ab - rho_bc|, are twice the spread (largest minus least) of the three ratios. So
// placing sample d adds, for every pair a < b < d, twice the spread of rho_ab, rho_ad
// and rho_bd: one vectorised pass over every target of d reads eq. 3 from tables
// (ratio_row), computed row by row as the search first needs them. Before a triple is
// complete its least contribution over the targets of its last sample bounds it from
// below (triple_row), which orders and prunes the first three levels.
//
// Every array lives in `buffers`, so a search allocates nothing once they have grown.
class BranchAndBound {
 public:
  BranchAndBound(const SearchProblem& problem, BestMaps& best, SearchStats& stats,
                 SearchBuffers& buffers)
      : p_(problem),
        m_(static_cast<int>(problem.source_geodesics.rows())),
        n_(static_cast<int>(problem.target_geodesics.rows())),
        d1_(problem.measure == DistortionMeasure::scale_invariant),
        best_(best),
        stats_(stats),
        b_(buffers) {
    const double others = m_ - 1.0;
    normaliser_ = d1_ ? m_ * (others * (others - 1) / 2.0)  // M * |C(§')|
                      : m_ * others;                        // M * |§'|
    source_max_ = p_.source_geodesics.maxCoeff();
    target_max_ = p_.target_geodesics.maxCoeff();
    const std::size_t m = m_, n = n_;
    b_.used.assign(n, 0);
    b_.children.resize(m * n);
    b_.partials.resize(m * n);
    b_.target_of.clear();
    b_.target_of.reserve(m);
    if (d1_) tabulate();
  }

  void run() { descend(0.0); }

 private:
  double source(int a, int b) const { return p_.source_geodesics(a, b) / source_max_; }
  double target(int a, int b) const { return p_.target_geodesics(a, b) / target_max_; }

  static int pair_index(int a, int b) { return b * (b - 1) / 2 + a; }  // pair a < b
  // Triples {a, b, c} whose least contributions bound the first levels.
  static constexpr int triple_of[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};

  void tabulate() {
    const std::size_t n = n_;
    // Target distances in units of the target's largest, floored: geodesic_ratio's.
    b_.target_units.resize(n * n);
    for (std::size_t t = 0; t < n; ++t)
      for (std::size_t u = 0; u < n; ++u)
        b_.target_units[t * n + u] =
            std::max(target(static_cast<int>(t), static_cast<int>(u)), distance_floor);
    const std::size_t pairs = pair_index(0, m_);
    b_.source_units.resize(pairs);
    for (int b = 1; b < m_; ++b)
      for (int a = 0; a < b; ++a)
        b_.source_units[pair_index(a, b)] = std::max(source(a, b), distance_floor);
    b_.ratio_tables.resize(pairs * n * n);
    b_.ratio_rows_ready.assign(pairs * n, 0);
    triples_ = m_ >= 4 ? 4 : 1;
    b_.triple_bounds.resize(static_cast<std::size_t>(triples_) * n * n);
    b_.triple_rows_ready.assign(static_cast<std::size_t>(triples_) * n, 0);
    // Before samples 0 and 1 are placed: the least over t1 of the bound of (t0, t1).
    b_.first_bound.assign(n, infinity);
    for (std::size_t t0 = 0; t0 < n; ++t0)
      for (std::size_t t1 = 0; t1 < n; ++t1)
        if (t1 != t0) b_.first_bound[t0] = std::min(b_.first_bound[t0], pair_bound(t0, t1));
  }

  // eq. 3 of source pair q = {a, b} with a mapped to ta, for every target of b; +infinity
  // at ta (no map sends two samples to one target), which keeps the passes branch-free.
  const double* ratio_row(int q, std::size_t ta) {
    const std::size_t n = n_;
    double* row = b_.ratio_tables.data() + (static_cast<std::size_t>(q) * n + ta) * n;
    char& ready = b_.ratio_rows_ready[static_cast<std::size_t>(q) * n + ta];
    if (!ready) {
      const double s = b_.source_units[q];
      const double* g = b_.target_units.data() + ta * n;
      for (std::size_t t = 0; t < n; ++t) row[t] = floored_ratio(s, g[t]);
      row[ta] = infinity;
      ready = 1;
    }
    return row;
  }

  // For triple k = {a, b, c} with a mapped to ta: row[tb] is the least contribution of
  // the triple over every target of c with b mapped to tb (+infinity at ta), computed as
  // the passes compute it, so never above what they find.
  const double* triple_row(int k, std::size_t ta) {
    const std::size_t n = n_;
    double* row = b_.triple_bounds.data() + (static_cast<std::size_t>(k) * n + ta) * n;
    char& ready = b_.triple_rows_ready[static_cast<std::size_t>(k) * n + ta];
    if (!ready) {
      const auto [a, b, c] = triple_of[k];
      const double* ab = ratio_row(pair_index(a, b), ta);
      const Row ac(ratio_row(pair_index(a, c), ta), n_);
      for (std::size_t tb = 0; tb < n; ++tb) {
        const Row bc(ratio_row(pair_index(b, c), tb), n_);
        // The passes add 2 x to a partial of 0 here, both exact: so 2 min x.
        row[tb] = 2 * (ac.max(ab[tb]).max(bc) - ac.min(ab[tb]).min(bc)).minCoeff();
      }
      ready = 1;
    }
    return row;
  }

  // A lower bound with samples 0 and 1 mapped to t0 and t1: triples {0,1,2} and {0,1,3}.
  double pair_bound(std::size_t t0, std::size_t t1) {
    const double bound = triple_row(0, t0)[t1];
    return triples_ > 1 ? bound + triple_row(1, t0)[t1] : bound;
  }

  // The partial of every target of sample `depth` >= 2 (D_iso^(1)): `partial` plus, for
  // each pair a < b of assigned samples, twice the spread of the triple's ratios.
  // +infinity at used targets.
  void triple_increments(int depth, double partial, double* out) {
    Eigen::Map<Eigen::ArrayXd> sum(out, n_);
    sum.setConstant(partial);
    for (int b = 1; b < depth; ++b) {
      const std::size_t tb = b_.target_of[b];
      const Row bd(ratio_row(pair_index(b, depth), tb), n_);
      for (int a = 0; a < b; ++a) {
        const std::size_t ta = b_.target_of[a];
        const double ab = ratio_row(pair_index(a, b), ta)[tb];
        const Row ad(ratio_row(pair_index(a, depth), ta), n_);
        sum += 2 * (ad.max(ab).max(bd) - ad.min(ab).min(bd));
      }
    }
  }

  // Sum of the new terms of eq. 5 that assigning target t to source sample `depth` adds.
  double normalized_increment(int t) const {
    const int s = static_cast<int>(b_.target_of.size());
    double sum = 0;
    for (int x = 0; x < s; ++x) sum += std::abs(source(s, x) - target(t, b_.target_of[x]));
    return 2 * sum;  // terms (s, x) and (x, s)
  }

  bool hopeless(double partial) const {
    // A relative margin keeps the bound safe against rounding (the leaf score is summed
    // in another order): ties with the K-th best are explored, never pruned.
    return partial / normaliser_ > best_.threshold() * (1 + 1e-9);
  }

  void descend(double partial) {
    ++stats_.partial_maps_visited;
    const int depth = static_cast<int>(b_.target_of.size());
    if (depth == m_) {
      ++stats_.complete_maps_scored;
      best_.offer({b_.target_of, score(p_, b_.target_of)});
      return;
    }
    // Cheapest extensions first: good maps early make the threshold tight early. The
    // threshold only falls, so a child hopeless now stays hopeless: it is not kept. The
    // test is hopeless() multiplied out, a little looser, so it drops nothing hopeless()
    // would keep. A child is ordered by its bound; it is passed its partial.
    const auto children = b_.children.begin() + static_cast<std::ptrdiff_t>(depth) * n_;
    double* partials = b_.partials.data() + static_cast<std::ptrdiff_t>(depth) * n_;
    const double limit = best_.threshold() * (1 + 1e-9) * normaliser_ * (1 + 1e-12);
    const char* used = b_.used.data();
    int count = 0;
    const auto keep = [&](int t, double bound) {  // branch-free: most children are dropped
      children[count] = {bound, t};
      count += !used[t] & !(bound > limit);
    };
    if (!d1_) {
      for (int t = 0; t < n_; ++t) {
        partials[t] = partial + (used[t] ? 0.0 : normalized_increment(t));
        keep(t, partials[t]);
      }
    } else if (depth < 2) {
      // No term yet (eq. 2 needs three samples): the triple bounds order and prune.
      for (int t = 0; t < n_; ++t) {
        partials[t] = 0.0;
        keep(t, depth == 0 ? b_.first_bound[t] : pair_bound(b_.target_of[0], t));
      }
    } else {
      triple_increments(depth, partial, partials);
      if (depth == 2 && triples_ > 1) {
        // Each t2 with the least contributions of sample 3's triples.
        const std::size_t t0 = b_.target_of[0], t1 = b_.target_of[1];
        const double with_01 = triple_row(1, t0)[t1];
        const double *with_02 = triple_row(2, t0), *with_12 = triple_row(3, t1);
        for (int t = 0; t < n_; ++t) keep(t, partials[t] + (with_01 + with_02[t] + with_12[t]));
      } else {
        for (int t = 0; t < n_; ++t) keep(t, partials[t]);
      }
    }
    std::sort(children, children + count);
    for (int c = 0; c < count; ++c) {
      const auto [bound, t] = children[c];
      if (hopeless(bound)) break;  // sorted: every later child is worse
      b_.used[t] = 1;
      b_.target_of.push_back(t);
      descend(partials[t]);
      b_.target_of.pop_back();
      b_.used[t] = 0;
    }
  }

  const SearchProblem& p_;
  int m_, n_;
  bool d1_;  // D_iso^(1): the tabulated search
  BestMaps& best_;
  SearchStats& stats_;
  SearchBuffers& b_;
  int triples_ = 0;
  double normaliser_ = 1, source_max_ = 1, target_max_ = 1;
};

}  // namespace

std::vector<SparseMap> k_best_maps_brute_force(const SearchProblem& problem, SearchStats* stats) {
  check(problem);
  SearchStats local;
  BestMaps best(problem.k, problem.worst_wanted);
  std::vector<int> target_of;
  std::vector<bool> used(problem.target_geodesics.rows(), false);
  enumerate(problem, target_of, used, best, stats ? *stats : local);
  return best.take();
}

std::vector<SparseMap> k_best_maps_branch_and_bound(const SearchProblem& problem,
                                                    SearchStats* stats) {
  SearchBuffers buffers;
  return k_best_maps_branch_and_bound(problem, buffers, stats);
}

std::vector<SparseMap> k_best_maps_branch_and_bound(const SearchProblem& problem,
                                                    SearchBuffers& buffers, SearchStats* stats) {
  check(problem);
  SearchStats local;
  BestMaps best(problem.k, problem.worst_wanted);
  BranchAndBound(problem, best, stats ? *stats : local, buffers).run();
  return best.take();
}

}  // namespace isopart
