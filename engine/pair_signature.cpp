#include "pair_signature.hpp"

#include <algorithm>
#include <stdexcept>

namespace isopart {
namespace {

int bin_of(double x, double lo, double hi, int bins) {
  return std::clamp(static_cast<int>((x - lo) / (hi - lo) * bins), 0, bins - 1);
}

}  // namespace

std::vector<float> pair_signature(const std::vector<Eigen::Vector3d>& positions,
                                  const std::vector<Eigen::Vector3d>& normals,
                                  const Eigen::MatrixXd& geodesics, const PairSignatureBins& bins) {
  const int n = std::min({static_cast<int>(positions.size()), static_cast<int>(normals.size()),
                          static_cast<int>(geodesics.rows()), static_cast<int>(geodesics.cols())});
  const int triangle = bins.cosine * (bins.cosine + 1) / 2;
  std::vector<double> counts(static_cast<std::size_t>(bins.size()), 0.0);
  double total = 0;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const Eigen::Vector3d chord = positions[b] - positions[a];
      const double c = chord.norm(), g = geodesics(a, b);
      if (!(c > 0) || !(g > 0)) continue;
      const Eigen::Vector3d d = chord / c;
      int iu = bin_of(normals[a].dot(d), -1, 1, bins.cosine);
      int iv = bin_of(-normals[b].dot(d), -1, 1, bins.cosine);
      if (iu > iv) std::swap(iu, iv);
      const int rho = bin_of(std::min(c / g, 1.0), 0, 1, bins.rho);
      const int w = bin_of(normals[a].dot(normals[b]), -1, 1, bins.normal);
      counts[((rho * triangle) + iv * (iv + 1) / 2 + iu) * bins.normal + w] += 1;
      total += 1;
    }
  std::vector<float> signature(counts.size(), 0.0f);
  if (total > 0)
    for (std::size_t i = 0; i < counts.size(); ++i)
      signature[i] = static_cast<float>(counts[i] / total);
  return signature;
}

std::vector<float> pair_signature(const ShapeDescriptor& shape, const PairSignatureBins& bins) {
  return pair_signature(shape.sample_positions, shape.sample_normals, shape.samples.geodesics,
                        bins);
}

double signature_distance(std::span<const float> p, std::span<const float> q) {
  if (p.size() != q.size()) throw std::invalid_argument("pair signatures of different sizes");
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double s = static_cast<double>(p[i]) + q[i];
    if (s > 0) {
      const double d = static_cast<double>(p[i]) - q[i];
      sum += d * d / s;
    }
  }
  return sum;
}

}  // namespace isopart
