// How much a scan's depth noise lengthens the paths on it. A noisy surface zig-zags: each
// edge carries, besides its run along the surface, a rise across it, so every geodesic
// measured on the scan comes out longer than on the surface scanned, and the scale factor
// kappa (eq. 6) with it (about +3 % on the real-like preset's range scans).
//
// The rise is measured against a smoothed copy (Taubin's lambda|mu smoothing, which does
// not shrink the shape; boundary vertices fixed): h_v = (p_v - s_v) . n_v, the offset of
// vertex v from its smoothed position s_v along the smoothed normal n_v. An edge of length
// l whose ends rise by h_u and h_v runs sqrt(l^2 - (h_u - h_v)^2) along the surface, and
//   lengthening = sum of l / sum of sqrt(l^2 - (h_u - h_v)^2)   (>= 1).
// Only offsets across the surface count, so a flat mesh gives exactly 1 however its
// vertices lie in the plane, and a smooth curved one barely more (the smoothing's own
// offsets vary slowly from vertex to vertex).
#pragma once

#include <vector>

#include "mesh.hpp"

namespace isopart {

// Taubin smoothing steps (each a lambda step and a mu step). More steps remove more of the
// noise and move a smooth surface little: on the real-like preset's range scans the median
// lengthening is 1.026 after 10 steps, 1.031 after 30, 1.035 after 100, and on its plane
// cuts 1.001, 1.002 and 1.003.
inline constexpr int noise_smoothing_steps = 30;

// `boundary` = boundary_vertices(mesh), held fixed by the smoothing.
double noise_lengthening(const Mesh& mesh, const std::vector<int>& boundary,
                         int smoothing_steps = noise_smoothing_steps);

}  // namespace isopart
