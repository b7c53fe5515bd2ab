// Realistic partial scans of a posed creature: a plane or ball cut that removes a limb,
// the head or a side (keeping a random 50-90% of the area as one connected piece, the
// part holding the torso), optional holes, optional remeshing, a random uniform scale
// and a shuffled vertex order, with ground truth to the class' vertex ids.
#pragma once

#include <string>
#include <vector>

#include "class_model.hpp"
#include "deterministic_random.hpp"
#include "face_selection.hpp"
#include "mesh.hpp"

namespace isopart::synth {

struct PartialOptions {
  double min_fraction = 0.5;  // kept area fraction drawn uniformly in [min, max]
  double max_fraction = 0.9;
  double hole_probability = 0.3;    // then 1 or 2 holes
  double remesh_probability = 0.5;  // isotropic remeshing: connectivity differs
  double min_scale = 0.3;           // scale drawn log-uniformly in [min, max]
  double max_scale = 3.0;
};

struct PartialScan {
  Mesh mesh;                      // scaled
  std::vector<int> ground_truth;  // partial vertex -> vertex id of the class connectivity
  double area_fraction = 0;       // kept area (unscaled) / area of the posed source
  double scale = 1;
  bool remeshed = false;
  int holes = 0;
  std::string cut;  // what was cut, e.g. "plane toward left_hand"
};

// Rest-mesh vertex at the end of an extremity (the surface point past its tip bone).
int extremity_tip_vertex(const ClassModel& model, int extremity);

// Finishing steps shared by every kind of partial, each drawing from `random`:
// a random vertex order (vertex i of the result is vertex order[i] of the input) ...
Submesh shuffled(const Submesh& piece, DeterministicRandom& random);
// ... isotropic remeshing at 0.8-1.25 times the mean edge length (ground truth follows
// each new vertex to the nearest old one) ...
Submesh remeshed(const Submesh& piece, DeterministicRandom& random);
// ... and a log-uniform scale factor in [min_scale, max_scale].
double random_scale(DeterministicRandom& random, double min_scale, double max_scale);

// The finishing steps in that order, with 1-2 holes (probability hole_probability, radius
// 4-8 % of sqrt(complete_area / pi)) before them, on a piece cut from a shape of area
// `complete_area`; ground truth: the piece's original_vertex. `cut` is left empty.
PartialScan finished_partial(Submesh piece, double complete_area, DeterministicRandom& random,
                             const PartialOptions& options);

PartialScan make_partial_scan(const ClassModel& model, const PosedShape& source,
                              DeterministicRandom& random, const PartialOptions& options);

}  // namespace isopart::synth
