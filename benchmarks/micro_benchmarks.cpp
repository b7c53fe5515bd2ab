// micro_benchmarks: measurements (not tests) of the engine's hot paths, each printed next
// to a reference computed in the same run.
//
//   search      k_best_maps_branch_and_bound against k_best_maps_brute_force, M=5 source
//               samples into N=10, 12, 16 target samples, K=5, on the farthest-point
//               geodesics of synthetic creatures (~2000 vertices; source = a shape's
//               matrix scaled by 0.37): ms per problem, maps scored, speed-up, and whether
//               the K best maps (distortions and target indices) are identical.
//   assignment  min_cost_assignment (Hungarian) against every injective map at n = 6..8:
//               same optimal cost and assignment; then time per solve at the dense-stage
//               sizes 50x50 .. 400x400 (uniform random costs, fixed seed) against n^2 m;
//               then against the Hungarian method it replaced (reference_hungarian) at
//               40x40 .. 150x150 (75x60 typical), uniform and anchor-shaped (eq. 5-like) costs:
//               speed-up.
//   geodesics   GeodesicBackend::dijkstra and ::heat on unit icospheres (2.5K, 10K, 40K
//               vertices): setup and per-source time, relative error against the
//               great-circle distance (vertices farther than 0.1), heat/Dijkstra ratios.
//   features    describe_shape (default DescriptorParams) time against vertex count, on
//               icospheres and on a subdivided creature, next to the paper's 3.6 s for
//               12.5K and 30 s for 50K vertices (2.53 GHz PC, 2012).
//   vertexmap   vertex_map (trilateration as computed, its exhaustive reference, and the
//               nearest matched sample) of a synthetic human of 50K vertices (12K with
//               --quick) matched into a copy of itself scaled by 0.37: seconds (median), CPU
//               seconds, matched pairs, the working memory its buffers take, from their
//               sizes (one float per target vertex and matched sample, each source vertex's
//               nearest samples, the edge graphs), against the 0.3 s and 100 MB, and
//               the share of source vertices given the reference's image.
//
// Every timing is the median of several repeats (steady_clock); calls shorter than 5 ms
// are run in batches and the batch time divided. Single-threaded, except the heat solves of
// the geodesics and feature-selection sections, which use the cores TBB offers.
//
// Usage: scripts/microbench [--quick] [--json FILE] [--only SECTION[,SECTION...]]...
//   --quick  3 repeats instead of 7, fewer shapes, no 40K-vertex meshes (well under 30 s)
//   --json   also write every figure to FILE
//   --only   search | assignment | geodesics | features | vertexmap (repeatable or a comma
//            list)
#include <fmt/core.h>
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "allocator_policy.hpp"
#include "assignment.hpp"
#include "class_model.hpp"
#include "combinatorial_search.hpp"
#include "creature_catalog.hpp"
#include "geodesics.hpp"
#include "match.hpp"
#include "primitive_meshes.hpp"
#include "shape_descriptor.hpp"
#include "stopwatch.hpp"
#include "summary_statistics.hpp"
#include "vertex_map.hpp"

