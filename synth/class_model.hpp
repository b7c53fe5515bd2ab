// One creature class ready to pose: its rest mesh (shared connectivity of all its poses),
// the exact mirror map of that connectivity, and skinning weights.
#pragma once

#include <cstdint>
#include <vector>

#include "creature.hpp"
#include "mesh.hpp"
#include "skinning.hpp"
#include "symmetric_surface.hpp"

namespace isopart::synth {

struct ClassModel {
  CreatureClass creature;
  Mesh rest;
  std::vector<int> mirror;  // vertex -> mirror vertex
  SkinWeights weights;
};

ClassModel build_class_model(const CreatureClass& creature, const SymmetricMeshingParams& params);

struct PosedShape {
  Pose pose;
  std::vector<Eigen::Isometry3d> bone_transforms;
  Mesh mesh;
};

// Pose number `pose_index` of the class for a collection seed: drawn from its own
// stream, so it does not depend on how many other poses or partials are made; redrawn
// (with gradually smaller angles) while the posed surface intersects itself.
PosedShape class_pose(const ClassModel& model, std::uint64_t seed, int pose_index,
                      double amplitude = 1);

bool self_intersects(const Mesh& mesh);

}  // namespace isopart::synth
