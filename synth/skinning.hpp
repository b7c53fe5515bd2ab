// Linear-blend skinning of a creature mesh: smooth per-vertex bone weights computed once
// on the rest pose, bone transforms of a pose (rotations at the joints down the
// hierarchy), and the posed mesh, which keeps the rest connectivity.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "creature.hpp"
#include "mesh.hpp"

namespace isopart::synth {

// A pose: one rotation per bone about its pivot, in the rest-pose frame of its parent.
struct Pose {
  std::vector<Eigen::Matrix3d> rotations;
};

Pose rest_pose(const CreatureClass& creature);

// Sparse weights: vertex v has bones[offsets[v] .. offsets[v+1]) with the given weights
// (summing to 1).
struct SkinWeights {
  std::vector<int> offsets;
  std::vector<int> bones;
  std::vector<double> weights;
};

// Weight of bone b at a vertex falls from 1 (its capsule is the nearest) to 0 when b's
// capsule is `skinning_width` farther than the nearest one; continuous everywhere.
SkinWeights skin_weights(const CreatureClass& creature, const Mesh& rest);

// World transform of every bone: parent's transform, then the bone's rotation about its
// rest pivot. Bones are ordered parents first.
std::vector<Eigen::Isometry3d> bone_transforms(const CreatureClass& creature, const Pose& pose);

Mesh posed_mesh(const Mesh& rest, const SkinWeights& weights,
                const std::vector<Eigen::Isometry3d>& transforms);

}  // namespace isopart::synth
