// Bone layouts of the built-in classes. Units are metres-like; each class is authored
// for its left half (x > 0) and the midplane, the right half is mirrored by the builder.
#include "creature_catalog.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace isopart::synth {

namespace {

using Eigen::Vector3d;

Vector3d mirrored(const Vector3d& p) {
  return {-p.x(), p.y(), p.z()};
}

// Reflection S R S of a rotation about `axis` is the rotation about S axis by minus the
// angle.
JointRange mirrored(const JointRange& range) {
  return {mirrored(range.axis), -range.max_degrees, -range.min_degrees};
}

class ClassBuilder {
 public:
  ClassBuilder(std::string name, std::string family, double blend_radius, double skinning_width) {
    creature_.name = std::move(name);
    creature_.family = std::move(family);
    creature_.blend_radius = blend_radius;
    creature_.skinning_width = skinning_width;
  }

  // A bone on the midplane (its own mirror).
  int center(const std::string& name, int parent, Vector3d pivot, Vector3d head, Vector3d tail,
             double head_radius, double tail_radius, std::vector<JointRange> joint = {}) {
    const int index =
        add({name, parent, pivot, head, tail, head_radius, tail_radius, std::move(joint), -1});
    creature_.bones[index].mirror = index;
    return index;
  }

  // A left bone (x > 0) and its mirrored right twin; returns the left one. `parent` is
  // the left parent (or a midplane bone); the right twin hangs from its mirror.
  int paired(const std::string& name, int parent, Vector3d pivot, Vector3d head, Vector3d tail,
             double head_radius, double tail_radius, std::vector<JointRange> joint = {}) {
    std::vector<JointRange> right_joint;
    for (const auto& range : joint) right_joint.push_back(mirrored(range));
    const int left = add({"left_" + name, parent, pivot, head, tail, head_radius, tail_radius,
                          std::move(joint), -1});
    const int right_parent = parent < 0 ? -1 : creature_.bones[parent].mirror;
    const int right = add({"right_" + name, right_parent, mirrored(pivot), mirrored(head),
                           mirrored(tail), head_radius, tail_radius, std::move(right_joint), -1});
    creature_.bones[left].mirror = right;
    creature_.bones[right].mirror = left;
    return left;
  }

  void extremity(const std::string& name, int root_bone, int tip_bone) {
    creature_.extremities.push_back({name, root_bone, tip_bone});
  }
  // The left chain and its mirror.
  void paired_extremity(const std::string& name, int left_root, int left_tip) {
    extremity("left_" + name, left_root, left_tip);
    extremity("right_" + name, creature_.bones[left_root].mirror, creature_.bones[left_tip].mirror);
  }
  void torso(int bone) { creature_.torso_bone = bone; }
  int mirror_of(int bone) const { return creature_.bones[bone].mirror; }
  const Bone& bone(int index) const { return creature_.bones[index]; }

  CreatureClass build() const { return creature_; }

