// A range scan's silhouette is ragged: where the surface turns away from the camera, the
// faces seen and the faces hidden interleave, and the boundary runs in and out of narrow
// notches one or a few triangles deep. A shortest path near the silhouette must go round
// every notch, so the scan's geodesics come out longer than the scanned surface's (the
// scale factor kappa, eq. 6, with them). Closing the notches with "ears" (a new face across
// the mouth of a sharp inward turn of the boundary, sharpest first, repeated until none is
// left) gives paths their short way back and leaves a smooth boundary (a plane cut, the
// rim of a large hole) as it was.
#pragma once

#include <numbers>

#include "mesh.hpp"

namespace isopart {

struct NotchParams {
  // An ear at boundary vertex v (neighbours u and w along the boundary) closes a notch when
  // its angle at v is at most this and the faces already at v turn round it by at least
  // 2 pi minus this: the boundary folds in at v.
  double largest_ear_angle = 2 * std::numbers::pi / 3;
  // The ear's new edge u-w is at most this many mean edge lengths: a wide opening (a hole
  // behind a limb, the space between the legs) is not a notch.
  double longest_new_edge = 3;
  // The ear's normal and the vertex normals of u, v and w agree to within this angle: an
  // ear bridging two surfaces that merely come close (an arm at the side) is no notch.
  double largest_normal_angle = std::numbers::pi / 3;
};

struct ClosedNotches {
  Mesh mesh;  // the input's vertices and faces, then the ears
  int ears_added = 0;
};

// `mesh` with its boundary notches closed; the vertices (and their file ids) are unchanged.
ClosedNotches close_boundary_notches(const Mesh& mesh, const NotchParams& params = {});

}  // namespace isopart
