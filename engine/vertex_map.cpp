#include "vertex_map.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "edge_distances.hpp"

namespace isopart {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();
// Edge paths are longer than geodesics; the fields reach this much farther so that the
// calibrated radius is covered.
constexpr double edge_path_margin = 1.2;
constexpr int max_descent_steps = 1000;

// One distance field per matched pair, along edges, within `radius` of its sample.
std::vector<std::vector<float>> matched_fields(const WeightedEdgeGraph& graph,
                                               const std::vector<int>& sample_vertices,
                                               double radius) {
  std::vector<std::vector<float>> fields(sample_vertices.size());
  tbb::parallel_for(std::size_t{0}, sample_vertices.size(), [&](std::size_t p) {
    fields[p] = edge_distances_within(graph, sample_vertices[p], radius);
  });
  return fields;
}

// Edge-path length per unit of the descriptor's geodesics: the median, over the matched
// samples' pairs the fields reach, of the field's value over the stored geodesic. It
// brings the fields to the descriptor's units (its heat geodesics, its noise divided out).
double edge_length_ratio(const std::vector<std::vector<float>>& fields,
                         const std::vector<int>& sample_vertices, const std::vector<int>& samples,
                         const Eigen::MatrixXd& geodesics, double fallback) {
  std::vector<double> ratios;
  for (std::size_t p = 0; p < samples.size(); ++p)
    for (std::size_t q = 0; q < samples.size(); ++q) {
      const double along_edges = fields[p][sample_vertices[q]];
      const double geodesic = geodesics(samples[p], samples[q]);
      if (p != q && std::isfinite(along_edges) && geodesic > 0)
        ratios.push_back(along_edges / geodesic);
    }
  if (ratios.empty()) return fallback;
  const auto middle = ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2);
  std::nth_element(ratios.begin(), middle, ratios.end());
  return *middle;
}

// A source vertex's nearest matched samples: pair index and distance at the target's scale.
struct NearSample {
  int pair = -1;
  double distance = infinity;
};

struct Placement {
  const std::vector<std::vector<float>>& target_fields;
  double target_scale;  // field value -> target descriptor units
  double unreached;     // the value of a target vertex beyond a field's radius
  double largest_residual = infinity;

  double mismatch(int u, const std::vector<NearSample>& near) const {
    double sum = 0;
    for (const NearSample& n : near) {
      const float along_edges = target_fields[n.pair][u];
      const double d = std::isfinite(along_edges) ? along_edges * target_scale : unreached;
      const double residual = std::min(std::abs(d - n.distance), largest_residual);
      sum += residual * residual;
    }
    return sum;
  }

  // Steepest descent over the target's edges from `start`.
  std::pair<int, double> descend(const EdgeGraph& graph, int start,
                                 const std::vector<NearSample>& near) const {
    int u = start;
    double energy = mismatch(u, near);
    for (int step = 0; step < max_descent_steps; ++step) {
      int best = u;
      double best_energy = energy;
      for (int e = graph.offsets[u]; e < graph.offsets[u + 1]; ++e) {
        const double candidate = mismatch(graph.neighbours[e], near);
        if (candidate < best_energy) best = graph.neighbours[e], best_energy = candidate;
      }
      if (best == u) break;
      u = best, energy = best_energy;
    }
    return {u, energy};
  }
};

}  // namespace