 private:
  int add(Bone bone) {
    creature_.bones.push_back(std::move(bone));
    return static_cast<int>(creature_.bones.size()) - 1;
  }
  CreatureClass creature_;
};

JointRange about_x(double lo, double hi) {
  return {Vector3d::UnitX(), lo, hi};
}
JointRange about_y(double lo, double hi) {
  return {Vector3d::UnitY(), lo, hi};
}
JointRange about_z(double lo, double hi) {
  return {Vector3d::UnitZ(), lo, hi};
}

double radians(double degrees) {
  return degrees * std::numbers::pi / 180.0;
}

// A left arm hanging from `shoulder` at `angle_degrees` from vertical in the frontal
// plane: upper arm, forearm and hand; elbow and wrist flex forward. Returns the hand.
struct ArmShape {
  double angle_degrees, upper, fore, hand;
  double shoulder_radius, elbow_radius, wrist_radius, tip_radius;
};
std::pair<int, int> add_arm(ClassBuilder& builder, int parent, const Vector3d& shoulder,
                            const ArmShape& arm) {
  const double a = radians(arm.angle_degrees);
  const Vector3d direction(std::sin(a), -std::cos(a), 0.0);
  const Vector3d flex_axis = direction.cross(Vector3d::UnitZ()).normalized();
  const Vector3d elbow = shoulder + arm.upper * direction;
  const Vector3d wrist = elbow + arm.fore * direction;
  const Vector3d tip = wrist + arm.hand * direction;
  const int upper =
      builder.paired("upper_arm", parent, shoulder, shoulder, elbow, arm.shoulder_radius,
                     arm.elbow_radius, {about_z(-20, 30), about_x(-40, 40)});
  const int fore = builder.paired("forearm", upper, elbow, elbow, wrist, arm.elbow_radius,
                                  arm.wrist_radius, {{flex_axis, 0, 60}});
  const int hand = builder.paired("hand", fore, wrist, wrist, tip, arm.wrist_radius, arm.tip_radius,
                                  {{flex_axis, -20, 20}});
  return {upper, hand};
}

// A left leg from `hip` down to the ground, knee bending backwards (`knee_sign` = +1)
// or forwards (-1), and a foot pointing forwards. Returns {thigh, foot}.
struct LegShape {
  Vector3d hip, knee, ankle;
  double hip_radius, knee_radius, ankle_radius;
  double foot_back, foot_front, foot_radius, toe_radius;
  double knee_sign;
  double swing_degrees;      // forwards and backwards at the hip
  double abduction_degrees;  // outwards at the hip (inwards at most 5 degrees)
  double knee_degrees;       // flexion of the knee
  double ankle_degrees;      // either way at the ankle
};
std::pair<int, int> add_leg(ClassBuilder& builder, int parent, const std::string& prefix,
                            const LegShape& leg) {
  const double s = leg.knee_sign;
  const int upper = builder.paired(
      prefix + "upper_leg", parent, leg.hip, leg.hip, leg.knee, leg.hip_radius, leg.knee_radius,
      {about_x(-leg.swing_degrees, leg.swing_degrees), about_z(-5, leg.abduction_degrees)});
  const int lower = builder.paired(
      prefix + "lower_leg", upper, leg.knee, leg.knee, leg.ankle, leg.knee_radius, leg.ankle_radius,
      {s > 0 ? about_x(0, leg.knee_degrees) : about_x(-leg.knee_degrees, 5)});
  const Vector3d heel(leg.ankle.x(), leg.ankle.y() - 0.6 * leg.ankle_radius,
                      leg.ankle.z() - leg.foot_back);
  const Vector3d toe(leg.ankle.x(), leg.ankle.y() - 0.75 * leg.ankle_radius,
                     leg.ankle.z() + leg.foot_front);
  const int foot = builder.paired(prefix + "foot", lower, leg.ankle, heel, toe, leg.foot_radius,
                                  leg.toe_radius, {about_x(-leg.ankle_degrees, leg.ankle_degrees)});
  return {upper, foot};
}

// A midplane chain through `points` (a tail), each segment a joint.
std::pair<int, int> add_tail(ClassBuilder& builder, int parent, const std::vector<Vector3d>& points,
                             const std::vector<double>& radii) {
  int previous = parent, first = -1;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    previous =
        builder.center("tail" + std::to_string(i + 1), previous, points[i], points[i],
                       points[i + 1], radii[i], radii[i + 1], {about_x(-15, 15), about_y(-25, 25)});
    if (first < 0) first = previous;
  }
  return {first, previous};
}

struct BipedShape {
  double hip_height, pelvis_half_width, pelvis_radius;
  double spine_length, spine_bottom_radius, spine_top_radius;
  double chest_half_width, chest_radius;
  double neck_length, neck_radius, head_radius;
  Vector3d shoulder;  // left shoulder joint relative to the chest centre
  ArmShape arm;
  double hip_x, thigh, shin, thigh_radius, knee_radius, ankle_radius, foot_length;
  double hip_swing_degrees, hip_abduction_degrees;
};