namespace {

using namespace isopart;
using Clock = std::chrono::steady_clock;
using Json = nlohmann::json;

struct RunSettings {
  bool quick = false;
  int repeats = 7;             // timings per measurement
  int large_mesh_repeats = 3;  // for meshes above 20K vertices
};

// ---------------------------------------------------------------------------------------
// Timing and printing helpers

// Of timings, all measured: empty sets do not occur.
double median(const std::vector<double>& values) {
  return bench::median_of(values);
}
double mean(const std::vector<double>& values) {
  return bench::mean_of(values);
}

// Median seconds per call of `work` over `repeats` timings. A first call calibrates: when
// it takes at least `minimum_batch_seconds` it counts as the first timing; otherwise it is
// a warm-up and every timing runs a batch of calls lasting about that long.
double median_seconds(int repeats, const std::function<void()>& work,
                      double minimum_batch_seconds = 5e-3) {
  auto start = Clock::now();
  work();
  const double first = seconds_since(start);
  std::vector<double> timings;
  int batch = 1;
  if (first >= minimum_batch_seconds)
    timings.push_back(first);
  else
    batch = static_cast<int>(std::ceil(minimum_batch_seconds / std::max(first, 1e-9)));
  while (static_cast<int>(timings.size()) < repeats) {
    start = Clock::now();
    for (int call = 0; call < batch; ++call) work();
    timings.push_back(seconds_since(start) / batch);
  }
  return median(timings);
}

void print_section_header(const std::string& title, const std::string& comparison) {
  fmt::print("\n== {}: {}\n", title, comparison);
}

// ---------------------------------------------------------------------------------------
// a. Combinatorial search

struct BenchmarkShape {
  std::string name;
  std::string class_name;
  std::string family;
  ShapeDescriptor descriptor;
};

constexpr int creature_vertices = 2000;

synth::ClassModel creature_model(const std::string& class_name) {
  synth::SymmetricMeshingParams params;
  params.target_vertices = creature_vertices;
  return synth::build_class_model(synth::creature_class(class_name), params);
}

// Rest poses of a few creature classes plus one other pose of the human, described with
// the default parameters (heat geodesics, farthest-point samples).
std::vector<BenchmarkShape> search_shapes(const RunSettings& settings) {
  const std::vector<std::string> classes =
      settings.quick ? std::vector<std::string>{"human", "cat"}
                     : std::vector<std::string>{"human", "gorilla", "cat", "wolf", "centaur"};
  std::vector<BenchmarkShape> shapes;
  for (const std::string& class_name : classes) {
    const synth::ClassModel model = creature_model(class_name);
    const std::string& family = model.creature.family;
    shapes.push_back({class_name + " rest", class_name, family, describe_shape(model.rest, {})});
    if (class_name == "human") {
      const synth::PosedShape posed = synth::class_pose(model, /*seed=*/1, /*pose_index=*/1);
      shapes.push_back(
          {class_name + " pose 1", class_name, family, describe_shape(posed.mesh, {})});
    }
  }
  return shapes;
}

std::string pair_kind(const BenchmarkShape& source, const BenchmarkShape& target) {
  if (&source == &target) return "scaled copy";
  if (source.class_name == target.class_name) return "same class, other pose";
  if (source.family == target.family) return "same family, other class";
  return "other family";
}

constexpr double source_scale = 0.37;

SearchProblem search_problem(const BenchmarkShape& source, const BenchmarkShape& target,
                             int source_samples, int target_samples, int k) {
  SearchProblem problem;
  problem.source_geodesics = source_scale * source.descriptor.samples.geodesics.topLeftCorner(
                                                source_samples, source_samples);
  problem.target_geodesics =
      target.descriptor.samples.geodesics.topLeftCorner(target_samples, target_samples);
  problem.k = k;
  return problem;
}

long long injective_map_count(int source_samples, int target_samples) {
  long long count = 1;
  for (int i = 0; i < source_samples; ++i) count *= target_samples - i;
  return count;
}

// Empty when both lists hold the same maps with the same distortions in the same order;
// otherwise a description of the first difference.
std::string difference_between(const std::vector<SparseMap>& reference,
                               const std::vector<SparseMap>& candidate) {
  if (reference.size() != candidate.size())
    return fmt::format("{} maps vs {}", reference.size(), candidate.size());
  for (std::size_t rank = 0; rank < reference.size(); ++rank) {
    const SparseMap& a = reference[rank];
    const SparseMap& b = candidate[rank];
    if (a.target_of != b.target_of || a.distortion != b.distortion)
      return fmt::format("rank {}: distortion {:.17g} vs {:.17g}, maps {} vs {}", rank,
                         a.distortion, b.distortion, fmt::join(a.target_of, " "),
                         fmt::join(b.target_of, " "));
  }
  return {};
}

struct SearchMeasurement {
  std::string source, target, kind;
  int target_samples = 0;
  double brute_seconds = 0, bound_seconds = 0;
  long long brute_maps_scored = 0, bound_maps_scored = 0, bound_nodes_visited = 0;
  double best_distortion = 0, kth_distortion = 0;
  std::string difference;  // empty: identical K best
};

SearchMeasurement measure_search(const BenchmarkShape& source, const BenchmarkShape& target,
                                 int source_samples, int target_samples, int k, int repeats) {
  const SearchProblem problem = search_problem(source, target, source_samples, target_samples, k);
  SearchMeasurement result;
  result.source = source.name;
  result.target = target.name;
  result.kind = pair_kind(source, target);
  result.target_samples = target_samples;
  SearchStats brute_stats, bound_stats;  // counted on one call each
  const std::vector<SparseMap> brute = k_best_maps_brute_force(problem, &brute_stats);
  const std::vector<SparseMap> bound = k_best_maps_branch_and_bound(problem, &bound_stats);
  result.brute_maps_scored = brute_stats.complete_maps_scored;
  result.bound_maps_scored = bound_stats.complete_maps_scored;
  result.bound_nodes_visited = bound_stats.partial_maps_visited;
  result.difference = difference_between(brute, bound);
  if (!brute.empty()) {
    result.best_distortion = brute.front().distortion;
    result.kth_distortion = brute.back().distortion;
  }
  std::vector<SparseMap> sink;
  result.brute_seconds = median_seconds(repeats, [&] { sink = k_best_maps_brute_force(problem); });
  result.bound_seconds =
      median_seconds(repeats, [&] { sink = k_best_maps_branch_and_bound(problem); });
  return result;
}

Json to_json(const SearchMeasurement& m) {
  return {{"source", m.source},
          {"target", m.target},
          {"kind", m.kind},
          {"target_samples", m.target_samples},
          {"brute_force_ms", 1e3 * m.brute_seconds},
          {"branch_and_bound_ms", 1e3 * m.bound_seconds},
          {"speed_up", m.brute_seconds / m.bound_seconds},
          {"brute_force_maps_scored", m.brute_maps_scored},
          {"branch_and_bound_maps_scored", m.bound_maps_scored},
          {"branch_and_bound_nodes_visited", m.bound_nodes_visited},
          {"best_distortion", m.best_distortion},
          {"kth_distortion", m.kth_distortion},
          {"identical", m.difference.empty()},
          {"difference", m.difference}};
}

void print_search_group(int target_samples, const std::string& kind,
                        const std::vector<SearchMeasurement>& group, long long maps_per_problem) {
  std::vector<double> brute, bound, leaves, nodes, best;
  int identical = 0;
  for (const SearchMeasurement& m : group) {
    brute.push_back(m.brute_seconds);
    bound.push_back(m.bound_seconds);
    leaves.push_back(static_cast<double>(m.bound_maps_scored));
    nodes.push_back(static_cast<double>(m.bound_nodes_visited));
    best.push_back(m.best_distortion);
    identical += m.difference.empty();
  }
  fmt::print(
      "{:>3} {:<24} {:>8} {:>9} {:>10.3f} {:>9.4f} {:>8.0f}x {:>10.0f} {:>10.0f} {:>9.4f} "
      "{:>6}/{}\n",
      target_samples, kind, group.size(), maps_per_problem, 1e3 * mean(brute), 1e3 * mean(bound),
      mean(brute) / mean(bound), mean(leaves), mean(nodes), mean(best), identical, group.size());
}

Json run_search_section(const RunSettings& settings) {
  constexpr int source_samples = 5, k = 5;
  const std::vector<int> target_sizes = {10, 12, 16};
  print_section_header(
      "combinatorial search",
      fmt::format("k_best_maps_branch_and_bound vs k_best_maps_brute_force, M={} into N, K={}, "
                  "D_iso^(1)",
                  source_samples, k));
  const auto start = Clock::now();
  const std::vector<BenchmarkShape> shapes = search_shapes(settings);
  std::vector<std::string> descriptions;
  for (const BenchmarkShape& shape : shapes)
    descriptions.push_back(fmt::format("{} ({} vertices, {} samples)", shape.name,
                                       shape.descriptor.vertex_count,
                                       shape.descriptor.samples.size()));
  fmt::print("shapes (described in {:.1f} s): {}\n", seconds_since(start),
             fmt::join(descriptions, ", "));
  fmt::print(
      "every ordered pair (source, target); source geodesics = {} x the source's first {} "
      "samples, target = the target's first N; times = mean over the pairs of the median of "
      "{} runs\n",
      source_scale, source_samples, settings.repeats);
  fmt::print("{:>3} {:<24} {:>8} {:>9} {:>10} {:>9} {:>9} {:>10} {:>10} {:>9} {:>8}\n", "N",
             "pairs", "problems", "maps", "brute ms", "B&B ms", "speed-up", "B&B leaves",
             "B&B nodes", "best D", "same K");

  Json rows = Json::array();
  std::vector<std::string> differences;
  for (int target_samples : target_sizes) {
    std::map<std::string, std::vector<SearchMeasurement>> by_kind;
    std::vector<SearchMeasurement> all;
    for (const BenchmarkShape& source : shapes)
      for (const BenchmarkShape& target : shapes) {
        if (target.descriptor.samples.size() < target_samples ||
            source.descriptor.samples.size() < source_samples)
          continue;
        SearchMeasurement m =
            measure_search(source, target, source_samples, target_samples, k, settings.repeats);
        if (m.brute_maps_scored != injective_map_count(source_samples, target_samples))
          differences.push_back(fmt::format("N={} {} -> {}: brute force scored {} maps",
                                            target_samples, m.source, m.target,
                                            m.brute_maps_scored));
        if (!m.difference.empty())
          differences.push_back(
              fmt::format("N={} {} -> {}: {}", target_samples, m.source, m.target, m.difference));
        rows.push_back(to_json(m));
        by_kind[m.kind].push_back(m);
        all.push_back(std::move(m));
      }
    const long long maps = injective_map_count(source_samples, target_samples);
    for (const std::string kind :
         {"scaled copy", "same class, other pose", "same family, other class", "other family"})
      if (by_kind.count(kind)) print_search_group(target_samples, kind, by_kind[kind], maps);
    print_search_group(target_samples, "all", all, maps);
  }
  if (differences.empty()) fmt::print("brute force and branch and bound agree on every problem\n");
  for (const std::string& difference : differences) fmt::print("DISAGREEMENT {}\n", difference);
  fmt::print("section time {:.1f} s\n", seconds_since(start));
  return {{"problems", rows},
          {"source_samples", source_samples},
          {"k", k},
          {"source_scale", source_scale},
          {"creature_vertices", creature_vertices},
          {"disagreements", differences}};
}

// ---------------------------------------------------------------------------------------
// b. Assignment

Eigen::MatrixXd random_costs(int rows, int columns, std::mt19937_64& random, bool integer_costs) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::uniform_int_distribution<int> digit(0, 9);
  Eigen::MatrixXd cost(rows, columns);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < columns; ++j) cost(i, j) = integer_costs ? digit(random) : uniform(random);
  return cost;
}

