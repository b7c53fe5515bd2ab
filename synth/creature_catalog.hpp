// The built-in creature classes of `isopart synth`: three topologies of extremities
// (biped: head, 2 hands, 2 feet; quadruped: head, 4 feet, tail; centaur: head, 2 hands,
// 4 feet, tail), and proportion variants for hybrid pairs and near duplicates (family
// "biped": human, slim_human, stocky_human, woman, gorilla; family "quadruped": cat,
// wolf, dog, horse).
#pragma once

#include <string>
#include <vector>

#include "creature.hpp"

namespace isopart::synth {

// All ten: human, gorilla, cat, wolf, centaur, slim_human, stocky_human, woman, dog, horse.
std::vector<std::string> creature_class_names();
// The first five (what the small, medium and large benchmark presets keep using).
std::vector<std::string> original_creature_class_names();

// Throws std::invalid_argument for an unknown name. `front_back_features` > 0 gives the
// bipeds a nose, buttocks, a chest and calves of that relative size (1: bulges of about
// 2 cm on the 1.75 m human, 3: about 6 cm); other classes ignore it.
CreatureClass creature_class(const std::string& name, double front_back_features = 0);

}  // namespace isopart::synth
