// A random metric for search tests: the distances among random points, as geodesics are.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

namespace isopart_test {

// Distances among n random points in the unit cube.
inline Eigen::MatrixXd random_metric(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> coordinate(0, 1);
  std::vector<Eigen::Vector3d> points(n);
  for (auto& p : points) p = {coordinate(rng), coordinate(rng), coordinate(rng)};
  Eigen::MatrixXd d(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) d(i, j) = (points[i] - points[j]).norm();
  return d;
}

}  // namespace isopart_test
