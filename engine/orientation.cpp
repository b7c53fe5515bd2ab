#include "orientation.hpp"

#include <algorithm>
#include <numeric>

namespace isopart {
namespace {

// A frame whose two chords are within asin(0.4) ~ 24 degrees of collinear decides nothing:
// on a limb the nearest neighbours lie along its axis, and such frames turn either way
// with the pose. A larger bound leaves fewer frames to vote; a smaller one lets the
// limbs' frames blur right and mirrored maps together
// (docs/experiments/2026-12-14-orientation-degenerate-frames.md).
constexpr double degenerate_sine = 0.4;

// Sign of det[a - o, b - o, n]: which way the frame turns, seen from the normal.
int frame_sign(const Eigen::Vector3d& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
               const Eigen::Vector3d& normal) {
  const Eigen::Vector3d u = a - o, v = b - o;
  const double det = u.cross(v).dot(normal);
  // Nearly collinear neighbours decide nothing.
  if (std::abs(det) <= degenerate_sine * u.norm() * v.norm()) return 0;
  return det > 0 ? 1 : -1;
}

}  // namespace

std::vector<OrientationVote> orientation_votes(const ShapeDescriptor& source,
                                               const ShapeDescriptor& target,
                                               const std::vector<std::pair<int, int>>& pairs,
                                               int neighbours) {
  const int n = static_cast<int>(pairs.size());
  std::vector<OrientationVote> votes(n);
  if (n < 3) return votes;
  const Eigen::MatrixXd& g = source.samples.geodesics;
  const int k = std::min(neighbours, n - 1);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) {
    const auto [si, ti] = pairs[i];
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + k + 1, order.end(),
                      [&](int a, int b) { return g(si, pairs[a].first) < g(si, pairs[b].first); });
    // order[0] is i itself (distance 0); its k nearest mapped neighbours follow.
    for (int a = 1; a <= k; ++a)
      for (int b = a + 1; b <= k; ++b) {
        const auto [sa, ta] = pairs[order[a]];
        const auto [sb, tb] = pairs[order[b]];
        const int s = frame_sign(source.sample_positions[si], source.sample_positions[sa],
                                 source.sample_positions[sb], source.sample_normals[si]);
        const int t = frame_sign(target.sample_positions[ti], target.sample_positions[ta],
                                 target.sample_positions[tb], target.sample_normals[ti]);
        if (s == 0 || t == 0) continue;
        votes[i].sum += s * t;
        ++votes[i].count;
      }
  }
  return votes;
}

double orientation_consistency(const ShapeDescriptor& source, const ShapeDescriptor& target,
                               const std::vector<std::pair<int, int>>& pairs, int neighbours) {
  double sum = 0;
  int count = 0;
  for (const OrientationVote& v : orientation_votes(source, target, pairs, neighbours)) {
    sum += v.sum;
    count += v.count;
  }
  return count ? sum / count : 0;
}

std::vector<char> reversed_neighbourhoods(const ShapeDescriptor& source,
                                          const ShapeDescriptor& target,
                                          const std::vector<std::pair<int, int>>& pairs,
                                          int smoothing) {
  const int n = static_cast<int>(pairs.size());
  std::vector<char> reversed(n, 0);
  if (n < 3) return reversed;
  const std::vector<OrientationVote> votes = orientation_votes(source, target, pairs);
  const Eigen::MatrixXd& g = source.samples.geodesics;
  const int k = std::min(smoothing, n);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) {
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) {
      return g(pairs[i].first, pairs[a].first) < g(pairs[i].first, pairs[b].first);
    });
    double sum = 0;
    for (int a = 0; a < k; ++a) sum += votes[order[a]].sum;
    reversed[i] = sum < 0;
  }
  return reversed;
}

}  // namespace isopart
