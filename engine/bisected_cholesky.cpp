#include "bisected_cholesky.hpp"

#include <metis.h>
#include <tbb/parallel_invoke.h>

#include <Eigen/OrderingMethods>
#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <numeric>
#include <optional>
#include <stdexcept>

namespace isopart {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// Debian's METIS 5.1 draws its random numbers from the C library's rand() (reseeded at
// the start of every call) and traps SIGABRT and SIGTERM for the whole process while a
// call runs: calls from two threads at once would interleave their draws (another valid
// order each time) and each other's signal handlers. One call at a time keeps the order a
// function of the pattern alone.
std::mutex metis_mutex;

// Parts of at most this many unknowns are ordered by minimum degree alone.
constexpr int leaf_size = 256;

// A half is ordered by minimum degree unless its factor then has more than this times
// log2(n) nonzeros per unknown, n the half's size; then by METIS's nested dissection, which
// gives about 2.0 log2(n) on closed meshes of 2-100K vertices (2.4 on a sphere) but takes
// about five times as long. Minimum degree gives 2.0-2.3 on bodies, limbs and plane cuts,
// 0.7-1.1 on range scans (less than nested dissection) and 2.9-3.1 on a sphere's halves
// (studies/ordering_comparison).
constexpr double most_fill_per_log_size = 2.5;

// Orderings of parts of the unknowns, each part given as the list of its unknowns.
class PartOrdering {
 public:
  explicit PartOrdering(const SparseMatrix& pattern)
      : pattern_(pattern), local_of_(pattern.rows(), -1) {}

  // Appends `members` to `order` by approximate minimum degree (less fill than minimum
  // degree alone on large meshes).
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

  // Appends `members` to `order` by METIS's nested dissection (minimum degree for a small
  // part); false, with nothing appended, when METIS reports an error. Holds metis_mutex while
  // METIS runs.
  bool append_nested_dissection(const std::vector<int>& members, std::vector<int>& order) {
    if (static_cast<int>(members.size()) <= leaf_size) {
      append_minimum_degree(members, order);
      return true;
    }
    Graph graph = graph_of(members);
    idx_t options[METIS_NOPTIONS];
    metis_options(options);
    std::vector<idx_t> position_of(members.size()), member_at(members.size());
    {
      const std::lock_guard lock(metis_mutex);
      if (METIS_NodeND(&graph.vertices, graph.offsets.data(), graph.neighbours.data(), nullptr,
                       options, member_at.data(), position_of.data()) != METIS_OK)
        return false;
    }
    // member_at[k] = the local unknown eliminated k-th.
    for (const idx_t local : member_at) order.push_back(members[local]);
    return true;
  }

  // Nonzeros below the diagonal of the factor of the part's pattern with its unknowns
  // eliminated in the order given: each row's count by a walk up the elimination tree from
  // the row's entries (Liu 1986; what a symbolic factorisation counts).
  long long factor_nonzeros(const std::vector<int>& order) {
    const int size = static_cast<int>(order.size());
    for (int k = 0; k < size; ++k) local_of_[order[k]] = k;
    std::vector<int> parent(size, -1), mark(size, -1);
    long long count = 0;
    for (int k = 0; k < size; ++k) {
      mark[k] = k;
      for (SparseMatrix::InnerIterator it(pattern_, order[k]); it; ++it) {
        int i = local_of_[it.row()];
        if (i < 0 || i >= k || order[i] != it.row()) continue;
        for (; mark[i] != k; i = parent[i]) {
          if (parent[i] == -1) parent[i] = k;
          ++count;
          mark[i] = k;
        }
      }
    }
    for (int v : order) local_of_[v] = -1;
    return count;
  }

  // METIS's vertex separator of all unknowns: part[v] is 0 or 1 for the two halves, 2 for
  // the separator; nothing when METIS reports an error. Holds metis_mutex while METIS runs.
  std::optional<std::vector<idx_t>> vertex_separator() {
    std::vector<int> all(pattern_.rows());
    std::iota(all.begin(), all.end(), 0);
    Graph graph = graph_of(all);
    idx_t options[METIS_NOPTIONS];
    metis_options(options);
    idx_t separator_size = 0;
    std::vector<idx_t> part(all.size());
    const std::lock_guard lock(metis_mutex);
    if (METIS_ComputeVertexSeparator(&graph.vertices, graph.offsets.data(), graph.neighbours.data(),
                                     nullptr, options, &separator_size, part.data()) != METIS_OK)
      return std::nullopt;
    return part;
  }

 private:
  // The part's pattern without its diagonal, in local numbering and compressed rows (the
  // neighbours of local unknown i are neighbours[offsets[i]] .. neighbours[offsets[i + 1] - 1]).
  struct Graph {
    idx_t vertices = 0;
    std::vector<idx_t> offsets, neighbours;
  };

  Graph graph_of(const std::vector<int>& members) {
    const int size = static_cast<int>(members.size());
    for (int local = 0; local < size; ++local) local_of_[members[local]] = local;
    Graph graph;
    graph.vertices = size;
    graph.offsets.reserve(size + 1);
    graph.offsets.push_back(0);
    for (int local = 0; local < size; ++local) {
      for (SparseMatrix::InnerIterator it(pattern_, members[local]); it; ++it) {
        const int other = local_of_[it.row()];
        if (other >= 0 && other < size && members[other] == it.row() && other != local)
          graph.neighbours.push_back(other);
      }
      graph.offsets.push_back(static_cast<idx_t>(graph.neighbours.size()));
    }
    for (int v : members) local_of_[v] = -1;
    return graph;
  }

