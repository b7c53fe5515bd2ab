// Random poses of a creature class: every joint angle drawn uniformly in its range.
#pragma once

#include "creature.hpp"
#include "deterministic_random.hpp"
#include "skinning.hpp"

namespace isopart::synth {

// `amplitude` scales every joint range (1: the class' ranges, 0: the rest pose).
Pose random_pose(const CreatureClass& creature, DeterministicRandom& random, double amplitude = 1);

}  // namespace isopart::synth
