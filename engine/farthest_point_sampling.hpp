// One farthest-point sample sequence per shape (docs/ARCHITECTURE.md pipeline step 3; paper
// §3, §5).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geodesics.hpp"

namespace isopart {

struct SampleSequence {
  std::vector<int> vertices;            // internal vertex ids, in insertion order
  std::vector<double> insertion_radii;  // distance to the earlier samples when chosen;
                                        // [0] is the first sample's eccentricity
  Eigen::MatrixXd geodesics;            // U x U, symmetric, zero diagonal
  double max_geodesic = 0;              // largest distance seen in any computed field

  int size() const { return static_cast<int>(vertices.size()); }
  // Length of the prefix whose insertion radius is >= r (the r-separated, r-covering
  // dense set of §5); at least min_count when the sequence has that many.
  int prefix_with_radius(double r, int min_count = 0) const;
};

struct SamplingParams {
  int base_vertices = 32;  // sources for the integral geodesic estimate (Hilaga et al.)
  int max_samples = 400;   // hard cap on U
  int min_samples = 10;    // never stop before this many (the extremities)
  double stop_radius = 0;  // stop once the next insertion radius falls below this
};

// Vertex maximising the integral geodesic function, approximated by summing distance
// fields from `base_vertices` evenly spread (farthest-point) base vertices.
int integral_geodesic_maximum(const Mesh& mesh, const GeodesicSolver& solver, int base_vertices);

// Farthest-point sampling from the integral geodesic maximum.
SampleSequence farthest_point_sequence(const Mesh& mesh, const GeodesicSolver& solver,
                                       const SamplingParams& params);

}  // namespace isopart