std::vector<int> vertex_map(const Mesh& source, const ShapeDescriptor& source_shape,
                            const Mesh& target, const ShapeDescriptor& target_shape,
                            const std::vector<std::pair<int, int>>& pairs, double kappa,
                            const VertexMapParams& params) {
  std::vector<int> image(source.vertex_count(), -1);
  if (pairs.empty() || !(kappa > 0)) return image;
  const double r = target_shape.dense_radius();  // target units; kappa r on the source
  std::vector<int> source_samples, target_samples, source_vertices, target_vertices;
  for (const auto& [s, t] : pairs) {
    if (s < 0 || s >= source_shape.samples.size() || t < 0 || t >= target_shape.samples.size() ||
        source_shape.samples.vertices[s] >= source.vertex_count() ||
        target_shape.samples.vertices[t] >= target.vertex_count())
      throw std::invalid_argument("vertex map: a matched sample is not a vertex of its mesh");
    source_samples.push_back(s);
    target_samples.push_back(t);
    source_vertices.push_back(source_shape.samples.vertices[s]);
    target_vertices.push_back(target_shape.samples.vertices[t]);
  }

  const WeightedEdgeGraph source_graph = weighted_edge_graph(source);
  const WeightedEdgeGraph target_graph = weighted_edge_graph(target);
  const double source_radius =
      params.field_factor * kappa * r * source_shape.noise_lengthening * edge_path_margin;
  const double target_radius = std::max(params.field_factor, params.landmark_factor) * r *
                               target_shape.noise_lengthening * edge_path_margin;
  const std::vector<std::vector<float>> source_fields =
      matched_fields(source_graph, source_vertices, source_radius);
  std::vector<std::vector<float>> target_fields =
      matched_fields(target_graph, target_vertices, target_radius);
  const double source_ratio =
      edge_length_ratio(source_fields, source_vertices, source_samples,
                        source_shape.samples.geodesics, source_shape.noise_lengthening);
  const double target_ratio =
      edge_length_ratio(target_fields, target_vertices, target_samples,
                        target_shape.samples.geodesics, target_shape.noise_lengthening);
  const double to_target_scale = 1 / (source_ratio * kappa);
  const double largest_residual = params.robust_factor > 0 ? params.robust_factor * r : infinity;
  if (params.method == VertexMapMethod::trilateration)
    for (int round = 0; round < params.landmark_rounds; ++round) {
      // Each matched target sample's image moved, all at once, by the same descent as the
      // vertices, against the source's geodesics between matched samples.
      const Placement landmarks{target_fields, 1 / target_ratio, target_radius / target_ratio,
                                largest_residual};
      std::vector<int> moved(pairs.size());
      tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t p) {
        std::vector<NearSample> near;
        for (std::size_t q = 0; q < pairs.size(); ++q) {
          const double d =
              source_shape.samples.geodesics(source_samples[p], source_samples[q]) / kappa;
          if (q != p && d <= params.landmark_factor * r) near.push_back({static_cast<int>(q), d});
        }
        moved[p] = near.empty()
                       ? target_vertices[p]
                       : landmarks.descend(target_graph.graph, target_vertices[p], near).first;
      });
      std::vector<std::size_t> changed;
      for (std::size_t p = 0; p < pairs.size(); ++p)
        if (moved[p] != target_vertices[p]) changed.push_back(p);
      if (changed.empty()) break;
      target_vertices = std::move(moved);
      tbb::parallel_for(std::size_t{0}, changed.size(), [&](std::size_t c) {
        const std::size_t p = changed[c];
        target_fields[p] = edge_distances_within(target_graph, target_vertices[p], target_radius);
      });
    }

  // Each vertex's nearest matched samples, at the target's scale.
  const int k = std::max(1, params.nearest_samples);
  const double reach = params.reach_factor * r;
  std::vector<std::vector<NearSample>> near(source.vertex_count());
  std::vector<int> order;
  for (int v = 0; v < source.vertex_count(); ++v) {
    std::vector<NearSample> all;
    for (std::size_t p = 0; p < pairs.size(); ++p)
      if (std::isfinite(source_fields[p][v]))
        all.push_back({static_cast<int>(p), source_fields[p][v] * to_target_scale});
    const auto closer = [](const NearSample& a, const NearSample& b) {
      return a.distance < b.distance;
    };
    const std::size_t kept = std::min<std::size_t>(all.size(), k);
    std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(kept), all.end(),
                      closer);
    all.resize(kept);
    if (!all.empty() && all.front().distance <= reach) {
      near[v] = std::move(all);
      order.push_back(v);
    }
  }
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return near[a].front().distance < near[b].front().distance; });

  if (params.method == VertexMapMethod::nearest_sample) {
    for (const int v : order) image[v] = target_vertices[near[v].front().pair];
    return image;
  }

  // Outward from the matched samples: each vertex starts from its nearest sample's image
  // and from its neighbours' images already placed.
  const Placement placement{target_fields, 1 / target_ratio, target_radius / target_ratio,
                            largest_residual};
  const EdgeGraph& sg = source_graph.graph;
  std::vector<double> energy(source.vertex_count(), infinity);
  const auto place = [&](int v, int start) {
    const auto [u, e] = placement.descend(target_graph.graph, start, near[v]);
    if (e < energy[v]) image[v] = u, energy[v] = e;
  };
  for (const int v : order) {
    int start = target_vertices[near[v].front().pair];
    double start_energy = placement.mismatch(start, near[v]);
    for (int e = sg.offsets[v]; e < sg.offsets[v + 1]; ++e) {
      const int w = image[sg.neighbours[e]];
      if (w < 0) continue;
      const double candidate = placement.mismatch(w, near[v]);
      if (candidate < start_energy) start = w, start_energy = candidate;
    }
    place(v, start);
  }
  if (params.second_sweep)
    for (auto it = order.rbegin(); it != order.rend(); ++it)
      for (int e = sg.offsets[*it]; e < sg.offsets[*it + 1]; ++e)
        if (image[sg.neighbours[e]] >= 0 && image[sg.neighbours[e]] != image[*it])
          place(*it, image[sg.neighbours[e]]);
  return image;
}

std::vector<int> file_vertex_map(const std::vector<int>& image, const Mesh& source,
                                 int source_file_vertices, const Mesh& target) {
  std::vector<int> by_file(std::max(0, source_file_vertices), -1);
  for (int v = 0; v < source.vertex_count() && v < static_cast<int>(image.size()); ++v) {
    const int f = source.file_vertex_id(v);
    if (f >= 0 && f < static_cast<int>(by_file.size()) && image[v] >= 0)
      by_file[f] = target.file_vertex_id(image[v]);
  }
  return by_file;
}

int vertex_map_length(const LoadedMesh& source) {
  return std::max(source.report.file_vertices,
                  static_cast<int>(internal_vertex_of_file_vertex(source.mesh).size()));
}

}  // namespace isopart
