// Does a scan fit a stored shape rigidly, up to scale? A crop or a range scan of a stored
// model is a piece of its surface: moved and scaled onto it, every point of the scan lies
// on the shape. Another pose of the same body does not fit so: limbs bent elsewhere stand
// off it. Isometry-invariant scores cannot tell a stored model from its other poses; this
// extrinsic check can, once a map gives the first alignment.
//
// The alignment: the similarity (scale, rotation, translation; no reflection) that best
// maps the map's scan samples onto their target samples (Umeyama 1991), refitted to the
// nearest share of the pairs, then iterative closest points from the scan's surface
// points (the first few hundred, an even spread) to the target's. The residual: the 0.8
// quantile of the distances of the scan's points to the tangent plane of their nearest
// target point, over √(target area): a part standing off on a fifth of the scan shows.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "shape_descriptor.hpp"

namespace isopart {

struct RigidFitParams {
  int pair_rounds = 4;           // fits to the map's pairs, each to the nearest share of the last
  double pair_kept_share = 0.7;  // of the map's pairs
  int icp_rounds = 15;           // closest-point rounds at most (fewer once the pairs stay)
  int icp_points = 128;          // the scan's first surface points the rounds move (an even
                                 // spread: a farthest-point prefix); all measure the residual
  double icp_kept_share = 0.8;   // of those points, nearest first
  double residual_quantile = 0.8;
  // The closest-point rounds may change the pairs' scale by at most this factor: a scan
  // shrunk onto a small patch of the target (a collapse the rounds can fall into) is no fit.
  double largest_scale_change = 1.25;
};

struct RigidFit {
  double residual = 0;  // the quantile of point-to-plane distances / √(target area)
  double scale = 0;     // target lengths per scan length
};

// A residual below this (of √(target area)) says the scan is a piece of the stored shape as
// it is: on the development collections most exact crops and range scans of stored models
// fit to 0.001–0.01, other poses of the same body to 0.016 and more, and no stored shape
// of another class than a query's below it (docs/experiments/2026-12-25-rigid-fit.md).
inline constexpr double rigid_fit_threshold = 0.01;

// How well `pairs` alone fit a similarity: the median distance of the scan samples, moved by
// the pairs' trimmed fit (the first stage of rigid_fit), to their target samples, over
// √(target area); nullopt for fewer than 4 pairs. A cheap screen of many maps for the few
// worth starting rigid_fit from.
std::optional<double> pair_fit_residual(const ShapeDescriptor& scan, const ShapeDescriptor& target,
                                        const std::vector<std::pair<int, int>>& pairs,
                                        const RigidFitParams& params = {});

// The fit of `scan` onto `target` started from `pairs` (scan sample, target sample);
// nullopt when either has no surface points, fewer than 4 pairs are given, or the rounds
// changed the scale by more than largest_scale_change.
std::optional<RigidFit> rigid_fit(const ShapeDescriptor& scan, const ShapeDescriptor& target,
                                  const std::vector<std::pair<int, int>>& pairs,
                                  const RigidFitParams& params = {});

}  // namespace isopart
