#include "evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

#include "edge_distances.hpp"

namespace isopart {

std::vector<int> read_ground_truth(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read ground truth");
  std::vector<int> ground_truth;
  long long value = 0;
  while (in >> value) ground_truth.push_back(static_cast<int>(value));
  if (!in.eof()) throw std::runtime_error(path + ": ground truth must be one integer per line");
  if (ground_truth.empty()) throw std::runtime_error(path + ": empty ground truth");
  return ground_truth;
}

std::vector<double> ground_truth_errors(const std::vector<std::pair<int, int>>& file_pairs,
                                        const std::vector<int>& ground_truth, const Mesh& target,
                                        const GeodesicSolver& target_solver,
                                        double target_max_geodesic) {
  const std::vector<int> internal = internal_vertex_of_file_vertex(target);
  auto internal_of = [&](int file_vertex) {
    return file_vertex >= 0 && file_vertex < static_cast<int>(internal.size())
               ? internal[file_vertex]
               : -1;
  };
  std::map<int, std::vector<double>> field_of_match;  // one solve per distinct match
  std::vector<double> errors;
  for (const auto& [source_vertex, target_vertex] : file_pairs) {
    if (source_vertex < 0 || source_vertex >= static_cast<int>(ground_truth.size())) continue;
    const int truth = internal_of(ground_truth[source_vertex]);
    const int matched = internal_of(target_vertex);
    if (truth < 0 || matched < 0) continue;
    auto it = field_of_match.find(matched);
    if (it == field_of_match.end())
      it = field_of_match.emplace(matched, target_solver.distances_from(matched)).first;
    errors.push_back(it->second[truth] / target_max_geodesic);
  }
  return errors;
}

double ground_truth_distortion(const std::vector<std::pair<int, int>>& file_pairs,
                               const std::vector<int>& ground_truth, const Mesh& target,
                               const GeodesicSolver& target_solver, double target_max_geodesic) {
  const std::vector<double> errors =
      ground_truth_errors(file_pairs, ground_truth, target, target_solver, target_max_geodesic);
  if (errors.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (const double e : errors) sum += e;
  return sum / static_cast<double>(errors.size());  // eq. 8
}

VertexMapErrors vertex_map_errors(const std::vector<int>& file_map,
                                  const std::vector<int>& ground_truth, const Mesh& target) {
  const std::vector<int> internal = internal_vertex_of_file_vertex(target);
  auto internal_of = [&](int file_vertex) {
    return file_vertex >= 0 && file_vertex < static_cast<int>(internal.size())
               ? internal[file_vertex]
               : -1;
  };
  VertexMapErrors out;
  // The true images asked of each distinct image, one search each.
  std::map<int, std::vector<std::pair<int, int>>> truths_of_image;  // image -> (truth, slot)
  const int count = static_cast<int>(std::min(file_map.size(), ground_truth.size()));
  for (int f = 0; f < count; ++f) {
    const int truth = internal_of(ground_truth[f]);
    if (truth < 0) continue;
    ++out.with_truth;
    const int image = internal_of(file_map[f]);
    if (image < 0) continue;
    truths_of_image[image].emplace_back(truth, out.mapped++);
  }
  out.errors.assign(out.mapped, 0);
  const WeightedEdgeGraph graph = weighted_edge_graph(target);
  const double unit = std::sqrt(surface_area(target));
  for (const auto& [image, truths] : truths_of_image) {
    std::vector<int> targets;
    for (const auto& [truth, slot] : truths) targets.push_back(truth);
    const std::vector<double> d = edge_distances_to(graph, image, targets);
    for (std::size_t i = 0; i < truths.size(); ++i) out.errors[truths[i].second] = d[i] / unit;
  }
  return out;
}

std::vector<double> fraction_within(const VertexMapErrors& errors,
                                    const std::vector<double>& thresholds) {
  std::vector<double> fractions;
  for (const double threshold : thresholds) {
    const auto within = std::count_if(errors.errors.begin(), errors.errors.end(),
                                      [&](double e) { return e <= threshold; });
    fractions.push_back(errors.with_truth > 0 ? static_cast<double>(within) / errors.with_truth
                                              : 0.0);
  }
  return fractions;
}

VertexMapScore vertex_map_score(const VertexMapErrors& errors) {
  VertexMapScore score;
  score.with_truth = errors.with_truth;
  double sum = 0;
  for (const double e : errors.errors) sum += e;
  score.mean_error_x100 = errors.errors.empty()
                              ? std::numeric_limits<double>::quiet_NaN()
                              : 100 * sum / static_cast<double>(errors.errors.size());
  const std::vector<double> within = fraction_within(errors, {0.05, 0.1, 0.25});
  score.within_005 = within[0], score.within_01 = within[1], score.within_025 = within[2];
  score.mapped_fraction =
      errors.with_truth > 0 ? static_cast<double>(errors.mapped) / errors.with_truth : 0.0;
  return score;
}

}  // namespace isopart
