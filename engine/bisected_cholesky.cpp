#include "bisected_cholesky.hpp"

#include <tbb/parallel_invoke.h>

#include <Eigen/OrderingMethods>
#include <algorithm>
#include <array>
#include <stdexcept>

namespace isopart {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// Geometric nested dissection: `members` split at the median along their widest axis,
// the first half's vertices coupled to the second half moved to a separator; both halves
// ordered recursively, then the separator. Small parts by minimum degree.
class NestedDissection {
 public:
  NestedDissection(const SparseMatrix& pattern, const std::vector<Eigen::Vector3d>& positions)
      : pattern_(pattern),
        positions_(positions),
        part_(pattern.rows(), -1),
        local_of_(pattern.rows(), -1) {}

  // Appends `members` in elimination order to `order`; returns the sizes of the first half,
  // the second half and the separator of the top split (all in the first when not split).
  std::array<int, 3> order(std::vector<int> members, std::vector<int>& order) {
    if (static_cast<int>(members.size()) <= leaf_size) {
      append_minimum_degree(members, order);
      return {static_cast<int>(members.size()), 0, 0};
    }
    Eigen::Vector3d low = positions_[members[0]], high = low;
    for (int v : members) {
      low = low.cwiseMin(positions_[v]);
      high = high.cwiseMax(positions_[v]);
    }
    int axis = 0;
    (high - low).maxCoeff(&axis);
    const auto median = members.begin() + members.size() / 2;
    std::nth_element(members.begin(), median, members.end(), [&](int a, int b) {
      const double pa = positions_[a][axis], pb = positions_[b][axis];
      return pa != pb ? pa < pb : a < b;
    });
    const int tag = next_tag_;
    next_tag_ += 3;  // tag: first half, tag + 1: second half, tag + 2: separator
    for (auto it = members.begin(); it != members.end(); ++it)
      part_[*it] = it < median ? tag : tag + 1;
    for (int j : members)
      if (part_[j] == tag + 1)
        for (SparseMatrix::InnerIterator it(pattern_, j); it; ++it)
          if (part_[it.row()] == tag) part_[it.row()] = tag + 2;
    std::vector<int> halves[3];
    for (int v : members) halves[part_[v] - tag].push_back(v);
    const std::size_t before = order.size();
    this->order(std::move(halves[0]), order);
    const int first = static_cast<int>(order.size() - before);
    this->order(std::move(halves[1]), order);
    const int second = static_cast<int>(order.size() - before) - first;
    const int separator = static_cast<int>(halves[2].size());
    append_minimum_degree(halves[2], order);
    return {first, second, separator};
  }

 private:
  static constexpr int leaf_size = 256;

  void append_minimum_degree(const std::vector<int>& members, std::vector<int>& order) {
    const int size = static_cast<int>(members.size());
    if (size == 0) return;
    for (int local = 0; local < size; ++local) local_of_[members[local]] = local;
    std::vector<Eigen::Triplet<double>> entries;
    for (int local = 0; local < size; ++local)
      for (SparseMatrix::InnerIterator it(pattern_, members[local]); it; ++it) {
        const int other = local_of_[it.row()];
        if (other >= 0 && other < size && members[other] == it.row())
          entries.emplace_back(other, local, 1.0);
      }
    SparseMatrix block(size, size);
    block.setFromTriplets(entries.begin(), entries.end());
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> permutation;
    Eigen::AMDOrdering<int>()(block, permutation);
    // indices()[k] = the local unknown eliminated k-th (Eigen's convention for orderings).
    for (int k = 0; k < size; ++k) order.push_back(members[permutation.indices()[k]]);
    for (int v : members) local_of_[v] = -1;
  }

  const SparseMatrix& pattern_;
  const std::vector<Eigen::Vector3d>& positions_;
  std::vector<int> part_;
  std::vector<int> local_of_;
  int next_tag_ = 0;
};

}  // namespace

BisectionOrder bisection_order(const SparseMatrix& pattern,
                               const std::vector<Eigen::Vector3d>& positions) {
  const int n = static_cast<int>(pattern.rows());
  std::vector<int> all(n), elimination;
  for (int v = 0; v < n; ++v) all[v] = v;
  elimination.reserve(n);
  const auto [first, second, separator] =
      NestedDissection(pattern, positions).order(std::move(all), elimination);
  BisectionOrder order;
  order.new_index.assign(n, -1);
  for (int k = 0; k < n; ++k) order.new_index[elimination[k]] = k;
  order.first_end = first;
  order.second_end = first + second;
  return order;
}

