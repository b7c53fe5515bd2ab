// Local area balance of a dense map: thickness relative to length, which scale-invariant
// geodesic distortion between samples hardly sees (two shapes whose limbs have the same
// lengths but other radii map with little distortion). Farthest-point samples of one
// radius spread evenly over a surface, so the samples inside a geodesic ball count its
// area in units of that radius squared. Around a matched pair (scan sample i, target
// sample j), the scan's samples within kappa rho of i (its sequence cut at kappa r) and
// the target's within rho of j (cut at r) count the two balls' areas in one unit: a ratio
// away from 1 says the stored shape is thinner or thicker there than the scan.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "shape_descriptor.hpp"

namespace isopart {

struct AreaBalanceParams {
  // Ball radii rho in units of the target's dense radius r, tried largest first: the first
  // one with a scan ball inside the scan is used (larger balls count more samples, but
  // fit inside a scan less often).
  std::vector<double> ball_radii{3.0, 2.0};
};

// Mean over the pairs (scan sample, target sample) whose scan ball lies inside the scan
// (its distance to the scan's boundary at least kappa rho) of |log(n_scan / n_target)|,
// where n counts the samples inside the ball on each shape's sequence cut at the finest
// radius both are sampled to (kappa times it on the scan). kappa is scan geodesic / target geodesic
// (eq. 6). nullopt when no pair has its ball inside the scan at any radius (a range scan is seen
// from one side only: every sample lies near its silhouette).
std::optional<double> area_imbalance(const ShapeDescriptor& scan, const ShapeDescriptor& target,
                                     const std::vector<std::pair<int, int>>& pairs, double kappa,
                                     const AreaBalanceParams& params = {});

}  // namespace isopart
