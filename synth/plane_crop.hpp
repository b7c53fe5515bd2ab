// Plane-cut crops of any mesh (no skeleton needed): a plane of random direction keeps a
// random share of the area, the one piece behind it that holds the vertex farthest back
// along its normal; then the finishing steps of every partial (holes, remeshing, vertex
// shuffle, scale), with ground truth to the mesh's vertex ids.
#pragma once

#include "deterministic_random.hpp"
#include "mesh.hpp"
#include "partial_recipe.hpp"

namespace isopart::synth {

// Tries up to 24 directions for a kept area fraction in [min_fraction, max_fraction]
// (within 0.02), stopping at the first within 0.03 of its drawn target. Throws
// std::runtime_error when none keeps such a share in one piece.
PartialScan make_plane_crop(const Mesh& mesh, DeterministicRandom& random,
                            const PartialOptions& options);

}  // namespace isopart::synth
