// The built-in creature classes of `isopart synth`: three topologies of extremities
// (biped: head, 2 hands, 2 feet; quadruped: head, 4 feet, tail; centaur: head, 2 hands,
// 4 feet, tail), and proportion variants for hybrid pairs (human vs gorilla: short vs
// long arms; cat vs wolf: long vs short tail).
#pragma once

#include <string>
#include <vector>

#include "creature.hpp"

namespace isopart::synth {

std::vector<std::string> creature_class_names();  // human, gorilla, cat, wolf, centaur

// Throws std::invalid_argument for an unknown name.
CreatureClass creature_class(const std::string& name);

}  // namespace isopart::synth