struct UpperBody {
  int spine, chest, head;
};

// Pelvis, spine, chest, neck and head on the midplane starting at `base`; arms on the
// chest.
UpperBody add_upper_body(ClassBuilder& builder, int parent, const Vector3d& base,
                         const BipedShape& shape) {
  const Vector3d top = base + Vector3d(0, shape.spine_length, 0);
  const int spine = builder.center("spine", parent, base, base, top, shape.spine_bottom_radius,
                                   shape.spine_top_radius,
                                   {about_x(-10, 20), about_y(-20, 20), about_z(-10, 10)});
  const Vector3d chest_center = top + Vector3d(0, 0.4 * shape.chest_radius, 0);
  const int chest = builder.center("chest", spine, chest_center,
                                   chest_center - Vector3d(shape.chest_half_width, 0, 0),
                                   chest_center + Vector3d(shape.chest_half_width, 0, 0),
                                   shape.chest_radius, shape.chest_radius);
  const Vector3d neck_base = chest_center + Vector3d(0, 0.75 * shape.chest_radius, 0);
  const Vector3d neck_top = neck_base + Vector3d(0, shape.neck_length, 0);
  const int neck = builder.center("neck", chest, neck_base, neck_base, neck_top, shape.neck_radius,
                                  0.92 * shape.neck_radius, {about_x(-20, 20), about_z(-15, 15)});
  const Vector3d skull = neck_top + Vector3d(0, 0.85 * shape.head_radius, -0.005);
  const int head = builder.center(
      "head", neck, neck_top, skull,
      skull + Vector3d(0, 0.3 * shape.head_radius, 0.45 * shape.head_radius), shape.head_radius,
      0.95 * shape.head_radius, {about_y(-40, 40), about_x(-15, 15)});
  builder.extremity("head", neck, head);
  const auto [upper_arm, hand] = add_arm(builder, chest, chest_center + shape.shoulder, shape.arm);
  builder.paired_extremity("hand", upper_arm, hand);
  return {spine, chest, head};
}

// What tells a real body's front from its back, as rigid bones (scaled by `size`; 0 adds
// none): a nose, buttocks, a chest and calves. Without them the synthetic biped is
// nearly symmetric front to back (docs/ARCHITECTURE.md, "On the synthetic bipeds the half
// turn is as isometric as the truth").
void add_front_back_features(ClassBuilder& builder, const BipedShape& shape, int pelvis,
                             const UpperBody& upper, int lower_leg, double size) {
  const double hr = shape.head_radius, pr = shape.pelvis_radius, cr = shape.chest_radius;
  const double y = shape.hip_height;
  const Vector3d skull = builder.bone(upper.head).head;
  builder.center("nose", upper.head, skull, skull + Vector3d(0, -0.05 * hr, 0.8 * hr),
                 skull + Vector3d(0, -0.3 * hr, (0.8 + 0.4 * size) * hr), 0.28 * hr, 0.16 * hr);
  builder.paired("buttock", pelvis, {0, y, 0}, {0.75 * shape.hip_x, y - 0.15 * pr, -0.6 * pr},
                 {0.75 * shape.hip_x, y - 0.3 * pr, -0.6 * pr}, (0.45 + 0.15 * size) * pr,
                 0.45 * pr);
  const Vector3d chest = builder.bone(upper.chest).pivot;
  const double breast_x = 0.45 * shape.chest_half_width + 0.3 * cr;
  const double breast_z = (0.55 + 0.15 * size) * cr;
  builder.paired("breast", upper.chest, chest, chest + Vector3d(breast_x, -0.25 * cr, breast_z),
                 chest + Vector3d(breast_x, -0.3 * cr, breast_z), 0.5 * cr, 0.5 * cr);
  const Vector3d knee = builder.bone(lower_leg).head;
  builder.paired("calf", lower_leg, knee,
                 knee + Vector3d(0, -0.2 * shape.shin, -(0.2 + 0.3 * size) * shape.knee_radius),
                 knee + Vector3d(0, -0.55 * shape.shin, -0.2 * shape.knee_radius),
                 0.75 * shape.knee_radius, 0.6 * shape.ankle_radius);
}

