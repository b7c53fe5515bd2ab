#include "combinatorial_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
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

// Branch and bound. `partial` is the raw sum of the eq. 2 (or eq. 5) terms among the
// assigned source samples 0..depth-1; dividing by `normaliser` gives a lower bound of
// the distortion of every completion, since the remaining terms are all >= 0.
// No allocation below the constructor: the children of each depth live in one array.
class BranchAndBound {
 public:
  BranchAndBound(const SearchProblem& problem, BestMaps& best, SearchStats& stats)
      : p_(problem),
        m_(static_cast<int>(problem.source_geodesics.rows())),
        n_(static_cast<int>(problem.target_geodesics.rows())),
        best_(best),
        stats_(stats),
        ratios_(Eigen::MatrixXd::Zero(m_, m_)),
        used_(n_, 0),
        children_(static_cast<std::size_t>(m_) * n_) {
    const double others = m_ - 1.0;
    normaliser_ = p_.measure == DistortionMeasure::scale_invariant
                      ? m_ * (others * (others - 1) / 2.0)  // M * |C(§')|
                      : m_ * others;                        // M * |§'|
    source_max_ = p_.source_geodesics.maxCoeff();
    target_max_ = p_.target_geodesics.maxCoeff();
    target_of_.reserve(m_);
    if (p_.measure == DistortionMeasure::scale_invariant) tabulate_first_triangle();
    spread_.resize(n_);
  }

  void run() { descend(0.0); }

 private:
  double source(int a, int b) const { return p_.source_geodesics(a, b) / source_max_; }
  double target(int a, int b) const { return p_.target_geodesics(a, b) / target_max_; }

