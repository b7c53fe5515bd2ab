// Which way a mesh's faces point. Orientation consistency (orientation.hpp) reads frame
// signs as seen from the normals, so a scan whose faces point inward makes every right map
// look mirrored and every mirrored one look right.
// - A closed mesh: the sign of its volume (eq. of the divergence theorem: the sum over
//   faces of the cones from any point).
// - An open one (a cut piece, a single-view range scan): the same cone sum from the
//   centroid is unreliable, because a scan of a body is a thin shell whose centroid can lie
//   on either side of it (it turned 3 of the 20 range scans of the real-like preset inward).
//   Bodies are locally convex instead: at most points an outward normal points away from
//   the mean of the surface around it (within a tenth of the bounding-box diagonal).
#pragma once

#include "mesh.hpp"

namespace isopart {

// True when the faces, as wound, point into the body on the whole.
bool faces_point_inward(const Mesh& mesh);

// Flips the winding of every face when faces_point_inward; returns whether it did.
bool orient_outward(Mesh& mesh);

}  // namespace isopart