CreatureClass biped(const std::string& name, const BipedShape& shape, double blend, double skinning,
                    double front_back_features) {
  ClassBuilder builder(name, "biped", blend, skinning);
  const double y = shape.hip_height;
  const int pelvis =
      builder.center("pelvis", -1, {0, y, 0}, {-shape.pelvis_half_width, y, 0},
                     {shape.pelvis_half_width, y, 0}, shape.pelvis_radius, shape.pelvis_radius);
  const UpperBody upper =
      add_upper_body(builder, pelvis, {0, y + 0.5 * shape.pelvis_radius, 0}, shape);
  builder.torso(upper.spine);
  const Vector3d hip(shape.hip_x, y - 0.02, 0);
  const Vector3d knee(shape.hip_x + 0.01, hip.y() - shape.thigh, 0);
  const Vector3d ankle(shape.hip_x + 0.02, knee.y() - shape.shin, 0);
  const auto [thigh, foot] = add_leg(
      builder, pelvis, "",
      {hip, knee, ankle, shape.thigh_radius, shape.knee_radius, shape.ankle_radius,
       0.25 * shape.foot_length, 0.75 * shape.foot_length, shape.ankle_radius,
       0.8 * shape.ankle_radius, +1, shape.hip_swing_degrees, shape.hip_abduction_degrees, 55, 20});
  builder.paired_extremity("foot", thigh, foot);
  if (front_back_features > 0)
    add_front_back_features(builder, shape, pelvis, upper, builder.bone(foot).parent,
                            front_back_features);
  return builder.build();
}

CreatureClass human(double front_back_features) {
  BipedShape shape{};
  shape.hip_height = 0.92;
  shape.pelvis_half_width = 0.07;
  shape.pelvis_radius = 0.12;
  shape.spine_length = 0.34;
  shape.spine_bottom_radius = 0.125;
  shape.spine_top_radius = 0.14;
  shape.chest_half_width = 0.11;
  shape.chest_radius = 0.125;
  shape.neck_length = 0.1;
  shape.neck_radius = 0.055;
  shape.head_radius = 0.095;
  shape.shoulder = {0.2, 0.03, 0};
  shape.arm = {50, 0.29, 0.26, 0.11, 0.05, 0.042, 0.034, 0.028};
  shape.hip_x = 0.1;
  shape.thigh = 0.41;
  shape.shin = 0.4;
  shape.thigh_radius = 0.08;
  shape.knee_radius = 0.058;
  shape.ankle_radius = 0.045;
  shape.foot_length = 0.18;
  shape.hip_swing_degrees = 35;
  shape.hip_abduction_degrees = 18;
  return biped("human", shape, 0.012, 0.05, front_back_features);
}

// Near duplicates of the human (family "biped", same bones and joint ranges): only the
// lengths and radii differ. Tall and slender: longer limbs, thinner everywhere.
CreatureClass slim_human(double front_back_features) {
  BipedShape shape{};
  shape.hip_height = 1.0;
  shape.pelvis_half_width = 0.06;
  shape.pelvis_radius = 0.1;
  shape.spine_length = 0.38;
  shape.spine_bottom_radius = 0.1;
  shape.spine_top_radius = 0.115;
  shape.chest_half_width = 0.1;
  shape.chest_radius = 0.105;
  shape.neck_length = 0.11;
  shape.neck_radius = 0.048;
  shape.head_radius = 0.09;
  shape.shoulder = {0.18, 0.03, 0};
  shape.arm = {50, 0.32, 0.29, 0.12, 0.043, 0.036, 0.029, 0.024};
  shape.hip_x = 0.09;
  shape.thigh = 0.46;
  shape.shin = 0.45;
  shape.thigh_radius = 0.068;
  shape.knee_radius = 0.05;
  shape.ankle_radius = 0.038;
  shape.foot_length = 0.19;
  shape.hip_swing_degrees = 35;
  shape.hip_abduction_degrees = 18;
  return biped("slim_human", shape, 0.011, 0.05, front_back_features);
}