  // eq. 3 for the source pairs among samples 0, 1, 2 and every target pair, row-major:
  // first_triangle_[q][t n + u] = rho of pair q = {0,1}, {0,2}, {1,2} mapped to (t, u).
  void tabulate_first_triangle() {
    constexpr int pair_of[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    for (int q = 0; q < 3; ++q) {
      first_triangle_[q].resize(static_cast<std::size_t>(n_) * n_);
      // geodesic_ratio(s, target(t, u)), its floor and quotients spelled out so that the
      // loop inlines; the same operations, so the same values.
      constexpr double floor = std::numeric_limits<double>::min();
      const double s = std::max(source(pair_of[q][0], pair_of[q][1]), floor);
      for (int t = 0; t < n_; ++t)
        for (int u = 0; u < n_; ++u) {
          const double g = std::max(target(t, u), floor);
          first_triangle_[q][static_cast<std::size_t>(t) * n_ + u] =
              t == u ? 0.0 : std::max(s / g, g / s);
        }
    }
    // Lower bounds before sample 2 is placed: the least depth-2 partial over every t2
    // (computed as at depth 2, so never above it) for each (t0, t1), and over t1 for t0.
    const std::size_t size = n_;
    pair_bound_.assign(size * size, std::numeric_limits<double>::infinity());
    first_bound_.assign(size, std::numeric_limits<double>::infinity());
    for (std::size_t t0 = 0; t0 < size; ++t0)
      for (std::size_t t1 = 0; t1 < size; ++t1) {
        if (t1 == t0) continue;
        const double r01 = first_triangle_[0][t0 * size + t1];
        const double* r02 = &first_triangle_[1][t0 * size];
        const double* r12 = &first_triangle_[2][t1 * size];
        double least = std::numeric_limits<double>::infinity();
        for (std::size_t t2 = 0; t2 < size; ++t2)
          if (t2 != t0 && t2 != t1)
            least = std::min(least, 0.0 + 2 * (std::max(std::max(r01, r02[t2]), r12[t2]) -
                                               std::min(std::min(r01, r02[t2]), r12[t2])));
        pair_bound_[t0 * size + t1] = least;
        first_bound_[t0] = std::min(first_bound_[t0], least);
      }
  }

  // eq. 3 between source sample `depth` (mapped to t) and every assigned sample.
  void assign_ratios(int t) {
    const int s = static_cast<int>(target_of_.size());
    for (int x = 0; x < s; ++x)
      ratios_(s, x) = ratios_(x, s) = geodesic_ratio(source(s, x), target(t, target_of_[x]));
  }

  // Sum of the new terms that assigning target t to source sample `depth` adds.
  double increment(int t) {
    const int s = static_cast<int>(target_of_.size());
    if (p_.measure == DistortionMeasure::normalized_geodesic) {
      double sum = 0;
      for (int x = 0; x < s; ++x) sum += std::abs(source(s, x) - target(t, target_of_[x]));
      return 2 * sum;  // terms (s, x) and (x, s)
    }
    if (s < 2) return 0;  // eq. 2 needs three correspondences
    if (s == 2) {
      // Samples 0, 1, 2: the three terms |rho01 - rho02| + |rho01 - rho12| + |rho02 - rho12|
      // are twice the spread of the three ratios, read from the table.
      const std::size_t t0 = target_of_[0], t1 = target_of_[1], size = n_;
      const double r01 = first_triangle_[0][t0 * size + t1];
      const double r02 = first_triangle_[1][t0 * size + t];
      const double r12 = first_triangle_[2][t1 * size + t];
      return 2 * (std::max({r01, r02, r12}) - std::min({r01, r02, r12}));
    }
    assign_ratios(t);
    double sum = 0;
    for (int a = 0; a < s; ++a)  // i = s, pairs {a, c} of earlier samples
      for (int c = a + 1; c < s; ++c) sum += std::abs(ratios_(s, a) - ratios_(s, c));
    for (int i = 0; i < s; ++i)  // earlier i, pairs {s, c}
      for (int c = 0; c < s; ++c)
        if (c != i) sum += std::abs(ratios_(i, s) - ratios_(i, c));
    return sum;
  }

  bool hopeless(double partial) const {
    // A relative margin keeps the bound safe against rounding (the leaf score is summed
    // in another order): ties with the K-th best are explored, never pruned.
    return partial / normaliser_ > best_.threshold() * (1 + 1e-9);
  }

  void descend(double partial) {
    ++stats_.partial_maps_visited;
    const int depth = static_cast<int>(target_of_.size());
    if (depth == m_) {
      ++stats_.complete_maps_scored;
      best_.offer({target_of_, score(p_, target_of_)});
      return;
    }
    // Cheapest extensions first: good maps early make the threshold tight early. The
    // threshold only falls, so a child hopeless now stays hopeless: it is not kept. The
    // test is hopeless() multiplied out, a little looser, so it drops nothing hopeless()
    // would keep.
    const auto children = children_.begin() + static_cast<std::ptrdiff_t>(depth) * n_;
    const double limit = best_.threshold() * (1 + 1e-9) * normaliser_ * (1 + 1e-12);
    int count = 0;
    if (depth < 2 && p_.measure == DistortionMeasure::scale_invariant) {
      // No term yet (eq. 2 needs three samples): the tabulated bounds order and prune;
      // the partial passed down stays 0.
      for (int t = 0; t < n_; ++t) {
        if (used_[t]) continue;
        const double bound = depth == 0
                                 ? first_bound_[t]
                                 : pair_bound_[static_cast<std::size_t>(target_of_[0]) * n_ + t];
        if (!(bound > limit)) children[count++] = {bound, t};
      }
    } else if (depth == 2 && p_.measure == DistortionMeasure::scale_invariant) {
      // The widest level: every child from the table in one branch-free pass.
      const std::size_t t0 = target_of_[0], t1 = target_of_[1], size = n_;
      const double r01 = first_triangle_[0][t0 * size + t1];
      const double* r02 = &first_triangle_[1][t0 * size];
      const double* r12 = &first_triangle_[2][t1 * size];
      double* bound = spread_.data();
      for (int t = 0; t < n_; ++t)
        bound[t] = partial + 2 * (std::max(std::max(r01, r02[t]), r12[t]) -
                                  std::min(std::min(r01, r02[t]), r12[t]));
      for (int t = 0; t < n_; ++t)
        if (!used_[t] && !(bound[t] > limit)) children[count++] = {bound[t], t};
    } else {
      for (int t = 0; t < n_; ++t)
        if (!used_[t]) {
          const double bound = partial + increment(t);
          if (!(bound > limit)) children[count++] = {bound, t};
        }
    }
    std::sort(children, children + count);
    for (int c = 0; c < count; ++c) {
      const auto [bound, t] = children[c];
      if (hopeless(bound)) break;  // sorted: every later child is worse
      if (p_.measure == DistortionMeasure::scale_invariant) assign_ratios(t);
      used_[t] = 1;
      target_of_.push_back(t);
      descend(depth < 2 && p_.measure == DistortionMeasure::scale_invariant ? partial : bound);
      target_of_.pop_back();
      used_[t] = 0;
    }
  }

  const SearchProblem& p_;
  int m_, n_;
  BestMaps& best_;
  SearchStats& stats_;
  Eigen::MatrixXd ratios_;  // rho between assigned samples, filled as they are assigned
  std::vector<char> used_;
  std::vector<int> target_of_;
  std::vector<std::pair<double, int>> children_;  // depth d's candidates at [d n, d n + n)
  std::array<std::vector<double>, 3> first_triangle_;
  std::vector<double> spread_;  // depth-2 bounds of one node
  std::vector<double> pair_bound_, first_bound_;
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
  check(problem);
  SearchStats local;
  BestMaps best(problem.k, problem.worst_wanted);
  BranchAndBound(problem, best, stats ? *stats : local).run();
  return best.take();
}

}  // namespace isopart
