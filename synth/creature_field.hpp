// The rest-pose surface of a creature class as an implicit function: a smooth union
// (soft minimum) of tapered-capsule distances, exactly symmetric under x -> -x.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "creature.hpp"

namespace isopart::synth {

// Approximate signed distance to one bone's tapered capsule (negative inside).
double capsule_distance(const Bone& bone, const Eigen::Vector3d& point);

class CreatureField {
 public:
  explicit CreatureField(const CreatureClass& creature);

  // Soft-minimum of the capsule distances at (|x|, y, z): negative inside.
  double value(const Eigen::Vector3d& point) const;
  Eigen::Vector3d gradient(const Eigen::Vector3d& point) const;  // central differences
  // Newton steps along the gradient onto the zero level set. A point with x = 0 stays
  // at x = 0 (the field is mirror symmetric, so its gradient has no x part there).
  Eigen::Vector3d project(const Eigen::Vector3d& point) const;
  // Box {min, max} containing the surface, with a margin.
  std::array<Eigen::Vector3d, 2> bounds() const;
  double thinnest_radius() const;

 private:
  std::vector<Bone> bones_;
  double blend_radius_;
};

}  // namespace isopart::synth
