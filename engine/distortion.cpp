#include "distortion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace isopart {

DistortionMeasure parse_distortion_measure(const std::string& name) {
  if (name == "d1") return DistortionMeasure::scale_invariant;
  if (name == "d2") return DistortionMeasure::normalized_geodesic;
  throw std::invalid_argument("unknown distortion measure '" + name + "' (d1 or d2)");
}

std::string to_string(DistortionMeasure measure) {
  return measure == DistortionMeasure::scale_invariant ? "d1" : "d2";
}

double geodesic_ratio(double source_distance, double target_distance) {
  // Coincident samples (distance 0) would divide by zero; the smallest normal double keeps
  // the ratio finite and huge, which is what such a pair deserves.
  constexpr double floor = std::numeric_limits<double>::min();
  const double s = std::max(source_distance, floor), t = std::max(target_distance, floor);
  return std::max(s / t, t / s);
}

double scale_invariant_distortion(const Eigen::MatrixXd& source_geodesics,
                                  const Eigen::MatrixXd& target_geodesics, const IndexPairs& map) {
  const int n = static_cast<int>(map.size());
  if (n < 3) throw std::invalid_argument("D_iso^(1) needs at least 3 correspondences");
  const double pairs_of_others = (n - 1) * (n - 2) / 2.0;  // |C(§')|, eq. 2
  // Each side in units of its own sample set's largest distance: eq. 3's ratios then do
  // not depend on the files' units, so the value is the same at any input scale.
  const double source_unit = source_geodesics.maxCoeff(), target_unit = target_geodesics.maxCoeff();
  double total = 0;
  std::vector<double> rho(n);
  for (int i = 0; i < n; ++i) {
    const auto [si, tj] = map[i];
    for (int k = 0; k < n; ++k)  // eq. 3 against every other correspondence
      rho[k] = geodesic_ratio(source_geodesics(si, map[k].first) / source_unit,
                              target_geodesics(tj, map[k].second) / target_unit);
    double sum = 0;
    for (int a = 0; a < n; ++a)
      for (int c = a + 1; c < n; ++c)
        if (a != i && c != i) sum += std::abs(rho[a] - rho[c]);
    total += sum / pairs_of_others;  // eq. 2
  }
  return total / n;  // eq. 1
}

double normalized_geodesic_distortion(const Eigen::MatrixXd& source_geodesics,
                                      const Eigen::MatrixXd& target_geodesics,
                                      const IndexPairs& map) {
  const int n = static_cast<int>(map.size());
  if (n < 2) throw std::invalid_argument("D_iso^(2) needs at least 2 correspondences");
  const double source_max = source_geodesics.maxCoeff(), target_max = target_geodesics.maxCoeff();
  double total = 0;
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    for (int l = 0; l < n; ++l)
      if (l != i)
        sum += std::abs(source_geodesics(map[i].first, map[l].first) / source_max -
                        target_geodesics(map[i].second, map[l].second) / target_max);
    total += sum / (n - 1);  // eq. 5
  }
  return total / n;  // eq. 4
}

double distortion(DistortionMeasure measure, const Eigen::MatrixXd& source_geodesics,
                  const Eigen::MatrixXd& target_geodesics, const IndexPairs& map) {
  return measure == DistortionMeasure::scale_invariant
             ? scale_invariant_distortion(source_geodesics, target_geodesics, map)
             : normalized_geodesic_distortion(source_geodesics, target_geodesics, map);
}

double scale_factor(const Eigen::MatrixXd& source_geodesics,
                    const Eigen::MatrixXd& target_geodesics, const IndexPairs& map) {
  const int n = static_cast<int>(map.size());
  if (n < 2) throw std::invalid_argument("kappa needs at least 2 correspondences");
  double sum = 0;
  for (int a = 0; a < n; ++a)
    for (int c = a + 1; c < n; ++c)
      sum += source_geodesics(map[a].first, map[c].first) /
             target_geodesics(map[a].second, map[c].second);
  return sum / (n * (n - 1) / 2.0);  // eq. 6
}

double dense_distortion(const Eigen::MatrixXd& source_geodesics,
                        const Eigen::MatrixXd& target_geodesics, const IndexPairs& map,
                        double kappa, double target_max_geodesic) {
  const int n = static_cast<int>(map.size());
  if (n < 2) return 0;
  double total = 0;
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    for (int l = 0; l < n; ++l)
      if (l != i)
        sum += std::abs(source_geodesics(map[i].first, map[l].first) / kappa -
                        target_geodesics(map[i].second, map[l].second));
    total += sum / (n - 1);
  }
  return total / n / target_max_geodesic;
}

}  // namespace isopart
