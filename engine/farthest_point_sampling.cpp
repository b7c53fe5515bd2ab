#include "farthest_point_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace isopart {

int SampleSequence::prefix_with_radius(double r, int min_count) const {
  int count = 0;
  while (count < size() && insertion_radii[count] >= r) ++count;
  return std::min(size(), std::max(count, min_count));
}

namespace {

int index_of_max(const std::vector<double>& values) {
  return static_cast<int>(std::max_element(values.begin(), values.end()) - values.begin());
}

// Lowers `nearest` to the new field; returns the field's maximum.
double absorb_field(const std::vector<double>& field, std::vector<double>& nearest) {
  double largest = 0;
  for (std::size_t v = 0; v < field.size(); ++v) {
    nearest[v] = std::min(nearest[v], field[v]);
    largest = std::max(largest, field[v]);
  }
  return largest;
}

// Distance fields for a farthest-point traversal, computed a few at a time. Asked for the
// field of the next sample, it also computes the fields of the samples most likely to
// follow it, in one batch (the heat method shares its passes over the factorisations):
// the highest local maxima of the distance to the samples so far whose straight-line
// distance to the next sample and to each other exceeds their own value, so that the next
// sample's field leaves them as they are. A higher maximum passed over for being too near
// may keep part of its value and be taken first: the guesses stop at the first maximum
// not above what the passed-over ones may keep (estimated as their value, capped at
// `reach` times their straight-line distance to the batch). A guess the traversal takes
// saves a solve; a wrong one costs part of a shared pass. Fields taken while `keep` is
// set (the integral-geodesic bases) are kept to be taken again: the farthest-point
// samples of a shape are mostly the same extremities. Every field is the solver's exact
// field, so the samples are those of one solve at a time.
class SpeculativeFields {
 public:
  SpeculativeFields(const Mesh& mesh, const GeodesicSolver& solver)
      : mesh_(mesh),
        solver_(solver),
        batch_size_(solver.shared_batch_size()),
        graph_(batch_size_ > 1 ? edge_graph(mesh) : EdgeGraph{}) {}

  // The field of `source`, chosen as the farthest point from the samples so far
  // (`nearest` = distance to them, infinite before the first); `last` when no sample
  // follows.
  std::vector<double> take(int source, const std::vector<double>& nearest, bool last = false) {
    std::vector<double> field = find(source);
    if (field.empty()) {
      std::vector<int> batch{source};
      if (!last && batch_size_ > 1 && std::isfinite(nearest[source]))
        add_guesses(source, nearest, batch);
      std::vector<std::vector<double>> fields = solver_.distances_from_each(batch);
      cache_.clear();  // older guesses were passed over: drop them
      for (std::size_t g = 1; g < batch.size(); ++g)
        cache_.emplace_back(batch[g], std::move(fields[g]));
      field = std::move(fields[0]);
    }
    // Up to 2^25 kept distances (256 MiB).
    if (keep && (kept_.size() + 1) * field.size() <= (std::size_t{1} << 25))
      kept_.emplace_back(source, field);
    return field;
  }

  bool keep = false;

 private:
  void add_guesses(int source, const std::vector<double>& nearest, std::vector<int>& batch) const {
    std::vector<std::pair<double, int>> maxima;
    const std::vector<int>& offsets = graph_.offsets;
    const std::vector<int>& neighbours = graph_.neighbours;
    for (int v = 0; v < mesh_.vertex_count(); ++v) {
      if (v == source || !(nearest[v] > 0)) continue;
      bool peak = true;
      for (int e = offsets[v]; peak && e < offsets[v + 1]; ++e)
        peak = nearest[neighbours[e]] < nearest[v] ||
               (nearest[neighbours[e]] == nearest[v] && neighbours[e] > v);
      if (peak) maxima.emplace_back(nearest[v], v);
    }
    std::sort(maxima.begin(), maxima.end(), std::greater<>());
    double kept_by_passed_over = 0;
    for (const auto& [value, v] : maxima) {
      if (static_cast<int>(batch.size()) == batch_size_ || value <= kept_by_passed_over) break;
      if (known(v)) continue;  // its field is at hand already
      double chord = std::numeric_limits<double>::infinity();
      for (int b : batch) chord = std::min(chord, (mesh_.positions[v] - mesh_.positions[b]).norm());
      if (chord > value)
        batch.push_back(v);
      else
        kept_by_passed_over = std::max(kept_by_passed_over, std::min(value, reach * chord));
    }
  }