// Short limbs, a thick trunk and thick limbs.
CreatureClass stocky_human(double front_back_features) {
  BipedShape shape{};
  shape.hip_height = 0.84;
  shape.pelvis_half_width = 0.08;
  shape.pelvis_radius = 0.135;
  shape.spine_length = 0.33;
  shape.spine_bottom_radius = 0.145;
  shape.spine_top_radius = 0.16;
  shape.chest_half_width = 0.12;
  shape.chest_radius = 0.14;
  shape.neck_length = 0.07;
  shape.neck_radius = 0.065;
  shape.head_radius = 0.1;
  shape.shoulder = {0.22, 0.03, 0};
  shape.arm = {50, 0.265, 0.235, 0.1, 0.06, 0.05, 0.04, 0.033};
  shape.hip_x = 0.11;
  shape.thigh = 0.375;
  shape.shin = 0.365;
  shape.thigh_radius = 0.095;
  shape.knee_radius = 0.068;
  shape.ankle_radius = 0.052;
  shape.foot_length = 0.18;
  shape.hip_swing_degrees = 35;
  shape.hip_abduction_degrees = 18;
  return biped("stocky_human", shape, 0.013, 0.05, front_back_features);
}

// Narrow shoulders and chest, a wider pelvis, slightly shorter limbs.
CreatureClass woman(double front_back_features) {
  BipedShape shape{};
  shape.hip_height = 0.9;
  shape.pelvis_half_width = 0.085;
  shape.pelvis_radius = 0.125;
  shape.spine_length = 0.32;
  shape.spine_bottom_radius = 0.11;
  shape.spine_top_radius = 0.125;
  shape.chest_half_width = 0.09;
  shape.chest_radius = 0.115;
  shape.neck_length = 0.1;
  shape.neck_radius = 0.048;
  shape.head_radius = 0.09;
  shape.shoulder = {0.175, 0.03, 0};
  shape.arm = {50, 0.28, 0.25, 0.1, 0.044, 0.036, 0.03, 0.025};
  shape.hip_x = 0.105;
  shape.thigh = 0.405;
  shape.shin = 0.395;
  shape.thigh_radius = 0.082;
  shape.knee_radius = 0.054;
  shape.ankle_radius = 0.04;
  shape.foot_length = 0.16;
  shape.hip_swing_degrees = 35;
  shape.hip_abduction_degrees = 18;
  return biped("woman", shape, 0.011, 0.05, front_back_features);
}

// Same topology as the human: long arms, short legs, a heavier trunk.
CreatureClass gorilla(double front_back_features) {
  BipedShape shape{};
  shape.hip_height = 0.72;
  shape.pelvis_half_width = 0.08;
  shape.pelvis_radius = 0.14;
  shape.spine_length = 0.34;
  shape.spine_bottom_radius = 0.15;
  shape.spine_top_radius = 0.175;
  shape.chest_half_width = 0.14;
  shape.chest_radius = 0.155;
  shape.neck_length = 0.06;
  shape.neck_radius = 0.075;
  shape.head_radius = 0.1;
  shape.shoulder = {0.25, 0.03, 0};
  shape.arm = {27, 0.38, 0.36, 0.15, 0.07, 0.058, 0.05, 0.04};
  shape.hip_x = 0.12;
  shape.thigh = 0.32;
  shape.shin = 0.3;
  shape.thigh_radius = 0.095;
  shape.knee_radius = 0.072;
  shape.ankle_radius = 0.055;
  shape.foot_length = 0.2;
  shape.hip_swing_degrees = 25;  // short thick legs close together
  shape.hip_abduction_degrees = 12;
  return biped("gorilla", shape, 0.014, 0.055, front_back_features);
}