// Every row of the smaller side matched to a distinct column, the other rows left out.
bool is_valid_assignment(const Eigen::MatrixXd& cost, const std::vector<int>& column_of_row) {
  if (static_cast<int>(column_of_row.size()) != cost.rows()) return false;
  std::vector<bool> used(cost.cols(), false);
  int matched = 0;
  for (int column : column_of_row) {
    if (column < 0) continue;
    if (column >= cost.cols() || used[column]) return false;
    used[column] = true;
    ++matched;
  }
  return matched == std::min(cost.rows(), cost.cols());
}

struct BruteForceAssignment {
  double cost = std::numeric_limits<double>::infinity();
  std::vector<int> column_of_row;
};

// Rows <= columns: every injective map of rows into columns.
void enumerate_assignments(const Eigen::MatrixXd& cost, std::vector<int>& column_of_row,
                           std::vector<bool>& used, double partial, BruteForceAssignment& best) {
  const int row = static_cast<int>(column_of_row.size());
  if (row == cost.rows()) {
    if (partial < best.cost) best = {partial, column_of_row};
    return;
  }
  for (int column = 0; column < cost.cols(); ++column) {
    if (used[column]) continue;
    used[column] = true;
    column_of_row.push_back(column);
    enumerate_assignments(cost, column_of_row, used, partial + cost(row, column), best);
    column_of_row.pop_back();
    used[column] = false;
  }
}

BruteForceAssignment brute_force_assignment(const Eigen::MatrixXd& cost) {
  const bool transposed = cost.rows() > cost.cols();
  const Eigen::MatrixXd wide = transposed ? Eigen::MatrixXd(cost.transpose()) : cost;
  BruteForceAssignment best;
  std::vector<int> column_of_row;
  std::vector<bool> used(wide.cols(), false);
  enumerate_assignments(wide, column_of_row, used, 0.0, best);
  if (!transposed) return best;
  std::vector<int> column_of_row_original(cost.rows(), -1);
  for (int j = 0; j < static_cast<int>(best.column_of_row.size()); ++j)
    column_of_row_original[best.column_of_row[j]] = j;
  best.column_of_row = std::move(column_of_row_original);
  return best;
}