  // METIS's defaults but for one refinement pass per level instead of 10, and no search
  // for unknowns with identical neighbourhoods (mesh graphs have hardly any): on 50K-vertex
  // meshes that ordered in 20-35% less time for 0.5-2% more nonzeros in the factor (measured
  // with METIS's nested dissection of the halves, before minimum degree replaced it).
  static void metis_options(idx_t* options) {
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_NUMBERING] = 0;
    options[METIS_OPTION_NITER] = 1;
    options[METIS_OPTION_COMPRESS] = 0;
  }

  const SparseMatrix& pattern_;
  std::vector<int> local_of_;
};

// Geometric nested dissection: `members` split at the median along their widest axis,
// the first half's vertices coupled to the second half moved to a separator; both halves
// ordered recursively, then the separator. Small parts by minimum degree.
class GeometricDissection {
 public:
  GeometricDissection(const SparseMatrix& pattern, const std::vector<Eigen::Vector3d>& positions)
      : pattern_(pattern), positions_(positions), parts_(pattern), part_(pattern.rows(), -1) {}

  // Appends `members` in elimination order to `order`; returns the sizes of the first half,
  // the second half and the separator of the top split (all in the first when not split).
  std::array<int, 3> order(std::vector<int> members, std::vector<int>& order) {
    if (static_cast<int>(members.size()) <= leaf_size) {
      parts_.append_minimum_degree(members, order);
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
    parts_.append_minimum_degree(halves[2], order);
    return {first, second, separator};
  }

 private:
  const SparseMatrix& pattern_;
  const std::vector<Eigen::Vector3d>& positions_;
  PartOrdering parts_;
  std::vector<int> part_;
  int next_tag_ = 0;
};

// The order that eliminates elimination[k] k-th, halves of the given sizes first.
BisectionOrder from_elimination(const std::vector<int>& elimination, int first, int second) {
  const int n = static_cast<int>(elimination.size());
  BisectionOrder order;
  order.new_index.assign(n, -1);
  for (int k = 0; k < n; ++k) order.new_index[elimination[k]] = k;
  order.first_end = first;
  order.second_end = first + second;
  return order;
}

// The METIS order (halves, then separator) as an elimination sequence with the sizes of
// the halves; nothing when METIS's separator fails or leaves the halves coupled. Each half
// is ordered by minimum degree, or by nested dissection where that fills too much
// (most_fill_per_log_size; a half whose nested dissection fails keeps its minimum-degree
// order); both halves at once.
std::optional<std::array<int, 2>> metis_elimination(const SparseMatrix& pattern,
                                                    std::vector<int>& elimination) {
  const std::optional<std::vector<idx_t>> part = PartOrdering(pattern).vertex_separator();
  if (!part) return std::nullopt;
  std::vector<int> halves[3];
  for (int v = 0; v < static_cast<int>(part->size()); ++v) {
    if ((*part)[v] < 0 || (*part)[v] > 2) return std::nullopt;
    halves[(*part)[v]].push_back(v);
  }
  for (int j : halves[1])
    for (SparseMatrix::InnerIterator it(pattern, j); it; ++it)
      if ((*part)[it.row()] == 0) return std::nullopt;
  std::vector<int> ordered[3];
  const auto order_half = [&](int h) {
    PartOrdering part_ordering(pattern);
    part_ordering.append_minimum_degree(halves[h], ordered[h]);
    const double n = static_cast<double>(halves[h].size());
    if (n <= leaf_size ||
        part_ordering.factor_nonzeros(ordered[h]) <= most_fill_per_log_size * n * std::log2(n))
      return;
    std::vector<int> nested;
    if (part_ordering.append_nested_dissection(halves[h], nested)) ordered[h] = std::move(nested);
  };
  tbb::parallel_invoke([&] { order_half(0); }, [&] { order_half(1); });
  PartOrdering(pattern).append_minimum_degree(halves[2], ordered[2]);
  for (const std::vector<int>& members : ordered)
    elimination.insert(elimination.end(), members.begin(), members.end());
  return std::array<int, 2>{static_cast<int>(halves[0].size()), static_cast<int>(halves[1].size())};
}

}  // namespace

BisectionOrder bisection_order(const SparseMatrix& pattern,
                               const std::vector<Eigen::Vector3d>& positions) {
  if (pattern.rows() > leaf_size) {
    std::vector<int> elimination;
    elimination.reserve(pattern.rows());
    if (const auto halves = metis_elimination(pattern, elimination))
      return from_elimination(elimination, (*halves)[0], (*halves)[1]);
  }
  return geometric_bisection_order(pattern, positions);
}

BisectionOrder geometric_bisection_order(const SparseMatrix& pattern,
                                         const std::vector<Eigen::Vector3d>& positions) {
  const int n = static_cast<int>(pattern.rows());
  std::vector<int> all(n), elimination;
  std::iota(all.begin(), all.end(), 0);
  elimination.reserve(n);
  const auto [first, second, separator] =
      GeometricDissection(pattern, positions).order(std::move(all), elimination);
  return from_elimination(elimination, first, second);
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
