// A shape's pair signature: the distribution, over every pair (a, b) of its samples, of
// four numbers that neither a scale factor nor a rigid motion changes,
//   rho = chord / geodesic (1 on a plane, less where the surface bends between them),
//   u = cos(n_a, d), v = cos(n_b, -d)   (d the unit chord from a to b; sorted, u <= v),
//   w = n_a . n_b,
// binned into a histogram and normalised to sum 1 (the point-pair feature of Drost et al.
// 2010 with the chord length, which scale changes, replaced by rho). Farthest-point
// samples cover a surface evenly, so the pairs of a crop are a sample of the pairs of its
// whole shape: a crop's signature is close to its shape's wherever it is cut, which the
// extremities of stage 1 are not (docs/experiments/2026-12-24-pair-signature-survivors.md).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "shape_descriptor.hpp"

namespace isopart {

// Bins per number: rho over [0, 1], u and v over [-1, 1] (only u <= v stored: a triangle),
// w over [-1, 1].
struct PairSignatureBins {
  int rho = 8;
  int cosine = 6;
  int normal = 6;
  int size() const { return rho * cosine * (cosine + 1) / 2 * normal; }
};

// The signature of samples given by their positions, unit normals and geodesics (U x U;
// pairs with a zero chord or geodesic are left out). All zero when no pair counts.
std::vector<float> pair_signature(const std::vector<Eigen::Vector3d>& positions,
                                  const std::vector<Eigen::Vector3d>& normals,
                                  const Eigen::MatrixXd& geodesics,
                                  const PairSignatureBins& bins = {});

// The signature of a described shape, over all its samples.
std::vector<float> pair_signature(const ShapeDescriptor& shape, const PairSignatureBins& bins = {});

// The chi-square distance sum (p_i - q_i)^2 / (p_i + q_i) between two signatures of the
// same size: 0 for equal ones, 2 for disjoint ones.
double signature_distance(std::span<const float> p, std::span<const float> q);

}  // namespace isopart