struct QuadrupedShape {
  double body_height, body_back, body_front, back_radius, front_radius;
  double leg_x, shoulder_z, hip_z, leg_radius, paw_radius;
  Vector3d neck_top, skull, snout;
  double neck_radius, skull_radius, snout_radius;
  std::vector<Vector3d> tail;
  std::vector<double> tail_radii;
};

// A body along z with four legs, a neck and head in front, a tail behind. Returns the
// body bone.
int add_quadruped_body(ClassBuilder& builder, const QuadrupedShape& shape) {
  const double h = shape.body_height;
  const int body =
      builder.center("body", -1, {0, h, 0}, {0, h, shape.body_back},
                     {0, h + 0.01, shape.body_front}, shape.back_radius, shape.front_radius);
  builder.torso(body);
  const Vector3d neck_base(0, h + 0.3 * shape.front_radius, shape.body_front);
  const int neck =
      builder.center("neck", body, neck_base, neck_base, shape.neck_top, shape.neck_radius,
                     0.9 * shape.neck_radius, {about_x(-15, 15), about_y(-20, 20)});
  const int head =
      builder.center("head", neck, shape.neck_top, shape.skull, shape.snout, shape.skull_radius,
                     shape.snout_radius, {about_x(-10, 10), about_y(-15, 15)});
  builder.extremity("head", neck, head);
  const double r = shape.leg_radius;
  const double top = h - 0.35 * shape.front_radius;
  const double ground = shape.paw_radius;
  const double knee_height = ground + 0.5 * (top - ground);
  const auto [front_leg, front_foot] =
      add_leg(builder, body, "front_",
              {{shape.leg_x, top, shape.shoulder_z},
               {shape.leg_x + 0.005, knee_height, shape.shoulder_z + 0.1 * (top - ground)},
               {shape.leg_x + 0.005, ground + 0.4 * r, shape.shoulder_z},
               1.3 * r,
               r,
               0.8 * r,
               0.2 * r,
               1.6 * r,
               shape.paw_radius,
               0.9 * shape.paw_radius,
               +1,
               22,
               10,
               40,
               12});
  builder.paired_extremity("front_foot", front_leg, front_foot);
  const auto [hind_leg, hind_foot] =
      add_leg(builder, body, "hind_",
              {{shape.leg_x, top, shape.hip_z},
               {shape.leg_x + 0.005, knee_height, shape.hip_z + 0.25 * (top - ground)},
               {shape.leg_x + 0.005, ground + 0.4 * r, shape.hip_z},
               1.6 * r,
               r,
               0.8 * r,
               0.2 * r,
               1.6 * r,
               shape.paw_radius,
               0.9 * shape.paw_radius,
               -1,
               18,
               10,
               35,
               12});
  builder.paired_extremity("hind_foot", hind_leg, hind_foot);
  const auto [tail_root, tail_tip] = add_tail(builder, body, shape.tail, shape.tail_radii);
  builder.extremity("tail", tail_root, tail_tip);
  return body;
}

CreatureClass cat() {
  ClassBuilder builder("cat", "quadruped", 0.007, 0.025);
  QuadrupedShape shape{};
  shape.body_height = 0.3;
  shape.body_back = -0.22;
  shape.body_front = 0.2;
  shape.back_radius = 0.085;
  shape.front_radius = 0.09;
  shape.leg_x = 0.065;
  shape.shoulder_z = 0.16;
  shape.hip_z = -0.16;
  shape.leg_radius = 0.03;
  shape.paw_radius = 0.024;
  shape.neck_top = {0, 0.42, 0.31};
  shape.neck_radius = 0.055;
  shape.skull = {0, 0.45, 0.33};
  shape.snout = {0, 0.43, 0.4};
  shape.skull_radius = 0.065;
  shape.snout_radius = 0.045;
  shape.tail = {
      {0, 0.32, -0.27}, {0, 0.35, -0.4}, {0, 0.41, -0.5}, {0, 0.49, -0.57}, {0, 0.59, -0.6}};
  shape.tail_radii = {0.024, 0.021, 0.019, 0.017, 0.015};
  add_quadruped_body(builder, shape);
  return builder.build();
}

