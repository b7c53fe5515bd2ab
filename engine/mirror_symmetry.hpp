// The mirror self-maps of a shape's samples, found intrinsically from its
// stored descriptor. A bilaterally symmetric body has a left-right mirror (reversing, swaps
// paired extremities); a body nearly symmetric front to back (a human's front and back, a
// quadruped's back and belly) has a front-back one as well (reversing, fixes the
// extremities). An intrinsic score cannot tell a map from its images under them; surface
// orientation can, and composing a reversing match with them gives the unflipped
// candidates the K best sparse maps often lack.
#pragma once

#include <vector>

#include "shape_descriptor.hpp"

namespace isopart {

struct MirrorSelfMap {
  // mirror_of[j] = sample mirroring sample j, for the dense samples j < size(); empty when
  // the shape shows no such self-isometry.
  std::vector<int> mirror_of;
  double dhat_iso = 0;     // eq. 7 of the self-map
  double orientation = 0;  // orientation consistency (negative: reversing)
};

struct SelfSymmetries {
  MirrorSelfMap left_right;  // reversing, swaps paired extremities
  // Reversing, fixes the extremities: each dense sample to its twin, the sample at the
  // same geodesic distances from the first `sources` samples on the other side of the
  // body; a sample without one (on a thin limb, on the midline) is its own image.
  MirrorSelfMap front_back;

  // The non-empty reversing self-maps, left-right first.
  std::vector<const MirrorSelfMap*> reversing() const;
};

// Dense samples at the shape's own dense radius (ShapeDescriptor::dense_radius).
SelfSymmetries self_symmetries(const ShapeDescriptor& shape);

// The left-right mirror alone (self_symmetries(shape).left_right).
MirrorSelfMap mirror_self_map(const ShapeDescriptor& shape);

}  // namespace isopart