// The Hungarian method of isopart before the Jonker-Volgenant start (potentials, one
// O(m) relaxation and one O(m) potential update per path step, rows <= columns after an
// optional transpose): the reference the engine's min_cost_assignment is timed against.
std::vector<int> reference_hungarian(const Eigen::MatrixXd& full_cost) {
  const bool transposed = full_cost.rows() > full_cost.cols();
  const Eigen::MatrixXd cost = transposed ? Eigen::MatrixXd(full_cost.transpose()) : full_cost;
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  constexpr double infinity = std::numeric_limits<double>::infinity();
  std::vector<double> by_row(static_cast<std::size_t>(n) * (m + 1));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) by_row[static_cast<std::size_t>(i) * (m + 1) + j + 1] = cost(i, j);
  std::vector<double> u(n + 1, 0), v(m + 1, 0), min_reduced(m + 1);
  std::vector<int> row_of_column(m + 1, 0), way(m + 1, 0);
  std::vector<char> visited(m + 1);
  for (int i = 1; i <= n; ++i) {
    row_of_column[0] = i;
    int j0 = 0;
    std::fill(min_reduced.begin(), min_reduced.end(), infinity);
    std::fill(visited.begin(), visited.end(), 0);
    do {
      visited[j0] = 1;
      const int i0 = row_of_column[j0];
      const double* row = &by_row[static_cast<std::size_t>(i0 - 1) * (m + 1)];
      const double u0 = u[i0];
      double delta = infinity;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (visited[j]) continue;
        const double reduced = row[j] - u0 - v[j];
        if (reduced < min_reduced[j]) min_reduced[j] = reduced, way[j] = j0;
        if (min_reduced[j] < delta) delta = min_reduced[j], j1 = j;
      }
      for (int j = 0; j <= m; ++j) {
        if (visited[j]) {
          u[row_of_column[j]] += delta;
          v[j] -= delta;
        } else {
          min_reduced[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of_column[j0] != 0);
    do {
      const int j1 = way[j0];
      row_of_column[j0] = row_of_column[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> column_of_row(full_cost.rows(), -1);
  for (int j = 1; j <= m; ++j) {
    if (row_of_column[j] == 0) continue;
    if (transposed)
      column_of_row[j - 1] = row_of_column[j] - 1;
    else
      column_of_row[row_of_column[j] - 1] = j - 1;
  }
  return column_of_row;
}

// Costs shaped like the dense stage's (eq. 5): c_ij = mean over anchor pairs (a, b) of
// |d(p_i, p_a) - d(q_j, q_b)|, p and q two independent samplings of one unit square, the
// anchors `anchors` random pairs of nearby points (most query candidates are wrong maps).
Eigen::MatrixXd anchor_costs(int rows, int columns, int anchors, std::mt19937_64& random) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto points = [&](int count) {
    Eigen::MatrixXd p(count, 2);
    for (int i = 0; i < count; ++i) p(i, 0) = uniform(random), p(i, 1) = uniform(random);
    return p;
  };
  const Eigen::MatrixXd p = points(rows), q = points(columns);
  Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(rows, columns);
  std::uniform_int_distribution<int> source_anchor(0, rows - 1), target_anchor(0, columns - 1);
  for (int k = 0; k < anchors; ++k) {
    const int a = source_anchor(random), b = target_anchor(random);
    for (int i = 0; i < rows; ++i) {
      const double source_distance = (p.row(i) - p.row(a)).norm();
      for (int j = 0; j < columns; ++j)
        cost(i, j) += std::abs(source_distance - (q.row(j) - q.row(b)).norm()) / anchors;
    }
  }
  return cost;
}

struct AssignmentCase {
  int rows, columns;
  bool integer_costs;
};

Json run_assignment_correctness(const RunSettings& settings, std::mt19937_64& random) {
  const int instances = settings.quick ? 5 : 10;
  const std::vector<AssignmentCase> cases = {
      {7, 7, false}, {8, 8, false}, {6, 8, false}, {8, 6, false}, {8, 8, true}};
  fmt::print("{:<9} {:<14} {:>9} {:>11} {:>13} {:>9} {:>10} {:>9} {:>12}\n", "size", "costs",
             "instances", "maps each", "brute ms", "Hung. us", "speed-up", "same cost",
             "same assign.");
  Json rows = Json::array();
  for (const AssignmentCase& c : cases) {
    std::vector<double> brute_times, hungarian_times;
    int same_cost = 0, same_assignment = 0, valid = 0;
    double worst_difference = 0;
    for (int instance = 0; instance < instances; ++instance) {
      const Eigen::MatrixXd cost = random_costs(c.rows, c.columns, random, c.integer_costs);
      const BruteForceAssignment brute = brute_force_assignment(cost);
      const std::vector<int> hungarian = min_cost_assignment(cost);
      const double difference = std::abs(assignment_cost(cost, hungarian) - brute.cost);
      worst_difference = std::max(worst_difference, difference);
      same_cost += difference <= 1e-12 * std::max(1.0, brute.cost);
      same_assignment += hungarian == brute.column_of_row;
      valid += is_valid_assignment(cost, hungarian);
      BruteForceAssignment brute_sink;
      std::vector<int> hungarian_sink;
      brute_times.push_back(
          median_seconds(settings.repeats, [&] { brute_sink = brute_force_assignment(cost); }));
      hungarian_times.push_back(
          median_seconds(settings.repeats, [&] { hungarian_sink = min_cost_assignment(cost); }));
    }
    const int small = std::min(c.rows, c.columns), large = std::max(c.rows, c.columns);
    const long long maps = injective_map_count(small, large);
    const std::string size = fmt::format("{}x{}", c.rows, c.columns);
    const std::string costs = c.integer_costs ? "integers 0..9" : "uniform [0,1)";
    fmt::print("{:<9} {:<14} {:>9} {:>11} {:>13.3f} {:>9.2f} {:>9.0f}x {:>6}/{:<2} {:>9}/{:<2}{}\n",
               size, costs, instances, maps, 1e3 * mean(brute_times), 1e6 * mean(hungarian_times),
               mean(brute_times) / mean(hungarian_times), same_cost, instances, same_assignment,
               instances, valid == instances ? "" : "  INVALID ASSIGNMENT");
    rows.push_back({{"rows", c.rows},
                    {"columns", c.columns},
                    {"costs", costs},
                    {"instances", instances},
                    {"maps_per_instance", maps},
                    {"brute_force_ms", 1e3 * mean(brute_times)},
                    {"hungarian_us", 1e6 * mean(hungarian_times)},
                    {"speed_up", mean(brute_times) / mean(hungarian_times)},
                    {"same_optimal_cost", same_cost},
                    {"same_assignment", same_assignment},
                    {"valid", valid},
                    {"largest_cost_difference", worst_difference}});
  }
  fmt::print("(same assignment can differ with integer costs: ties give several optima)\n");
  return rows;
}

constexpr std::uint64_t assignment_seed = 20120901;
constexpr int timing_instances = 3;

// Each size has its own fixed instances (seeded by size), so a quick and a full run time
// the same matrices.
Json run_assignment_timings(const RunSettings& settings) {
  const std::vector<std::pair<int, int>> sizes = {
      {50, 50}, {100, 100}, {100, 200}, {200, 100}, {400, 400}};
  fmt::print("{:<9} {:>12} {:>12} {:>12} {:>14} {:>13} {:>7}\n", "size", "ms / solve", "fastest ms",
             "slowest ms", "n^2 m", "ns per n^2 m", "valid");
  Json rows = Json::array();
  for (const auto& [rows_count, columns_count] : sizes) {
    std::mt19937_64 random(assignment_seed + 1000 * rows_count + columns_count);
    std::vector<double> instance_seconds;
    bool valid = true;
    for (int instance = 0; instance < timing_instances; ++instance) {
      const Eigen::MatrixXd cost = random_costs(rows_count, columns_count, random, false);
      valid = valid && is_valid_assignment(cost, min_cost_assignment(cost));
      std::vector<int> sink;
      instance_seconds.push_back(
          median_seconds(settings.repeats, [&] { sink = min_cost_assignment(cost); }));
    }
    const double seconds = mean(instance_seconds);
    const double small = std::min(rows_count, columns_count);
    const double large = std::max(rows_count, columns_count);
    const double units = small * small * large;
    fmt::print("{:<9} {:>12.3f} {:>12.3f} {:>12.3f} {:>14.0f} {:>13.3f} {:>7}\n",
               fmt::format("{}x{}", rows_count, columns_count), 1e3 * seconds,
               1e3 * *std::min_element(instance_seconds.begin(), instance_seconds.end()),
               1e3 * *std::max_element(instance_seconds.begin(), instance_seconds.end()), units,
               1e9 * seconds / units, valid ? "yes" : "NO");
    rows.push_back({{"rows", rows_count},
                    {"columns", columns_count},
                    {"instances", timing_instances},
                    {"ms_per_solve", 1e3 * seconds},
                    {"ms_per_solve_each_instance", instance_seconds},
                    {"ns_per_n2m", 1e9 * seconds / units},
                    {"valid", valid}});
  }
  return rows;
}

// The engine's solver against reference_hungarian on the same matrices, interleaved: the
// dense-stage sizes (a few tens to ~150 per side, both orientations), uniform and
// anchor-shaped costs.
Json run_assignment_against_reference(const RunSettings& settings) {
  // 75x60: a query's typical matrix (measured: 73 x 61 on average, at most 94 x 64).
  const std::vector<std::pair<int, int>> sizes = {{40, 40},   {75, 60},   {60, 75},  {80, 80},
                                                  {150, 150}, {120, 150}, {150, 120}};
  const int instances = settings.quick ? 3 : 5;
  fmt::print("{:<9} {:<9} {:>10} {:>10} {:>9} {:>10}\n", "size", "costs", "old us", "new us",
             "speed-up", "same cost");
  Json rows = Json::array();
  for (const bool anchored : {false, true})
    for (const auto& [rows_count, columns_count] : sizes) {
      std::mt19937_64 random(assignment_seed + 7 * rows_count + columns_count + anchored);
      std::vector<double> old_seconds, new_seconds;
      int same_cost = 0;
      for (int instance = 0; instance < instances; ++instance) {
        const Eigen::MatrixXd cost = anchored
                                         ? anchor_costs(rows_count, columns_count, 5, random)
                                         : random_costs(rows_count, columns_count, random, false);
        std::vector<int> old_sink, new_sink;
        for (int round = 0; round < 2; ++round) {  // interleaved
          old_seconds.push_back(
              median_seconds(settings.repeats, [&] { old_sink = reference_hungarian(cost); }));
          new_seconds.push_back(
              median_seconds(settings.repeats, [&] { new_sink = min_cost_assignment(cost); }));
        }
        const double old_total = assignment_cost(cost, old_sink);
        same_cost += is_valid_assignment(cost, new_sink) &&
                     std::abs(assignment_cost(cost, new_sink) - old_total) <=
                         1e-12 * std::max(1.0, std::abs(old_total));
      }
      const double old_us = 1e6 * mean(old_seconds), new_us = 1e6 * mean(new_seconds);
      const std::string costs = anchored ? "anchors" : "uniform";
      fmt::print("{:<9} {:<9} {:>10.1f} {:>10.1f} {:>8.2f}x {:>7}/{:<2}\n",
                 fmt::format("{}x{}", rows_count, columns_count), costs, old_us, new_us,
                 old_us / new_us, same_cost, instances);
      rows.push_back({{"rows", rows_count},
                      {"columns", columns_count},
                      {"costs", costs},
                      {"instances", instances},
                      {"reference_us", old_us},
                      {"engine_us", new_us},
                      {"speed_up", old_us / new_us},
                      {"same_optimal_cost", same_cost}});
    }
  return rows;
}

Json run_assignment_section(const RunSettings& settings) {
  print_section_header("assignment",
                       "min_cost_assignment (Hungarian) vs brute force over every injective "
                       "map; then time per solve against the O(n^2 m) bound");
  const auto start = Clock::now();
  std::mt19937_64 random(assignment_seed);
  Json correctness = run_assignment_correctness(settings, random);
  fmt::print(
      "dense-stage sizes: {} instances each (uniform [0,1) costs, fixed seeds), mean over "
      "them of the median of {} runs:\n",
      timing_instances, settings.repeats);
  Json timings = run_assignment_timings(settings);
  fmt::print(
      "against the Hungarian method before the Jonker-Volgenant start (mean over instances of "
      "the median of {} runs, interleaved):\n",
      settings.repeats);
  Json against_reference = run_assignment_against_reference(settings);
  fmt::print("section time {:.1f} s\n", seconds_since(start));
  return {{"against_brute_force", correctness},
          {"timings", timings},
          {"against_reference", against_reference}};
}

// ---------------------------------------------------------------------------------------
// c. Geodesics

struct GeodesicMeasurement {
  int vertices = 0;
  GeodesicBackend backend = GeodesicBackend::dijkstra;
  double setup_seconds = 0, first_source_seconds = 0, per_source_seconds = 0;
  double mean_relative_error = 0, max_relative_error = 0, mean_signed_error = 0;
};

// Vertices spread over the mesh by index (icosphere numbering is spatially spread).
std::vector<int> spread_sources(int vertex_count, int count) {
  std::vector<int> sources;
  for (int s = 0; s < count; ++s)
    sources.push_back(static_cast<int>((static_cast<long long>(s) * vertex_count) / count));
  return sources;
}

constexpr double error_minimum_distance = 0.1;

GeodesicMeasurement measure_geodesics(const Mesh& sphere, GeodesicBackend backend,
                                      const RunSettings& settings) {
  GeodesicMeasurement result;
  result.vertices = sphere.vertex_count();
  result.backend = backend;
  const int setup_repeats =
      sphere.vertex_count() > 20000 ? settings.large_mesh_repeats : settings.repeats;
  std::unique_ptr<GeodesicSolver> solver;
  result.setup_seconds = median_seconds(
      setup_repeats, [&] { solver = make_geodesic_solver(sphere, backend); }, 0);

  const std::vector<int> sources = spread_sources(sphere.vertex_count(), settings.quick ? 5 : 8);
  std::vector<double> solve_times;
  double error_sum = 0, signed_sum = 0;
  long long error_count = 0;
  solver = make_geodesic_solver(sphere, backend);  // a fresh one: its first solve is timed
  for (int source : sources) {
    const auto start = Clock::now();
    const std::vector<double> distance = solver->distances_from(source);
    solve_times.push_back(seconds_since(start));
    for (int v = 0; v < sphere.vertex_count(); ++v) {
      const double cosine =
          std::clamp(sphere.positions[source].dot(sphere.positions[v]), -1.0, 1.0);
      const double truth = std::acos(cosine);  // unit sphere: great-circle distance
      if (truth <= error_minimum_distance) continue;
      const double relative = (distance[v] - truth) / truth;
      error_sum += std::abs(relative);
      signed_sum += relative;
      result.max_relative_error = std::max(result.max_relative_error, std::abs(relative));
      ++error_count;
    }
  }
  result.first_source_seconds = solve_times.front();
  result.per_source_seconds =
      median(std::vector<double>(solve_times.begin() + 1, solve_times.end()));
  result.mean_relative_error = error_sum / static_cast<double>(error_count);
  result.mean_signed_error = signed_sum / static_cast<double>(error_count);
  return result;
}

Json to_json(const GeodesicMeasurement& m) {
  return {{"vertices", m.vertices},
          {"backend", to_string(m.backend)},
          {"setup_ms", 1e3 * m.setup_seconds},
          {"first_source_ms", 1e3 * m.first_source_seconds},
          {"per_source_ms", 1e3 * m.per_source_seconds},
          {"mean_relative_error", m.mean_relative_error},
          {"mean_signed_relative_error", m.mean_signed_error},
          {"max_relative_error", m.max_relative_error}};
}

void print_geodesic_row(const GeodesicMeasurement& m) {
  fmt::print("{:>8} {:<9} {:>10.2f} {:>11.3f} {:>12.3f} {:>11.4f} {:>12.4f} {:>10.4f}\n",
             m.vertices, to_string(m.backend), 1e3 * m.setup_seconds, 1e3 * m.first_source_seconds,
             1e3 * m.per_source_seconds, m.mean_relative_error, m.mean_signed_error,
             m.max_relative_error);
}

void print_geodesic_ratio(const GeodesicMeasurement& dijkstra, const GeodesicMeasurement& heat) {
  fmt::print("{:>8} {:<9} {:>9.1f}x {:>10.1f}x {:>11.1f}x {:>10.3f}x {:>12} {:>9.3f}x\n",
             heat.vertices, "heat/dij", heat.setup_seconds / dijkstra.setup_seconds,
             heat.first_source_seconds / dijkstra.first_source_seconds,
             heat.per_source_seconds / dijkstra.per_source_seconds,
             heat.mean_relative_error / dijkstra.mean_relative_error, "",
             heat.max_relative_error / dijkstra.max_relative_error);
}

Json run_geodesics_section(const RunSettings& settings) {
  print_section_header("geodesics",
                       "heat method vs Dijkstra on unit icospheres, both against the analytic "
                       "great-circle distance");
  const auto start = Clock::now();
  const std::vector<int> subdivisions =
      settings.quick ? std::vector<int>{4, 5} : std::vector<int>{4, 5, 6};
  fmt::print(
      "setup = make_geodesic_solver (median of {} runs, {} above 20K vertices); first / "
      "per-source = distances_from on a fresh solver, first call / median of the others "
      "({} sources); errors relative, over vertices farther than {} from the source\n",
      settings.repeats, settings.large_mesh_repeats, settings.quick ? 5 : 8,
      error_minimum_distance);
  fmt::print("{:>8} {:<9} {:>10} {:>11} {:>12} {:>11} {:>12} {:>10}\n", "vertices", "backend",
             "setup ms", "first ms", "per-src ms", "mean |err|", "mean signed", "max |err|");
  Json rows = Json::array();
  for (int s : subdivisions) {
    const Mesh sphere = icosphere(s);
    const GeodesicMeasurement dijkstra =
        measure_geodesics(sphere, GeodesicBackend::dijkstra, settings);
    const GeodesicMeasurement heat = measure_geodesics(sphere, GeodesicBackend::heat, settings);
    print_geodesic_row(dijkstra);
    print_geodesic_row(heat);
    print_geodesic_ratio(dijkstra, heat);
    rows.push_back(to_json(dijkstra));
    rows.push_back(to_json(heat));
  }
  fmt::print("section time {:.1f} s\n", seconds_since(start));
  return {{"measurements", rows}, {"error_minimum_distance", error_minimum_distance}};
}

// ---------------------------------------------------------------------------------------
// d. Feature selection

// The paper's timings (§6, 2.53 GHz PC): 3.6 s for 12.5K vertices, 30 s for 50K. Between
// and beyond them, the power law through both points.
constexpr double paper_small_vertices = 12500, paper_small_seconds = 3.6;
constexpr double paper_large_vertices = 50000, paper_large_seconds = 30;

double paper_seconds(double vertices) {
  const double exponent = std::log(paper_large_seconds / paper_small_seconds) /
                          std::log(paper_large_vertices / paper_small_vertices);
  return paper_small_seconds * std::pow(vertices / paper_small_vertices, exponent);
}

// The budget the decimation was measured at against the whole mesh (docs/ARCHITECTURE.md,
// design notes): about 4x faster, fewer right maps.
constexpr int explored_vertex_budget = 12000;

struct FeatureMeasurement {
  std::string mesh;
  int vertices = 0;
  int samples = 0;
  double seconds = 0;  // describe_shape as indexing runs it
  // Above explored_vertex_budget: described on a copy decimated to it, and |decimated -
  // default| / default of the geodesics between its samples (median, 95th percentile).
  double decimated_seconds = 0;
  double geodesic_deviation_median = 0, geodesic_deviation_p95 = 0;
};

FeatureMeasurement measure_features(const std::string& name, const Mesh& mesh, int repeats) {
  FeatureMeasurement result;
  result.mesh = name;
  result.vertices = mesh.vertex_count();
  ShapeDescriptor descriptor;
  result.seconds = median_seconds(
      repeats, [&] { descriptor = describe_shape(mesh, {}); }, 0);
  result.samples = descriptor.samples.size();
  if (mesh.vertex_count() <= explored_vertex_budget) return result;
  result.decimated_seconds = median_seconds(
      repeats, [&] { descriptor = describe_shape(mesh, {}, explored_vertex_budget); }, 0);
  // The decimated copy's geodesics among its samples against the mesh's own between the
  // same vertices (heat method on both), over pairs farther apart than the dense radius.
  const std::vector<std::vector<double>> whole =
      make_geodesic_solver(mesh, GeodesicBackend::heat)
          ->distances_from_each(descriptor.samples.vertices);
  std::vector<double> deviations;
  for (int i = 0; i < descriptor.samples.size(); ++i)
    for (int j = 0; j < i; ++j) {
      const double exact = whole[i][descriptor.samples.vertices[j]];
      if (exact > descriptor.dense_radius())
        deviations.push_back(std::abs(descriptor.samples.geodesics(i, j) - exact) / exact);
    }
  std::sort(deviations.begin(), deviations.end());
  result.geodesic_deviation_median = deviations[deviations.size() / 2];
  result.geodesic_deviation_p95 = deviations[deviations.size() * 95 / 100];
  return result;
}

void print_feature_row(const FeatureMeasurement& m, int base_vertices) {
  const double fields = base_vertices + m.samples;  // distance fields computed, roughly
  const double reference = paper_seconds(m.vertices);
  const std::string decimated =
      m.decimated_seconds > 0
          ? fmt::format("{:>9.3f} {:>6.1f}x {:>5.2f}% {:>5.2f}%", m.decimated_seconds,
                        m.seconds / m.decimated_seconds, 100 * m.geodesic_deviation_median,
                        100 * m.geodesic_deviation_p95)
          : fmt::format("{:>9} {:>7} {:>6} {:>6}", "-", "-", "-", "-");
  fmt::print("{:<18} {:>8} {:>8} {:>9.3f} {:>10.0f} {:>11.2f} {:>11.2f} {:>9.1f}x {}\n", m.mesh,
             m.vertices, m.samples, m.seconds, m.vertices / m.seconds, 1e3 * m.seconds / fields,
             reference, reference / m.seconds, decimated);
}

Json run_features_section(const RunSettings& settings) {
  print_section_header("feature selection",
                       "describe_shape (default DescriptorParams) vs the paper's 3.6 s at 12.5K "
                       "and 30 s at 50K vertices (2.53 GHz PC, 2012)");
  const auto start = Clock::now();
  const DescriptorParams defaults;
  std::vector<std::pair<std::string, Mesh>> meshes;
  for (int s : settings.quick ? std::vector<int>{4, 5} : std::vector<int>{4, 5, 6})
    meshes.emplace_back(fmt::format("icosphere s={}", s), icosphere(s));
  Mesh creature = creature_model("human").rest;
  const int creature_levels = settings.quick ? 2 : 3;
  for (int level = 0; level < creature_levels; ++level) {
    meshes.emplace_back(fmt::format("human subdiv {}", level), creature);
    if (level + 1 < creature_levels) creature = midpoint_subdivision(creature);
  }
  if (!settings.quick) {  // the 50K-vertex mesh, meshed at that size (not subdivided)
    synth::SymmetricMeshingParams fine;
    fine.target_vertices = 50000;
    meshes.emplace_back("human 50K",
                        synth::build_class_model(synth::creature_class("human"), fine).rest);
  }
  fmt::print(
      "backend {}, {} base vertices, at most {} samples; median of {} runs ({} above 20K "
      "vertices); paper s = 3.6 s x (V / 12.5K)^{:.2f} through its two figures\n",
      to_string(defaults.backend), defaults.base_vertices, defaults.max_samples, settings.repeats,
      settings.large_mesh_repeats,
      std::log(paper_large_seconds / paper_small_seconds) /
          std::log(paper_large_vertices / paper_small_vertices));
  fmt::print(
      "'12K s': the same mesh described on a copy decimated to {} vertices (not the "
      "default: fewer right maps), 'ratio' = seconds / 12K s; 'dev', 'dev95': |decimated - "
      "default| / default of the geodesics between its samples, median and 95th percentile\n",
      explored_vertex_budget);
  fmt::print("{:<18} {:>8} {:>8} {:>9} {:>10} {:>11} {:>11} {:>10} {:>9} {:>7} {:>6} {:>6}\n",
             "mesh", "vertices", "samples", "seconds", "vertices/s", "ms / field", "paper s",
             "paper/this", "12K s", "ratio", "dev", "dev95");
  Json rows = Json::array();
  for (const auto& [name, mesh] : meshes) {
    const int repeats =
        mesh.vertex_count() > 20000 ? settings.large_mesh_repeats : settings.repeats;
    const FeatureMeasurement m = measure_features(name, mesh, repeats);
    print_feature_row(m, defaults.base_vertices);
    rows.push_back({{"mesh", m.mesh},
                    {"vertices", m.vertices},
                    {"samples", m.samples},
                    {"seconds", m.seconds},
                    {"decimated_to_12k_seconds", m.decimated_seconds},
                    {"geodesic_deviation_median", m.geodesic_deviation_median},
                    {"geodesic_deviation_p95", m.geodesic_deviation_p95},
                    {"vertices_per_second", m.vertices / m.seconds},
                    {"paper_seconds_same_size", paper_seconds(m.vertices)},
                    {"speed_up_vs_paper", paper_seconds(m.vertices) / m.seconds}});
  }
  fmt::print("paper vertices/s: {:.0f} at 12.5K, {:.0f} at 50K\n",
             paper_small_vertices / paper_small_seconds,
             paper_large_vertices / paper_large_seconds);
  fmt::print("section time {:.1f} s\n", seconds_since(start));
  return {{"measurements", rows},
          {"paper",
           {{"vertices", {paper_small_vertices, paper_large_vertices}},
            {"seconds", {paper_small_seconds, paper_large_seconds}}}}};
}

Json run_vertex_map_section(const RunSettings& settings) {
  print_section_header("vertex map",
                       "the chosen dense map extended to every vertex, a scan into a shape of "
                       "as many vertices; budget 0.3 s and 100 MB at 50K on 2 cores");
  const auto start = Clock::now();
  synth::SymmetricMeshingParams meshing;
  meshing.target_vertices = settings.quick ? 12000 : 50000;
  const Mesh target = synth::build_class_model(synth::creature_class("human"), meshing).rest;
  const Mesh source = scaled(target, 0.37);
  DescriptorParams params;
  params.dense_radius_factor = pair_match_radius_factor;  // as `isopart match` describes a pair
  const ShapeDescriptor target_shape = describe_shape(target, params);
  const ShapeDescriptor source_shape = describe_shape(source, params);
  const MatchResult result = match_shapes(source_shape, target_shape, MatchParams{});
  const auto& pairs = result.dense().pairs;
  fmt::print("{:<25} {:>8} {:>8} {:>6} {:>9} {:>9} {:>11} {:>10}\n", "method", "source V",
             "target V", "pairs", "seconds", "CPU s", "working MB", "same image");
  Json rows = Json::array();
  struct Variant {
    std::string name;
    VertexMapMethod method;
    bool exhaustive;
  };
  std::vector<int> reference;  // the exhaustive trilateration's map, measured first
  for (const Variant& variant :
       {Variant{"trilateration, exhaustive", VertexMapMethod::trilateration, true},
        Variant{"trilateration", VertexMapMethod::trilateration, false},
        Variant{"nearest sample", VertexMapMethod::nearest_sample, false}}) {
    VertexMapParams vm;
    vm.method = variant.method;
    vm.exhaustive = variant.exhaustive;
    std::vector<int> image;
    const std::clock_t cpu_start = std::clock();
    const double seconds = median_seconds(settings.large_mesh_repeats, [&] {
      image = vertex_map(source, source_shape, target, target_shape, pairs, result.kappa(), vm);
    });
    const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC /
                               std::max(1, settings.large_mesh_repeats);
    if (reference.empty()) reference = image;
    int same = 0;
    for (std::size_t v = 0; v < image.size(); ++v) same += image[v] == reference[v];
    const double same_fraction = image.empty() ? 0.0 : double(same) / image.size();
    // Target fields (a float per vertex and pair), nearest-sample lists (16 bytes an entry
    // and a count; the exhaustive source balls as much again), the search labels (8 bytes
    // an entry) and the two edge graphs (about 6 neighbours of 12 bytes and an offset).
    const double vertices = source.vertex_count() + target.vertex_count();
    const double bytes = 4.0 * static_cast<double>(pairs.size()) * target.vertex_count() +
                         (24.0 * vm.nearest_samples + 4) * source.vertex_count() + 80 * vertices;
    fmt::print("{:<25} {:>8} {:>8} {:>6} {:>9.3f} {:>9.3f} {:>11.1f} {:>10.4f}\n", variant.name,
               source.vertex_count(), target.vertex_count(), pairs.size(), seconds, cpu_seconds,
               bytes / 1e6, same_fraction);
    rows.push_back({{"method", variant.name},
                    {"source_vertices", source.vertex_count()},
                    {"target_vertices", target.vertex_count()},
                    {"pairs", pairs.size()},
                    {"seconds", seconds},
                    {"cpu_seconds", cpu_seconds},
                    {"working_bytes", bytes},
                    {"same_image_as_exhaustive", same_fraction}});
  }
  fmt::print("section time {:.1f} s\n", seconds_since(start));
  return {{"measurements", rows}};
}

}  // namespace

int main(int argc, char** argv) {
  isopart::retain_freed_memory();
  CLI::App app{"Micro-benchmarks of isopart's hot paths against brute force / references"};
  bool quick = false;
  std::string json_file;
  std::vector<std::string> only;
  app.add_flag("--quick", quick, "3 repeats, fewer shapes, no 40K-vertex meshes (< 30 s)");
  app.add_option("--json", json_file, "also write every figure to this JSON file");
  app.add_option("--only", only,
                 "sections to run: search, assignment, geodesics, features, vertexmap")
      ->delimiter(',')
      ->check(CLI::IsMember({"search", "assignment", "geodesics", "features", "vertexmap"}));
  CLI11_PARSE(app, argc, argv);

  RunSettings settings;
  settings.quick = quick;
  settings.repeats = quick ? 3 : 7;
  const std::set<std::string> selected(only.begin(), only.end());
  const auto wanted = [&](const std::string& section) {
    return selected.empty() || selected.count(section) > 0;
  };

  fmt::print(
      "isopart micro-benchmarks ({} run, {} repeats per timing, searches and assignments "
      "single-threaded, heat solves on up to {} hardware threads)\n",
      quick ? "quick" : "full", settings.repeats, std::thread::hardware_concurrency());
  const auto start = Clock::now();
  Json report = {{"quick", quick}, {"repeats", settings.repeats}};
  if (wanted("search")) report["search"] = run_search_section(settings);
  if (wanted("assignment")) report["assignment"] = run_assignment_section(settings);
  if (wanted("geodesics")) report["geodesics"] = run_geodesics_section(settings);
  if (wanted("features")) report["features"] = run_features_section(settings);
  if (wanted("vertexmap")) report["vertex_map"] = run_vertex_map_section(settings);
  report["total_seconds"] = seconds_since(start);
  fmt::print("\ntotal {:.1f} s\n", seconds_since(start));

  if (!json_file.empty()) {
    std::ofstream out(json_file);
    out << report.dump(2) << '\n';
    if (!out) {
      fmt::print(stderr, "could not write {}\n", json_file);
      return 1;
    }
    fmt::print("figures written to {}\n", json_file);
  }
  return 0;
}