// The cat's topology with a short bushy tail, longer legs and a long snout.
CreatureClass wolf() {
  ClassBuilder builder("wolf", "quadruped", 0.008, 0.03);
  QuadrupedShape shape{};
  shape.body_height = 0.4;
  shape.body_back = -0.26;
  shape.body_front = 0.24;
  shape.back_radius = 0.095;
  shape.front_radius = 0.11;
  shape.leg_x = 0.075;
  shape.shoulder_z = 0.19;
  shape.hip_z = -0.19;
  shape.leg_radius = 0.034;
  shape.paw_radius = 0.028;
  shape.neck_top = {0, 0.52, 0.37};
  shape.neck_radius = 0.065;
  shape.skull = {0, 0.55, 0.4};
  shape.snout = {0, 0.51, 0.55};
  shape.skull_radius = 0.07;
  shape.snout_radius = 0.032;
  shape.tail = {{0, 0.41, -0.33}, {0, 0.37, -0.44}, {0, 0.3, -0.5}};
  shape.tail_radii = {0.042, 0.038, 0.03};
  add_quadruped_body(builder, shape);
  return builder.build();
}

// Between the cat and the wolf: a long thin raised tail, a medium snout.
CreatureClass dog() {
  ClassBuilder builder("dog", "quadruped", 0.008, 0.028);
  QuadrupedShape shape{};
  shape.body_height = 0.34;
  shape.body_back = -0.22;
  shape.body_front = 0.2;
  shape.back_radius = 0.085;
  shape.front_radius = 0.1;
  shape.leg_x = 0.07;
  shape.shoulder_z = 0.16;
  shape.hip_z = -0.16;
  shape.leg_radius = 0.032;
  shape.paw_radius = 0.027;
  shape.neck_top = {0, 0.47, 0.3};
  shape.neck_radius = 0.06;
  shape.skull = {0, 0.5, 0.33};
  shape.snout = {0, 0.47, 0.44};
  shape.skull_radius = 0.068;
  shape.snout_radius = 0.036;
  shape.tail = {{0, 0.36, -0.27}, {0, 0.42, -0.36}, {0, 0.5, -0.42}, {0, 0.58, -0.45}};
  shape.tail_radii = {0.022, 0.019, 0.016, 0.013};
  add_quadruped_body(builder, shape);
  return builder.build();
}

// Long legs, a long raised neck and a long head, a hanging tail.
CreatureClass horse() {
  ClassBuilder builder("horse", "quadruped", 0.014, 0.05);
  QuadrupedShape shape{};
  shape.body_height = 0.9;
  shape.body_back = -0.45;
  shape.body_front = 0.38;
  shape.back_radius = 0.17;
  shape.front_radius = 0.19;
  shape.leg_x = 0.11;
  shape.shoulder_z = 0.3;
  shape.hip_z = -0.35;
  shape.leg_radius = 0.045;
  shape.paw_radius = 0.04;
  shape.neck_top = {0, 1.35, 0.65};
  shape.neck_radius = 0.1;
  shape.skull = {0, 1.4, 0.7};
  shape.snout = {0, 1.2, 0.95};
  shape.skull_radius = 0.085;
  shape.snout_radius = 0.06;
  shape.tail = {{0, 0.98, -0.6}, {0, 0.85, -0.7}, {0, 0.65, -0.75}};
  shape.tail_radii = {0.045, 0.04, 0.03};
  add_quadruped_body(builder, shape);
  return builder.build();
}

