// Orientation consistency of a correspondence. An intrinsic measure cannot tell
// a map from its mirror image; surface orientation can: the mirror is orientation-
// reversing. For each correspondence and pairs of its geodesically nearest mapped
// neighbours, the sign of the local frame (tangent vectors to the two neighbours, and the
// normal) on the source is compared with the sign of the same frame at the images.
// Local neighbourhoods are nearly rigid, so the sign does not depend on the pose.
#pragma once

#include <utility>
#include <vector>

#include "shape_descriptor.hpp"

namespace isopart {

// Mean of sign(source frame) * sign(target frame) over correspondences and neighbour
// pairs: near +1 for an orientation-preserving map, near -1 for a mirrored one, 0 when
// undecided (fewer than three correspondences). Pairs are (source sample, target sample).
// The frame signs of each correspondence with pairs of its nearest mapped neighbours:
// their sum (+1 each agreeing frame, -1 each mirrored one) and how many decided.
struct OrientationVote {
  double sum = 0;
  int count = 0;
};
std::vector<OrientationVote> orientation_votes(const ShapeDescriptor& source,
                                               const ShapeDescriptor& target,
                                               const std::vector<std::pair<int, int>>& pairs,
                                               int neighbours = 4);

double orientation_consistency(const ShapeDescriptor& source, const ShapeDescriptor& target,
                               const std::vector<std::pair<int, int>>& pairs, int neighbours = 4);

// Per correspondence, whether its neighbourhood votes orientation-reversing: the sum of
// the votes of its `smoothing` geodesically nearest correspondences (itself included) is
// negative. A mirrored map is reversed everywhere; a map with one mirrored limb or half
// only there.
std::vector<char> reversed_neighbourhoods(const ShapeDescriptor& source,
                                          const ShapeDescriptor& target,
                                          const std::vector<std::pair<int, int>>& pairs,
                                          int smoothing = 6);

}  // namespace isopart
