// Marching tetrahedra: the zero level set of a scalar field sampled on a regular grid,
// each cube split into six tetrahedra around its main diagonal.
#pragma once

#include <Eigen/Core>
#include <functional>

#include "mesh.hpp"

namespace isopart::synth {

using ScalarField = std::function<double(const Eigen::Vector3d&)>;

// Grid nodes at lower + cell_size * (i, j, k) up to `upper`. Negative values are inside;
// triangles are oriented with normals toward positive values. Where the surface leaves
// the box it is open (its border lies on the box faces). One vertex per crossed grid
// edge, so the mesh is connected wherever the surface is. Deterministic.
Mesh marching_tetrahedra(const ScalarField& field, const Eigen::Vector3d& lower,
                         const Eigen::Vector3d& upper, double cell_size);

}  // namespace isopart::synth
