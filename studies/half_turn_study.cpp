// half_turn_study: is the ground truth the most isometric map? For every pair of complete
// shapes of a class (poses of one class share vertex ids, so the truth is the identity),
// at full resolution: geodesics between all vertices (heat method, symmetrised), then two
// maps of k farthest points of one pose into the other, each refined so that every image
// is the vertex whose geodesics to the other images best match the source's (least
// squares, Gauss-Seidel over all vertices, at 30, 100 and k points): one seeded by the
// truth, one by the half turn (the class's left-right mirror map followed by the
// reflection z -> -z through the centroid of the first pose: front and back swapped, an
// orientation-preserving map; refined first as a self-map of that pose, whose distortion
// is printed: a large one means the seed found no half turn). Prints, per pair, the mean
// |g_S - g_T| over all pairs of points (as a fraction of the diameter) of the exact
// truth, of the refined truth and of the refined half turn, and the half turn's mean
// geodesic distance from the truth. Where the half turn is as little distorted as the
// truth, a score of isometric distortion has no margin to prefer the truth. A
// measurement program, not a test.
//
// Usage: half_turn_study COLLECTION [--classes human,woman] [-k 300] [-j 2]
#include <fmt/core.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "collection_reader.hpp"
#include "evaluation.hpp"
#include "geodesics.hpp"
#include "mesh_io.hpp"

