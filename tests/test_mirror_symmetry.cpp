// The mirror self-maps of a synthetic human in its rest pose, against the exact mirror of
// its connectivity (left-right, x -> -x) and the reflection z -> -z of the body's front and
// back (front-back; the rest pose is front-back symmetric but for the feet and hands).
#include <catch2/catch.hpp>

#include "class_model.hpp"
#include "creature_catalog.hpp"
#include "mirror_symmetry.hpp"
#include "shape_descriptor.hpp"

using namespace isopart;

namespace {

struct RestHuman {
  Mesh mesh;
  std::vector<int> mirror;  // exact, per vertex
  ShapeDescriptor descriptor;
};

const RestHuman& rest_human() {
  static const RestHuman human = [] {
    synth::SymmetricMeshingParams meshing;
    meshing.target_vertices = 3000;
    const synth::ClassModel model =
        synth::build_class_model(synth::creature_class("human"), meshing);
    RestHuman h;
    h.mesh = synth::class_pose(model, 1, 0, /*amplitude=*/0).mesh;
    h.mirror = model.mirror;
    h.descriptor = describe_shape(h.mesh, DescriptorParams{});
    return h;
  }();
  return human;
}

// Fraction of the map's defined images within `tolerance` of where `truth` says sample j
// goes.
template <typename Truth>
double fraction_near(const std::vector<int>& map, const ShapeDescriptor& shape, Truth truth,
                     double tolerance) {
  int near = 0, defined = 0;
  for (int j = 0; j < static_cast<int>(map.size()); ++j) {
    if (map[j] < 0) continue;
    ++defined;
    near += (shape.sample_positions[map[j]] - truth(j)).norm() <= tolerance;
  }
  return defined ? static_cast<double>(near) / defined : 0;
}

}  // namespace

TEST_CASE("mirror symmetry: the left-right mirror of a body is its exact mirror",
          "[mirror][synth]") {
  const RestHuman& h = rest_human();
  const SelfSymmetries symmetries = self_symmetries(h.descriptor);
  const MirrorSelfMap& lr = symmetries.left_right;
  REQUIRE_FALSE(lr.mirror_of.empty());
  CHECK(lr.orientation < 0);
  const double r = h.descriptor.dense_radius();
  const double near = fraction_near(
      lr.mirror_of, h.descriptor,
      [&](int j) { return h.mesh.positions[h.mirror[h.descriptor.samples.vertices[j]]]; }, 1.5 * r);
  // The identity is right only on the midline.
  std::vector<int> identity(lr.mirror_of.size());
  for (int j = 0; j < static_cast<int>(identity.size()); ++j) identity[j] = j;
  const double midline = fraction_near(
      identity, h.descriptor,
      [&](int j) { return h.mesh.positions[h.mirror[h.descriptor.samples.vertices[j]]]; }, 1.5 * r);
  WARN("left-right images near the true mirror " << near << ", identity " << midline
                                                 << ", orientation " << lr.orientation);
  CHECK(near >= midline + 0.3);
}

TEST_CASE("mirror symmetry: the front-back mirror swaps front and back and keeps the rest",
          "[mirror][synth]") {
  const RestHuman& h = rest_human();
  const MirrorSelfMap& fb = self_symmetries(h.descriptor).front_back;
  REQUIRE_FALSE(fb.mirror_of.empty());
  // Reversing; weakly so (about -0.2 against -0.7 for the torso alone): on a limb one dense
  // radius thick a sample's nearest mapped neighbours lie nearly on a line, and their frames
  // vote either way.
  CHECK(fb.orientation < 0);
  const double r = h.descriptor.dense_radius();
  std::vector<int> moved(fb.mirror_of.size(), -1);
  int moved_count = 0;
  for (int j = 0; j < static_cast<int>(fb.mirror_of.size()); ++j)
    if (fb.mirror_of[j] != j) {
      moved[j] = fb.mirror_of[j];
      ++moved_count;
    }
  // The torso and the limbs thick enough to have a sample on each side (22 % of the samples
  // with twins at least 1.5 r apart).
  CHECK(moved_count >= 0.5 * fb.mirror_of.size());
  const double near = fraction_near(
      moved, h.descriptor,
      [&](int j) {
        Eigen::Vector3d p = h.descriptor.sample_positions[j];
        p.z() = -p.z();
        return p;
      },
      1.5 * r);
  WARN("front-back moved " << moved_count << " of " << fb.mirror_of.size()
                           << ", near the z reflection " << near << ", orientation "
                           << fb.orientation);
  CHECK(near >= 0.8);
}
