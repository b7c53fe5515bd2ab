#include "evaluation.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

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

}  // namespace isopart
