// Meshing, weights, and self-intersection-free random poses.
#include "class_model.hpp"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <algorithm>

#include "creature_field.hpp"
#include "deterministic_random.hpp"
#include "pose_sampler.hpp"
#include "surface_mesh_conversion.hpp"

namespace isopart::synth {

ClassModel build_class_model(const CreatureClass& creature, const SymmetricMeshingParams& params) {
  SymmetricSurface surface = mesh_symmetric_surface(CreatureField(creature), params);
  ClassModel model{creature, std::move(surface.mesh), std::move(surface.mirror), {}};
  model.weights = skin_weights(creature, model.rest);
  return model;
}

bool self_intersects(const Mesh& mesh) {
  return CGAL::Polygon_mesh_processing::does_self_intersect(to_surface_mesh(mesh));
}

PosedShape class_pose(const ClassModel& model, std::uint64_t seed, int pose_index,
                      double amplitude) {
  DeterministicRandom random(derive_seed(seed, model.creature.name + "/pose", pose_index));
  constexpr int attempts = 30;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const double scaled = amplitude * std::max(0.3, 1.0 - 0.05 * attempt);
    PosedShape shape;
    shape.pose = random_pose(model.creature, random, scaled);
    shape.bone_transforms = bone_transforms(model.creature, shape.pose);
    shape.mesh = posed_mesh(model.rest, model.weights, shape.bone_transforms);
    if (!self_intersects(shape.mesh)) return shape;
  }
  PosedShape rest;
  rest.pose = rest_pose(model.creature);
  rest.bone_transforms = bone_transforms(model.creature, rest.pose);
  rest.mesh = model.rest;
  return rest;
}

}  // namespace isopart::synth
