// The heat method's two operators as the heat solver (geodesics.cpp) builds them, for
// measuring their factorisation apart from the solver.
#pragma once

#include <Eigen/SparseCore>

#include "mesh.hpp"

namespace isopart {

// The two operators the heat solver factorises, on the mesh's intrinsic Delaunay
// triangulation brought to unit size by a power of two: M + t L_c (eq. 1 of the heat
// method) and L_c (eq. 2), with lumped mass M, cotan Laplacian L_c + 1e-8 I and t the mean
// edge length squared. For measuring their factorisation (studies/ordering_comparison).
struct HeatOperators {
  Eigen::SparseMatrix<double> heat;       // M + t L_c
  Eigen::SparseMatrix<double> laplacian;  // L_c
};
// Throws std::invalid_argument for an empty mesh or a non-finite position.
HeatOperators heat_method_operators(const Mesh& mesh);

}  // namespace isopart
