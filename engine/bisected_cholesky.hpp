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

// Nested dissection by METIS: the halves and the separator of a vertex separator of
// `pattern` (METIS_ComputeVertexSeparator), each half in METIS's nested dissection order
// (METIS_NodeND), the separator last by approximate minimum degree. On 50K-vertex meshes
// its factors have about 30% fewer nonzeros than geometric_bisection_order's
// (benchmarks/ordering_comparison). Deterministic: the same pattern gives the same order
// (calls from several threads take turns in METIS). A pattern of at most 256 unknowns,
// and any pattern METIS reports an error on, is ordered by geometric_bisection_order.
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
