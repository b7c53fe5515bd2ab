// Tapered capsules blended with an exponential soft minimum.
#include "creature_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace isopart::synth {

double capsule_distance(const Bone& bone, const Eigen::Vector3d& point) {
  const Eigen::Vector3d axis = bone.tail - bone.head;
  const double length_squared = axis.squaredNorm();
  const double t = length_squared > 0
                       ? std::clamp((point - bone.head).dot(axis) / length_squared, 0.0, 1.0)
                       : 0.0;
  const double radius = bone.head_radius + t * (bone.tail_radius - bone.head_radius);
  return (point - (bone.head + t * axis)).norm() - radius;
}

CreatureField::CreatureField(const CreatureClass& creature)
    : bones_(creature.bones), blend_radius_(creature.blend_radius) {}

double CreatureField::value(const Eigen::Vector3d& point) const {
  const Eigen::Vector3d p(std::abs(point.x()), point.y(), point.z());
  double nearest = std::numeric_limits<double>::infinity();
  thread_local std::vector<double> distances;
  distances.resize(bones_.size());
  for (std::size_t b = 0; b < bones_.size(); ++b) {
    distances[b] = capsule_distance(bones_[b], p);
    nearest = std::min(nearest, distances[b]);
  }
  double sum = 0;
  const double negligible = 40 * blend_radius_;  // exp(-40): below double precision of the sum
  for (const double d : distances)
    if (d - nearest < negligible) sum += std::exp(-(d - nearest) / blend_radius_);
  return nearest - blend_radius_ * std::log(sum);
}

Eigen::Vector3d CreatureField::gradient(const Eigen::Vector3d& point) const {
  const double h = 1e-3 * blend_radius_;
  Eigen::Vector3d g;
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Vector3d forward = point, backward = point;
    forward[axis] += h;
    backward[axis] -= h;
    g[axis] = (value(forward) - value(backward)) / (2 * h);
  }
  return g;
}

Eigen::Vector3d CreatureField::project(const Eigen::Vector3d& point) const {
  Eigen::Vector3d p = point;
  for (int step = 0; step < 8; ++step) {
    const double f = value(p);
    if (std::abs(f) < 1e-9) break;
    const Eigen::Vector3d g = gradient(p);
    const double g2 = g.squaredNorm();
    if (g2 < 1e-12) break;
    p -= (f / g2) * g;
  }
  return p;
}

std::array<Eigen::Vector3d, 2> CreatureField::bounds() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& bone : bones_) {
    for (const auto& [center, radius] :
         {std::pair{bone.head, bone.head_radius}, std::pair{bone.tail, bone.tail_radius}}) {
      lo = lo.cwiseMin(center - Eigen::Vector3d::Constant(radius));
      hi = hi.cwiseMax(center + Eigen::Vector3d::Constant(radius));
    }
  }
  // The soft union swells by at most blend_radius * log(bone count).
  const double margin =
      blend_radius_ * (1 + std::log(double(bones_.size()))) + 0.02 * (hi - lo).maxCoeff();
  return {lo - Eigen::Vector3d::Constant(margin), hi + Eigen::Vector3d::Constant(margin)};
}

double CreatureField::thinnest_radius() const {
  double thinnest = std::numeric_limits<double>::infinity();
  for (const auto& bone : bones_)
    thinnest = std::min({thinnest, bone.head_radius, bone.tail_radius});
  return thinnest;
}

}  // namespace isopart::synth
