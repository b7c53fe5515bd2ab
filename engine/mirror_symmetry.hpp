// The mirror self-map of a shape's samples (issue 7): the orientation-reversing
// self-isometry of a bilaterally symmetric body, found intrinsically from its stored
// descriptor. Composing an orientation-reversing match with it produces the unflipped
// candidate that the K best sparse maps often lack (extremity sets are not symmetric).
#pragma once

#include <vector>

#include "shape_descriptor.hpp"

namespace isopart {

struct MirrorSelfMap {
  // mirror_of[j] = sample mirroring sample j, for the dense samples j < size(); empty when
  // the shape shows no orientation-reversing self-isometry.
  std::vector<int> mirror_of;
  double dhat_iso = 0;     // eq. 7 of the self-map
  double orientation = 0;  // orientation consistency (negative: reversing)
};

// Dense samples at the shape's own dense radius (ShapeDescriptor::dense_radius).
MirrorSelfMap mirror_self_map(const ShapeDescriptor& shape);

}  // namespace isopart
