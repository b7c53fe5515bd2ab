// Joint rotations composed in the order the class lists them.
#include "pose_sampler.hpp"

#include <numbers>

namespace isopart::synth {

Pose random_pose(const CreatureClass& creature, DeterministicRandom& random, double amplitude) {
  Pose pose = rest_pose(creature);
  for (std::size_t b = 0; b < creature.bones.size(); ++b) {
    for (const auto& range : creature.bones[b].joint) {
      const double degrees = amplitude * random.uniform(range.min_degrees, range.max_degrees);
      pose.rotations[b] = pose.rotations[b] * Eigen::AngleAxisd(degrees * std::numbers::pi / 180.0,
                                                                range.axis.normalized())
                                                  .toRotationMatrix();
    }
  }
  return pose;
}

}  // namespace isopart::synth
