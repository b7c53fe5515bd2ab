// An articulated creature class as plain data: tapered-capsule bones in a hierarchy,
// the joint ranges its poses are drawn from, and the extremity chains a partial cut may
// remove. Classes are bilaterally symmetric under x -> -x (left is +x, y up, z forward).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace isopart::synth {

// One rotation of a joint: about `axis` (rest-pose world frame), angle drawn uniformly.
struct JointRange {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  double min_degrees = 0;
  double max_degrees = 0;
};

struct Bone {
  std::string name;
  int parent = -1;        // -1: the root, which does not move
  Eigen::Vector3d pivot;  // joint position in the rest pose; the bone rotates about it
  Eigen::Vector3d head;   // the capsule's axis segment in the rest pose
  Eigen::Vector3d tail;
  double head_radius = 0;
  double tail_radius = 0;
  std::vector<JointRange> joint;  // rotations at the pivot, composed in order; empty: rigid
  int mirror = -1;                // the bone mirrored by x -> -x (itself on the midplane)
};

// A chain of bones from the one attached to the body (root_bone) to the tip.
struct Extremity {
  std::string name;
  int root_bone = 0;
  int tip_bone = 0;
};

struct CreatureClass {
  std::string name;    // the class label, e.g. "cat"
  std::string family;  // classes of one family differ only in proportions (hybrid pairs)
  std::vector<Bone> bones;
  std::vector<Extremity> extremities;
  int torso_bone = 0;
  double blend_radius = 0;    // width of the smooth union of the capsules
  double skinning_width = 0;  // how far around a joint skinning weights blend
};

}  // namespace isopart::synth