namespace {

using namespace isopart;
using Geodesics = Eigen::MatrixXf;  // all vertices; float keeps a 3.5K mesh at 49 MB

Geodesics all_pair_geodesics(const Mesh& mesh) {
  const auto solver = make_geodesic_solver(mesh, GeodesicBackend::heat);
  std::vector<int> sources(mesh.vertex_count());
  std::iota(sources.begin(), sources.end(), 0);
  const auto fields = solver->distances_from_each(sources);
  const int n = mesh.vertex_count();
  Geodesics g(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g(i, j) = static_cast<float>(0.5 * (fields[i][j] + fields[j][i]));
  return g;
}

std::vector<int> farthest_points(const Geodesics& g, int k) {
  std::vector<int> points{0};
  Eigen::VectorXf nearest = g.col(0);
  while (static_cast<int>(points.size()) < k) {
    Eigen::Index next = 0;
    nearest.maxCoeff(&next);
    points.push_back(static_cast<int>(next));
    nearest = nearest.cwiseMin(g.col(next));
  }
  return points;
}

// Mean |g_S(p_i, p_j) - g_T(h_i, h_j)| over all pairs, over the source's diameter.
double distortion(const Geodesics& source, const Geodesics& target, const std::vector<int>& points,
                  const std::vector<int>& images, double diameter) {
  double sum = 0;
  long pairs = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j, ++pairs)
      sum += std::abs(source(points[i], points[j]) - target(images[i], images[j]));
  return sum / pairs / diameter;
}

// The vertex of the target whose geodesics to `anchor_images` best match (least squares)
// the source geodesics from `point` to `anchors`, skipping anchor `skip`.
int best_image(const Geodesics& source, const Geodesics& target, int point,
               const std::vector<int>& anchors, const std::vector<int>& anchor_images,
               std::size_t skip) {
  double best = std::numeric_limits<double>::infinity();
  int image = 0;
  for (int v = 0; v < target.rows(); ++v) {
    double cost = 0;
    for (std::size_t j = 0; j < anchors.size(); ++j) {
      if (j == skip) continue;
      const double e = source(point, anchors[j]) - target(v, anchor_images[j]);
      cost += e * e;
    }
    if (cost < best) best = cost, image = v;
  }
  return image;
}

// Refines a map of `anchors` to a map of `points`: placed from the anchors, then rounds of
// Gauss-Seidel against the points' own images.
std::vector<int> refined_map(const Geodesics& source, const Geodesics& target,
                             const std::vector<int>& points, const std::vector<int>& anchors,
                             const std::vector<int>& anchor_images, int rounds) {
  std::vector<int> images(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    images[i] = best_image(source, target, points[i], anchors, anchor_images, anchors.size());
  for (int round = 0; round < rounds; ++round)
    for (std::size_t i = 0; i < points.size(); ++i)
      images[i] = best_image(source, target, points[i], points, images, i);
  return images;
}

struct PairResult {
  std::string source, target;
  double truth_exact = 0, truth = 0, half_turn = 0, half_turn_distance = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Is the ground truth the most isometric map? Truth against half turn"};
  std::string collection_path;
  std::vector<std::string> classes{"human", "slim_human", "stocky_human", "woman", "gorilla"};
  int k = 300, threads = 2, rounds = 10;
  app.add_option("COLLECTION", collection_path, "an isopart synth collection")->required();
  app.add_option("--classes", classes, "biped classes")->delimiter(',');
  app.add_option("-k", k, "farthest points per map at the finest level");
  app.add_option("--rounds", rounds, "Gauss-Seidel rounds per level");
  app.add_option("-j", threads);
  CLI11_PARSE(app, argc, argv);

  const synth::Collection collection = synth::read_collection(collection_path);
  tbb::task_arena arena(threads);
  std::vector<PairResult> results;
  for (const std::string& label : classes) {
    std::vector<const ManifestEntry*> poses;
    for (const auto& e : collection.manifest.shapes)
      if (e.kind == "complete" && e.label == label) poses.push_back(&e);
    if (poses.size() < 2 || poses[0]->mirror.empty()) {
      fmt::print("{}: skipped (needs two poses and a mirror map)\n", label);
      continue;
    }
    std::vector<Mesh> meshes;
    for (const auto* e : poses)
      meshes.push_back(load_mesh(collection.path_of(e->file).string()).mesh);
    std::vector<Geodesics> geodesics(meshes.size());
    arena.execute([&] {
      for (std::size_t p = 0; p < meshes.size(); ++p) geodesics[p] = all_pair_geodesics(meshes[p]);
    });

    // The half turn of the class: the mirror map, then z -> -z through the first pose's
    // centroid. That rigid guess at about 200 vertices is refined as a self-map of the
    // first pose; its images of farthest points seed every pair.
    const std::vector<int> mirror =
        read_ground_truth(collection.path_of(poses[0]->mirror).string());
    const std::vector<Eigen::Vector3d>& first = meshes[0].positions;
    double centre_z = 0;
    for (const auto& x : first) centre_z += x.z() / first.size();
    const auto rigid_half_turn = [&](int v) {
      Eigen::Vector3d reflected = first[mirror[v]];
      reflected.z() = 2 * centre_z - reflected.z();
      double best = std::numeric_limits<double>::infinity();
      int image = 0;
      for (std::size_t u = 0; u < first.size(); ++u)
        if (const double d = (first[u] - reflected).squaredNorm(); d < best) best = d, image = u;
      return image;
    };
    // Seeds spread by area, not farthest points: those are the extremities, where the
    // pose moves the surface farthest from the rigid guess.
    std::vector<int> seed_points, seed_images;
    for (std::size_t v = 0; v < first.size(); v += first.size() / 200) seed_points.push_back(v);
    for (int v : seed_points) seed_images.push_back(rigid_half_turn(v));
    arena.execute([&] {
      for (const int level : {30, 100, k}) {
        const std::vector<int> points = farthest_points(geodesics[0], level);
        seed_images =
            refined_map(geodesics[0], geodesics[0], points, seed_points, seed_images, rounds);
        seed_points = points;
      }
    });
    fmt::print(
        "{}: the half turn of {} onto itself: distortion {:.5f}\n", label, poses[0]->name,
        distortion(geodesics[0], geodesics[0], seed_points, seed_images, geodesics[0].maxCoeff()));

    std::vector<std::pair<int, int>> pairs;
    for (int a = 0; a < static_cast<int>(poses.size()); ++a)
      for (int b = a + 1; b < static_cast<int>(poses.size()); ++b) pairs.push_back({a, b});
    std::vector<PairResult> class_results(pairs.size());
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t i) {
        const auto [a, b] = pairs[i];
        const Geodesics &source = geodesics[a], &target = geodesics[b];
        const double diameter = source.maxCoeff();
        std::vector<int> anchors = seed_points, truth = seed_points, turned = seed_images;
        for (const int level : {30, 100, k}) {
          const std::vector<int> points = farthest_points(source, level);
          truth = refined_map(source, target, points, anchors, truth, rounds);
          turned = refined_map(source, target, points, anchors, turned, rounds);
          anchors = points;
        }
        double apart = 0;
        for (std::size_t p = 0; p < anchors.size(); ++p) apart += target(turned[p], anchors[p]);
        class_results[i] = {poses[a]->name,
                            poses[b]->name,
                            distortion(source, target, anchors, anchors, diameter),
                            distortion(source, target, anchors, truth, diameter),
                            distortion(source, target, anchors, turned, diameter),
                            apart / anchors.size() / diameter};
      });
    });
    int class_turned = 0;
    for (const PairResult& r : class_results) {
      class_turned += r.half_turn_distance >= 0.15 && r.half_turn <= r.truth;
      fmt::print(
          "{:<16} -> {:<16} truth exact {:.5f}  refined {:.5f} | half turn {:.5f} ({:.3f} of the "
          "diameter from the truth) | half turn / truth {:.2f}\n",
          r.source, r.target, r.truth_exact, r.truth, r.half_turn, r.half_turn_distance,
          r.half_turn / r.truth);
      std::fflush(stdout);
      results.push_back(r);
    }
    fmt::print("{}: the half turn at least as isometric as the refined truth in {} of {} pairs\n",
               label, class_turned, class_results.size());
  }
  int turned = 0, at_least_as_isometric = 0;
  for (const PairResult& r : results) {
    if (r.half_turn_distance < 0.15) continue;  // the refinement fell back to the truth
    ++turned;
    at_least_as_isometric += r.half_turn <= r.truth;
  }
  fmt::print(
      "{} pairs; a half turn (at least 0.15 of the diameter from the truth) refined in {}; at "
      "least as isometric as the refined truth in {}\n",
      results.size(), turned, at_least_as_isometric);
  return 0;
}