// A horse-like body with four legs and a tail, and a human trunk with arms and head.
CreatureClass centaur() {
  ClassBuilder builder("centaur", "centaur", 0.014, 0.05);
  QuadrupedShape shape{};
  shape.body_height = 0.95;
  shape.body_back = -0.42;
  shape.body_front = 0.3;
  shape.back_radius = 0.2;
  shape.front_radius = 0.22;
  shape.leg_x = 0.13;
  shape.shoulder_z = 0.26;
  shape.hip_z = -0.33;
  shape.leg_radius = 0.055;
  shape.paw_radius = 0.048;
  const double h = shape.body_height;
  // The horse has no neck of its own: the human trunk stands where it would be.
  const int body =
      builder.center("body", -1, {0, h, 0}, {0, h, shape.body_back},
                     {0, h + 0.02, shape.body_front}, shape.back_radius, shape.front_radius);
  builder.torso(body);
  const double r = shape.leg_radius;
  const double top = h - 0.35 * shape.front_radius;
  const double ground = shape.paw_radius;
  const double knee_height = ground + 0.5 * (top - ground);
  const auto [front_leg, front_foot] =
      add_leg(builder, body, "front_",
              {{shape.leg_x, top, shape.shoulder_z},
               {shape.leg_x + 0.01, knee_height, shape.shoulder_z + 0.05},
               {shape.leg_x + 0.01, ground + 0.4 * r, shape.shoulder_z},
               1.35 * r,
               r,
               0.8 * r,
               0.2 * r,
               1.2 * r,
               shape.paw_radius,
               0.9 * shape.paw_radius,
               +1,
               22,
               10,
               40,
               12});
  builder.paired_extremity("front_foot", front_leg, front_foot);
  const auto [hind_leg, hind_foot] = add_leg(builder, body, "hind_",
                                             {{shape.leg_x, top, shape.hip_z},
                                              {shape.leg_x + 0.01, knee_height, shape.hip_z + 0.08},
                                              {shape.leg_x + 0.01, ground + 0.4 * r, shape.hip_z},
                                              1.6 * r,
                                              r,
                                              0.8 * r,
                                              0.2 * r,
                                              1.2 * r,
                                              shape.paw_radius,
                                              0.9 * shape.paw_radius,
                                              -1,
                                              18,
                                              10,
                                              35,
                                              12});
  builder.paired_extremity("hind_foot", hind_leg, hind_foot);
  const auto [tail_root, tail_tip] = add_tail(
      builder, body, {{0, 1.0, -0.6}, {0, 0.92, -0.78}, {0, 0.74, -0.87}}, {0.05, 0.042, 0.034});
  builder.extremity("tail", tail_root, tail_tip);

  BipedShape trunk{};
  trunk.spine_length = 0.36;
  trunk.spine_bottom_radius = 0.14;
  trunk.spine_top_radius = 0.135;
  trunk.chest_half_width = 0.1;
  trunk.chest_radius = 0.12;
  trunk.neck_length = 0.09;
  trunk.neck_radius = 0.05;
  trunk.head_radius = 0.09;
  trunk.shoulder = {0.19, 0.03, 0};
  trunk.arm = {50, 0.28, 0.25, 0.1, 0.048, 0.04, 0.033, 0.027};
  add_upper_body(builder, body, {0, h + 0.12, shape.body_front + 0.1}, trunk);
  builder.torso(body);
  return builder.build();
}

}  // namespace

std::vector<std::string> creature_class_names() {
  return {"human",      "gorilla",      "cat",   "wolf", "centaur",
          "slim_human", "stocky_human", "woman", "dog",  "horse"};
}

std::vector<std::string> original_creature_class_names() {
  return {"human", "gorilla", "cat", "wolf", "centaur"};
}

CreatureClass creature_class(const std::string& name, double front_back_features) {
  if (name == "human") return human(front_back_features);
  if (name == "gorilla") return gorilla(front_back_features);
  if (name == "cat") return cat();
  if (name == "wolf") return wolf();
  if (name == "centaur") return centaur();
  if (name == "slim_human") return slim_human(front_back_features);
  if (name == "stocky_human") return stocky_human(front_back_features);
  if (name == "woman") return woman(front_back_features);
  if (name == "dog") return dog();
  if (name == "horse") return horse();
  std::string known;
  for (const auto& n : creature_class_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown creature class '" + name + "' (known: " + known + ")");
}

}  // namespace isopart::synth