  // Geodesic over straight-line distance that a passed-over maximum is assumed not to
  // exceed (a guess only: it trades wrong guesses against fuller batches; 1.5 measured
  // fewest fields per shape with few passes).
  static constexpr double reach = 1.5;

  // The field of `source` if computed already (taken out of the guesses), else empty.
  std::vector<double> find(int source) {
    for (auto it = kept_.begin(); it != kept_.end(); ++it)
      if (it->first == source) {
        std::vector<double> field = std::move(it->second);
        kept_.erase(it);
        return field;
      }
    for (auto it = cache_.begin(); it != cache_.end(); ++it)
      if (it->first == source) {
        std::vector<double> field = std::move(it->second);
        cache_.erase(it);
        return field;
      }
    return {};
  }

  bool known(int vertex) const {
    const auto at = [vertex](const auto& entry) { return entry.first == vertex; };
    return std::any_of(kept_.begin(), kept_.end(), at) ||
           std::any_of(cache_.begin(), cache_.end(), at);
  }

  const Mesh& mesh_;
  const GeodesicSolver& solver_;
  int batch_size_;   // fields per call, the next sample's included
  EdgeGraph graph_;  // to find local maxima
  std::vector<std::pair<int, std::vector<double>>> cache_;  // guesses of the last batch
  std::vector<std::pair<int, std::vector<double>>> kept_;   // taken while `keep`
};

// integral_geodesic_maximum with the fields taken from `fields`.
int integral_geodesic_maximum(const Mesh& mesh, SpeculativeFields& fields, int base_vertices) {
  const int n = mesh.vertex_count();
  std::vector<double> integral(n, 0.0), nearest(n, std::numeric_limits<double>::infinity());
  // Evenly spread bases: farthest-point sampling from the vertex farthest from the
  // centroid, a start that does not depend on the vertex order or the scale.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : mesh.positions) centroid += p / n;
  int base = 0;
  for (int v = 1; v < n; ++v)
    if ((mesh.positions[v] - centroid).squaredNorm() >
        (mesh.positions[base] - centroid).squaredNorm())
      base = v;
  const int count = std::min(base_vertices, n);
  for (int k = 0; k < count; ++k) {
    const std::vector<double> field = fields.take(base, nearest, k + 1 == count);
    for (int v = 0; v < n; ++v) integral[v] += field[v];
    if (k + 1 == count) break;  // the last base's nearest point is not needed
    absorb_field(field, nearest);
    base = index_of_max(nearest);
  }
  return index_of_max(integral);
}

}  // namespace

int integral_geodesic_maximum(const Mesh& mesh, const GeodesicSolver& solver, int base_vertices) {
  SpeculativeFields fields(mesh, solver);
  return integral_geodesic_maximum(mesh, fields, base_vertices);
}

SampleSequence farthest_point_sequence(const Mesh& mesh, const GeodesicSolver& solver,
                                       const SamplingParams& params) {
  if (mesh.vertex_count() == 0) throw std::invalid_argument("sampling: empty mesh");
  const int n = mesh.vertex_count();
  const int cap = std::min(params.max_samples, n);
  SampleSequence sequence;
  std::vector<std::vector<double>> columns;  // columns[j][i] = g(sample i, sample j), i < j
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());

  SpeculativeFields fields(mesh, solver);
  fields.keep = true;
  int next = integral_geodesic_maximum(mesh, fields, params.base_vertices);
  fields.keep = false;
  double radius = 0;
  while (true) {
    const std::vector<double> field = fields.take(next, nearest);
    std::vector<double> to_earlier(sequence.vertices.size());
    for (std::size_t i = 0; i < sequence.vertices.size(); ++i)
      to_earlier[i] = field[sequence.vertices[i]];
    const double eccentricity = absorb_field(field, nearest);
    sequence.max_geodesic = std::max(sequence.max_geodesic, eccentricity);
    sequence.vertices.push_back(next);
    sequence.insertion_radii.push_back(sequence.vertices.size() == 1 ? eccentricity : radius);
    columns.push_back(std::move(to_earlier));

    next = index_of_max(nearest);
    radius = nearest[next];
    const bool enough = sequence.size() >= params.min_samples && radius < params.stop_radius;
    if (sequence.size() >= cap || radius <= 0 || enough) break;
  }

  const int u = sequence.size();
  sequence.geodesics = Eigen::MatrixXd::Zero(u, u);
  for (int j = 0; j < u; ++j)
    for (int i = 0; i < j; ++i) sequence.geodesics(i, j) = sequence.geodesics(j, i) = columns[j][i];
  return sequence;
}

}  // namespace isopart
