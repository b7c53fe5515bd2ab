// Weights from capsule distances; linear blend of rigid bone transforms.
#include "skinning.hpp"

#include <algorithm>
#include <limits>

#include "creature_field.hpp"

namespace isopart::synth {

Pose rest_pose(const CreatureClass& creature) {
  return {std::vector<Eigen::Matrix3d>(creature.bones.size(), Eigen::Matrix3d::Identity())};
}

SkinWeights skin_weights(const CreatureClass& creature, const Mesh& rest) {
  SkinWeights skin;
  skin.offsets.push_back(0);
  const std::size_t bones = creature.bones.size();
  std::vector<double> distance(bones);
  for (const auto& p : rest.positions) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < bones; ++b) {
      distance[b] = capsule_distance(creature.bones[b], p);
      nearest = std::min(nearest, distance[b]);
    }
    const std::size_t first = skin.weights.size();
    double total = 0;
    for (std::size_t b = 0; b < bones; ++b) {
      const double x = (distance[b] - nearest) / creature.skinning_width;
      if (x >= 1) continue;
      const double w = (1 - x) * (1 - x);
      skin.bones.push_back(static_cast<int>(b));
      skin.weights.push_back(w);
      total += w;
    }
    for (std::size_t i = first; i < skin.weights.size(); ++i) skin.weights[i] /= total;
    skin.offsets.push_back(static_cast<int>(skin.weights.size()));
  }
  return skin;
}

std::vector<Eigen::Isometry3d> bone_transforms(const CreatureClass& creature, const Pose& pose) {
  std::vector<Eigen::Isometry3d> transforms(creature.bones.size());
  for (std::size_t b = 0; b < creature.bones.size(); ++b) {
    const Bone& bone = creature.bones[b];
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.linear() = pose.rotations[b];
    local.translation() = bone.pivot - pose.rotations[b] * bone.pivot;
    transforms[b] = bone.parent < 0 ? local : transforms[bone.parent] * local;
  }
  return transforms;
}

Mesh posed_mesh(const Mesh& rest, const SkinWeights& weights,
                const std::vector<Eigen::Isometry3d>& transforms) {
  Mesh posed = rest;
  for (int v = 0; v < rest.vertex_count(); ++v) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int i = weights.offsets[v]; i < weights.offsets[v + 1]; ++i)
      p += weights.weights[i] * (transforms[weights.bones[i]] * rest.positions[v]);
    posed.positions[v] = p;
  }
  return posed;
}

}  // namespace isopart::synth
