// Sparse LDL^T factorisation of a symmetric positive definite mesh operator in an order
// that splits the unknowns into two halves with no coupling between them and a vertex
// separator last. Each half's part of a back-substitution is then independent, so one
// solve runs on two threads; the result does not depend on how many threads there are.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <vector>

namespace isopart {

// Elimination order: first half [0, first_end), second half [first_end, second_end),
// separator [second_end, n); new_index[v] is vertex v's position.
struct BisectionOrder {
  std::vector<int> new_index;
  int first_end = 0, second_end = 0;
};

// The two halves of a vertex separator of `pattern` by METIS (METIS_ComputeVertexSeparator),
// then the separator. Each half is ordered by approximate minimum degree, unless its factor
// then has more than most_fill_per_log_size (2.5) log2(n) nonzeros per unknown, n its size
// (a compact half, such as a sphere's); then by METIS's nested dissection (METIS_NodeND),
// which every half used before and which took most of the time. On a real-like collection
// meshed at 40K vertices (10 complete shapes, 10 plane cuts, 10 range scans;
// studies/ordering_comparison) this orders in a quarter of the time for 5.5% more
// nonzeros in the factors (fewer on the range scans); a 41K-vertex sphere as before.
// geometric_bisection_order's factors have 1.2-2.5 times as many nonzeros. Deterministic:
// the same pattern gives the same order (calls from several threads take turns in METIS).
// A pattern of at most 256 unknowns, and any pattern whose METIS separator fails, is
// ordered by geometric_bisection_order; a half whose nested dissection fails keeps its
// minimum-degree order.
BisectionOrder bisection_order(const Eigen::SparseMatrix<double>& pattern,
                               const std::vector<Eigen::Vector3d>& positions);

// Geometric nested dissection: halves by the median position along the widest axis of
// `positions` (one per unknown), the separator being the first half's vertices coupled to
// the second half in `pattern`; each half split again the same way down to parts of at
// most 256 unknowns, which are ordered by approximate minimum degree (less fill than
// minimum degree alone on large meshes). The top split gives the two halves solved at once.
BisectionOrder geometric_bisection_order(const Eigen::SparseMatrix<double>& pattern,
                                         const std::vector<Eigen::Vector3d>& positions);

class BisectedCholesky {
 public:
  // Throws std::invalid_argument when the matrix is not positive definite.
  BisectedCholesky(const Eigen::SparseMatrix<double>& matrix, const BisectionOrder& order);

  // Solves matrix x = b in place for k in [1, max_block] right-hand sides stored side by
  // side in the elimination order: y[order().new_index[v] k + c] is entry v of right-hand
  // side c. One pass over the factor serves all k; each comes out bitwise as its solve
  // alone would. Thread-safe.
  void solve(int k, std::vector<double>& y) const;
  static constexpr int max_block = 8;
  const BisectionOrder& order() const { return order_; }

  long long factor_nonzeros() const { return ldlt_.matrixL().nestedExpression().nonZeros(); }

 private:
  using Ldlt =
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>>;
  BisectionOrder order_;
  Ldlt ldlt_;
};

}  // namespace isopart
