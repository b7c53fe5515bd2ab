#include "area_balance.hpp"

#include <algorithm>
#include <cmath>

namespace isopart {

namespace {

// Samples among the first `count` of `geodesics` row `sample` within `radius` of it (the
// sample itself included).
int samples_within(const Eigen::MatrixXd& geodesics, int sample, int count, double radius) {
  int inside = 0;
  for (int k = 0; k < count; ++k) inside += geodesics(sample, k) <= radius;
  return inside;
}

}  // namespace

std::optional<double> area_imbalance(const ShapeDescriptor& scan, const ShapeDescriptor& target,
                                     const std::vector<std::pair<int, int>>& pairs, double kappa,
                                     const AreaBalanceParams& params) {
  if (pairs.empty()) return std::nullopt;
  const double r = target.dense_radius();
  // The finest radius both sequences reach, at the target's scale: each stops at its own
  // margin below its own dense radius, or at the sample cap.
  const double finest =
      std::max(target.samples.insertion_radii.back(), scan.samples.insertion_radii.back() / kappa);
  const int scan_count = scan.samples.prefix_with_radius(kappa * finest);
  const int target_count = target.samples.prefix_with_radius(finest);
  for (const double rho : params.ball_radii) {
    double sum = 0;
    int balls = 0;
    for (const auto& [i, j] : pairs) {
      if (i >= scan_count || j >= target_count) continue;  // not among the counted samples
      if (scan.boundary_distance(i) < kappa * rho * r) continue;
      const int on_scan = samples_within(scan.samples.geodesics, i, scan_count, kappa * rho * r);
      const int on_target = samples_within(target.samples.geodesics, j, target_count, rho * r);
      sum += std::abs(std::log(static_cast<double>(on_scan) / on_target));
      ++balls;
    }
    if (balls > 0) return sum / balls;
  }
  return std::nullopt;
}

}  // namespace isopart