BisectedCholesky::BisectedCholesky(const SparseMatrix& matrix, const BisectionOrder& order)
    : order_(order) {
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> permutation(
      static_cast<int>(matrix.rows()));
  for (int v = 0; v < matrix.rows(); ++v) permutation.indices()[v] = order_.new_index[v];
  SparseMatrix reordered;
  reordered = matrix.selfadjointView<Eigen::Lower>().twistedBy(permutation);
  ldlt_.compute(reordered);
  if (ldlt_.info() != Eigen::Success)
    throw std::invalid_argument("sparse Cholesky: matrix is not positive definite");
}

namespace {

// Back-substitutions for K right-hand sides at once, stored interleaved (y[i K + c] is
// unknown i of right-hand side c) so that one pass over the factor serves all of them;
// each right-hand side goes through exactly the operations of a single solve.
template <int K>
void substitute(const SparseMatrix& l, const Eigen::VectorXd& diagonal, int first_end,
                int second_end, std::vector<double>& y) {
  const int* start = l.outerIndexPtr();
  const int* row = l.innerIndexPtr();
  const double* value = l.valuePtr();
  const int n = static_cast<int>(l.rows());
  const int separator = n - second_end;

  // Forward: L z = y, column by column. A half's columns touch only its own rows and the
  // separator's, whose updates each half gathers apart; they are added afterwards.
  std::vector<double> first_update(static_cast<std::size_t>(separator) * K, 0.0);
  std::vector<double> second_update = first_update;
  const auto forward = [&](int begin, int end, std::vector<double>& separator_update) {
    for (int j = begin; j < end; ++j) {
      const double* yj = &y[static_cast<std::size_t>(j) * K];
      bool zero = true;
      for (int c = 0; c < K; ++c) zero = zero && yj[c] == 0;
      if (zero) continue;  // a delta right-hand side stays zero off its elimination path
      int p = start[j];
      for (; p < start[j + 1] && row[p] < second_end; ++p) {  // rows are sorted
        double* yi = &y[static_cast<std::size_t>(row[p]) * K];
        for (int c = 0; c < K; ++c) yi[c] -= value[p] * yj[c];
      }
      for (; p < start[j + 1]; ++p) {
        double* update = &separator_update[static_cast<std::size_t>(row[p] - second_end) * K];
        for (int c = 0; c < K; ++c) update[c] += value[p] * yj[c];
      }
    }
  };
  tbb::parallel_invoke([&] { forward(0, first_end, first_update); },
                       [&] { forward(first_end, second_end, second_update); });
  for (std::size_t k = 0; k < first_update.size(); ++k)
    y[static_cast<std::size_t>(second_end) * K + k] -= first_update[k] + second_update[k];
  for (int j = second_end; j < n; ++j)
    for (int p = start[j]; p < start[j + 1]; ++p)
      for (int c = 0; c < K; ++c)
        y[static_cast<std::size_t>(row[p]) * K + c] -=
            value[p] * y[static_cast<std::size_t>(j) * K + c];

  for (int i = 0; i < n; ++i)
    for (int c = 0; c < K; ++c) y[static_cast<std::size_t>(i) * K + c] /= diagonal[i];

  // Backward: L^T x = z, separator first, then both halves at once (each reads only its
  // own unknowns and the separator's).
  const auto backward = [&](int begin, int end) {
    for (int j = end - 1; j >= begin; --j) {
      double sum[K];
      for (int c = 0; c < K; ++c) sum[c] = y[static_cast<std::size_t>(j) * K + c];
      for (int p = start[j]; p < start[j + 1]; ++p) {
        const double* yi = &y[static_cast<std::size_t>(row[p]) * K];
        for (int c = 0; c < K; ++c) sum[c] -= value[p] * yi[c];
      }
      for (int c = 0; c < K; ++c) y[static_cast<std::size_t>(j) * K + c] = sum[c];
    }
  };
  backward(second_end, n);
  tbb::parallel_invoke([&] { backward(0, first_end); }, [&] { backward(first_end, second_end); });
}

// substitute<k> for a block of k in [1, max_block] right-hand sides.
template <int K = BisectedCholesky::max_block>
void substitute_block(int k, const SparseMatrix& l, const Eigen::VectorXd& diagonal, int first_end,
                      int second_end, std::vector<double>& y) {
  if constexpr (K > 1)
    if (k < K) return substitute_block<K - 1>(k, l, diagonal, first_end, second_end, y);
  substitute<K>(l, diagonal, first_end, second_end, y);
}

}  // namespace

void BisectedCholesky::solve(int k, std::vector<double>& y) const {
  substitute_block(k, ldlt_.matrixL().nestedExpression(), ldlt_.vectorD(), order_.first_end,
                   order_.second_end, y);
}

}  // namespace isopart
