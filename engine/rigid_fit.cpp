#include "rigid_fit.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace isopart {

namespace {

using Points = Eigen::Matrix3Xd;

Points as_matrix(const std::vector<Eigen::Vector3d>& points) {
  Points m(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k) m.col(static_cast<Eigen::Index>(k)) = points[k];
  return m;
}

// The columns of `m` at `columns`.
Points columns_of(const Points& m, const std::vector<int>& columns) {
  Points out(3, static_cast<Eigen::Index>(columns.size()));
  for (std::size_t k = 0; k < columns.size(); ++k)
    out.col(static_cast<Eigen::Index>(k)) = m.col(columns[k]);
  return out;
}

// Indices of the `kept` smallest of `distances`.
std::vector<int> nearest_share(const Eigen::VectorXd& distances, int kept) {
  std::vector<int> order(static_cast<std::size_t>(distances.size()));
  std::iota(order.begin(), order.end(), 0);
  kept = std::clamp(kept, 0, static_cast<int>(order.size()));
  std::nth_element(order.begin(), order.begin() + kept, order.end(),
                   [&](int a, int b) { return distances[a] < distances[b]; });
  order.resize(static_cast<std::size_t>(kept));
  return order;
}

// The scan's points moved by `transform`.
Points moved(const Eigen::Matrix4d& transform, const Points& points) {
  return (transform.topLeftCorner<3, 3>() * points).colwise() + transform.topRightCorner<3, 1>();
}

// For every column of `from`, the nearest column of `to` and its distance (brute force: a
// few hundred points each side, one matrix product, laid out so that each point's
// candidates are contiguous).
// The search runs in float about the target points' centroid (half the bytes of double; a
// float's round-off there is far below the distances that matter); the distances returned
// are measured again in double.
void nearest_points(const Points& from, const Points& to, std::vector<int>& nearest,
                    Eigen::VectorXd& distances) {
  const Eigen::Vector3d centre = to.rowwise().mean();
  const Eigen::Matrix3Xf from_f = (from.colwise() - centre).cast<float>();
  const Eigen::Matrix3Xf to_f = (to.colwise() - centre).cast<float>();
  const Eigen::MatrixXf squared =
      (-2 * to_f.transpose() * from_f).colwise() + to_f.colwise().squaredNorm().transpose();
  nearest.resize(static_cast<std::size_t>(from.cols()));
  distances.resize(from.cols());
  for (Eigen::Index i = 0; i < from.cols(); ++i) {
    Eigen::Index j = 0;
    squared.col(i).minCoeff(&j);
    distances[i] = (from.col(i) - to.col(j)).norm();
    nearest[static_cast<std::size_t>(i)] = static_cast<int>(j);
  }
}

// The similarity that maps the pairs' scan samples onto their target samples, refitted to
// the nearest share of the pairs; `distances` the pairs' distances under it.
Eigen::Matrix4d pairs_transform(const ShapeDescriptor& scan, const ShapeDescriptor& target,
                                const std::vector<std::pair<int, int>>& pairs,
                                const RigidFitParams& params, Eigen::VectorXd& distances) {
  Points from(3, static_cast<Eigen::Index>(pairs.size())), to(3, from.cols());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    from.col(static_cast<Eigen::Index>(k)) = scan.sample_positions[pairs[k].first];
    to.col(static_cast<Eigen::Index>(k)) = target.sample_positions[pairs[k].second];
  }
  Eigen::Matrix4d transform = Eigen::umeyama(from, to, true);
  const int kept_count = std::max(4, static_cast<int>(params.pair_kept_share * pairs.size()));
  for (int round = 1; round < params.pair_rounds; ++round) {
    distances = (moved(transform, from) - to).colwise().norm();
    const std::vector<int> kept = nearest_share(distances, kept_count);
    transform = Eigen::umeyama(columns_of(from, kept), columns_of(to, kept), true);
  }
  distances = (moved(transform, from) - to).colwise().norm();
  return transform;
}

}  // namespace

std::optional<double> pair_fit_residual(const ShapeDescriptor& scan, const ShapeDescriptor& target,
                                        const std::vector<std::pair<int, int>>& pairs,
                                        const RigidFitParams& params) {
  if (pairs.size() < 4) return std::nullopt;
  Eigen::VectorXd distances;
  if (!pairs_transform(scan, target, pairs, params, distances).allFinite()) return std::nullopt;
  std::vector<double> values(distances.data(), distances.data() + distances.size());
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle / std::sqrt(target.area);
}

std::optional<RigidFit> rigid_fit(const ShapeDescriptor& scan, const ShapeDescriptor& target,
                                  const std::vector<std::pair<int, int>>& pairs,
                                  const RigidFitParams& params) {
  if (scan.surface.empty() || target.surface.empty() || pairs.size() < 4) return std::nullopt;
  // The map's pairs: fitted, then refitted to the nearest share of them.
  Eigen::VectorXd pair_distances;
  Eigen::Matrix4d transform = pairs_transform(scan, target, pairs, params, pair_distances);
  if (!transform.allFinite()) return std::nullopt;
  const auto scale_of = [](const Eigen::Matrix4d& t) {
    return std::cbrt(std::max(0.0, t.topLeftCorner<3, 3>().determinant()));
  };
  const double pairs_scale = scale_of(transform);
  // Closest points: the scan's surface onto the target's.
  const Points scan_points = as_matrix(scan.surface.positions);
  const Points target_points = as_matrix(target.surface.positions);
  const Points moving = scan_points.leftCols(
      std::min<Eigen::Index>(std::max(4, params.icp_points), scan_points.cols()));
  const int points_kept = std::max(4, static_cast<int>(params.icp_kept_share * moving.cols()));
  std::vector<int> nearest, last_nearest;
  Eigen::VectorXd distances;
  for (int round = 0; round < params.icp_rounds; ++round) {
    nearest_points(moved(transform, moving), target_points, nearest, distances);
    if (nearest == last_nearest) break;  // the same pairs would give the same fit
    const std::vector<int> kept = nearest_share(distances, points_kept);
    std::vector<int> kept_targets;
    for (const int i : kept) kept_targets.push_back(nearest[static_cast<std::size_t>(i)]);
    const Eigen::Matrix4d next =
        Eigen::umeyama(columns_of(moving, kept), columns_of(target_points, kept_targets), true);
    if (!next.allFinite()) break;
    transform = next;
    last_nearest = nearest;
  }
  const Points placed = moved(transform, scan_points);
  nearest_points(placed, target_points, nearest, distances);
  std::vector<double> plane_distances;
  for (Eigen::Index i = 0; i < placed.cols(); ++i) {
    const int j = nearest[static_cast<std::size_t>(i)];
    plane_distances.push_back(
        std::abs(target.surface.normals[j].dot(placed.col(i) - target_points.col(j))));
  }
  const auto at = plane_distances.begin() +
                  static_cast<std::ptrdiff_t>(params.residual_quantile *
                                              static_cast<double>(plane_distances.size() - 1));
  std::nth_element(plane_distances.begin(), at, plane_distances.end());
  RigidFit fit;
  fit.residual = *at / std::sqrt(target.area);
  fit.scale = scale_of(transform);
  const double change = fit.scale / pairs_scale;
  if (!std::isfinite(fit.residual) || !(change <= params.largest_scale_change) ||
      !(change >= 1 / params.largest_scale_change))
    return std::nullopt;
  return fit;
}

}  // namespace isopart
