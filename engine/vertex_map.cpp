#include "vertex_map.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "edge_distances.hpp"

namespace isopart {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();
// Edge paths are longer than geodesics; the balls reach this much farther so that the
// calibrated radius is covered.
constexpr double edge_path_margin = 1.2;
constexpr int max_descent_steps = 1000;

using Scratch = tbb::enumerable_thread_specific<EdgeBallScratch>;

// One ball per matched sample, along edges, within `radius` of its vertex.
std::vector<EdgeBall> matched_balls(const WeightedEdgeGraph& graph,
                                    const std::vector<int>& sample_vertices, double radius,
                                    Scratch& scratch) {
  std::vector<EdgeBall> balls(sample_vertices.size());
  tbb::parallel_for(std::size_t{0}, sample_vertices.size(), [&](std::size_t p) {
    balls[p] = edge_ball(graph, sample_vertices[p], radius, scratch.local());
  });
  return balls;
}

// Distances of every vertex to every matched sample, vertex by vertex: field[u P + p],
// +infinity outside sample p's ball (a descent reads one vertex's distances to many
// samples), with the vertices of each ball.
struct VertexFields {
  int pairs = 0;
  std::vector<float> field;
  std::vector<std::vector<int>> ball;

  VertexFields(int vertex_count, int pair_count)
      : pairs(pair_count),
        field(static_cast<std::size_t>(vertex_count) * pair_count,
              std::numeric_limits<float>::infinity()),
        ball(pair_count) {}
  float at(int u, int p) const { return field[static_cast<std::size_t>(u) * pairs + p]; }
  // Sample p's field: the ball within `radius` of `vertex` along edges.
  void compute(int p, const WeightedEdgeGraph& graph, int vertex, double radius,
               EdgeBallScratch& scratch) {
    for (const int u : ball[p])
      field[static_cast<std::size_t>(u) * pairs + p] = std::numeric_limits<float>::infinity();
    EdgeBall found = edge_ball(graph, vertex, radius, scratch);
    for (std::size_t i = 0; i < found.vertices.size(); ++i)
      field[static_cast<std::size_t>(found.vertices[i]) * pairs + p] = found.distances[i];
    ball[p] = std::move(found.vertices);
  }
  // The fields of the samples p whose vertex[p] differs from field_vertex[p], in parallel;
  // then field_vertex = vertex.
  void compute_moved(std::vector<int>& field_vertex, const std::vector<int>& vertex,
                     const WeightedEdgeGraph& graph, double radius, Scratch& scratch) {
    std::vector<int> moved;
    for (std::size_t p = 0; p < vertex.size(); ++p)
      if (vertex[p] != field_vertex[p]) moved.push_back(static_cast<int>(p));
    tbb::parallel_for(std::size_t{0}, moved.size(), [&](std::size_t i) {
      compute(moved[i], graph, vertex[moved[i]], radius, scratch.local());
    });
    field_vertex = vertex;
  }
};

// Edge-path length per unit of the descriptor's geodesics: the median, over the matched
// samples' pairs the balls reach, of the ball's distance over the stored geodesic. It
// brings edge paths to the descriptor's units (its heat geodesics, its noise divided out).
double edge_length_ratio(const VertexFields& fields, const std::vector<int>& sample_vertices,
                         const std::vector<int>& samples, const Eigen::MatrixXd& geodesics,
                         double fallback) {
  std::vector<double> ratios;
  for (std::size_t p = 0; p < samples.size(); ++p)
    for (std::size_t q = 0; q < samples.size(); ++q) {
      const double along_edges = fields.at(sample_vertices[q], static_cast<int>(p));
      const double geodesic = geodesics(samples[p], samples[q]);
      if (p != q && std::isfinite(along_edges) && geodesic > 0)
        ratios.push_back(along_edges / geodesic);
    }
  if (ratios.empty()) return fallback;
  const auto middle = ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2);
  std::nth_element(ratios.begin(), middle, ratios.end());
  return *middle;
}

// A matched sample near a vertex: pair index and distance at the target's scale.
struct NearSample {
  int pair = -1;
  double distance = infinity;
};

struct Placement {
  const VertexFields& target_fields;
  double target_scale;  // edge-path length -> target descriptor units
  double unreached;     // the distance of a target vertex outside a ball

  template <typename Near>
  double mismatch(int u, const Near& near) const {
    double sum = 0;
    for (const NearSample& n : near) {
      const float along_edges = target_fields.at(u, n.pair);
      const double d = std::isfinite(along_edges) ? along_edges * target_scale : unreached;
      sum += (d - n.distance) * (d - n.distance);
    }
    return sum;
  }

  // Steepest descent over the target's edges from `start`.
  template <typename Near>
  std::pair<int, double> descend(const EdgeGraph& graph, int start, const Near& near) const {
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

// Each source vertex's k nearest matched samples, nearest first: entries [v k, v k + count[v]).
struct NearestSamples {
  int k = 0;
  std::vector<NearSample> entries;
  std::vector<int> count;

  struct Range {
    const NearSample* first;
    const NearSample* last;
    const NearSample* begin() const { return first; }
    const NearSample* end() const { return last; }
  };
  Range of(int v) const {
    const NearSample* first = entries.data() + static_cast<std::size_t>(v) * k;
    return {first, first + count[v]};
  }
  void insert(int v, NearSample s) {
    NearSample* list = entries.data() + static_cast<std::size_t>(v) * k;
    int& n = count[v];
    if (n == k && s.distance >= list[k - 1].distance) return;
    int i = n < k ? n++ : k - 1;
    for (; i > 0 && list[i - 1].distance > s.distance; --i) list[i] = list[i - 1];
    list[i] = s;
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
  const int pair_count = static_cast<int>(pairs.size());

  Scratch source_scratch, target_scratch;
  const WeightedEdgeGraph source_graph = weighted_edge_graph(source);
  const WeightedEdgeGraph target_graph = weighted_edge_graph(target);
  const double source_radius =
      params.field_factor * kappa * r * source_shape.noise_lengthening * edge_path_margin;
  const double placement_radius =
      params.field_factor * r * target_shape.noise_lengthening * edge_path_margin;
  const double target_radius = std::max(params.field_factor, params.landmark_factor) * r *
                               target_shape.noise_lengthening * edge_path_margin;

  // Each source vertex's nearest matched samples, at the target's scale; the source ratio
  // from the edge distances between matched samples.
  const int k = std::max(1, params.nearest_samples);
  NearestSamples near{k,
                      std::vector<NearSample>(static_cast<std::size_t>(source.vertex_count()) * k),
                      std::vector<int>(source.vertex_count(), 0)};
  double source_ratio = source_shape.noise_lengthening;
  {
    const std::vector<EdgeBall> source_balls =
        matched_balls(source_graph, source_vertices, source_radius, source_scratch);
    std::vector<int> slot_of_vertex(source.vertex_count(), -1);
    for (int p = 0; p < pair_count; ++p) slot_of_vertex[source_vertices[p]] = p;
    std::vector<double> ratios;
    for (int p = 0; p < pair_count; ++p) {
      const EdgeBall& ball = source_balls[p];
      for (std::size_t i = 0; i < ball.vertices.size(); ++i) {
        const int q = slot_of_vertex[ball.vertices[i]];
        const double geodesic =
            q < 0 ? 0 : source_shape.samples.geodesics(source_samples[p], source_samples[q]);
        if (q >= 0 && q != p && geodesic > 0) ratios.push_back(ball.distances[i] / geodesic);
      }
    }
    if (!ratios.empty()) {
      const auto middle = ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2);
      std::nth_element(ratios.begin(), middle, ratios.end());
      source_ratio = *middle;
    }
    const double to_target_scale = 1 / (source_ratio * kappa);
    for (int p = 0; p < pair_count; ++p) {
      const EdgeBall& ball = source_balls[p];
      for (std::size_t i = 0; i < ball.vertices.size(); ++i)
        near.insert(ball.vertices[i], {p, ball.distances[i] * to_target_scale});
    }
  }

  const double reach = params.reach_factor * r;
  std::vector<int> order;
  for (int v = 0; v < source.vertex_count(); ++v)
    if (near.count[v] > 0 && near.of(v).begin()->distance <= reach) order.push_back(v);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return near.of(a).begin()->distance < near.of(b).begin()->distance;
  });
  if (params.method == VertexMapMethod::nearest_sample) {
    for (const int v : order) image[v] = target_vertices[near.of(v).begin()->pair];
    return image;
  }

  VertexFields target_fields(target.vertex_count(), pair_count);
  std::vector<int> field_vertices(pair_count, -1);  // where each field was computed
  target_fields.compute_moved(field_vertices, target_vertices, target_graph, target_radius,
                              target_scratch);
  const double target_ratio =
      edge_length_ratio(target_fields, target_vertices, target_samples,
                        target_shape.samples.geodesics, target_shape.noise_lengthening);
  const double unreached = target_radius / target_ratio;
  const Placement placement{target_fields, 1 / target_ratio, unreached};
  for (int round = 0; round < params.landmark_rounds; ++round) {
    // Each matched target sample's image moved, all at once, by the same descent as the
    // vertices, against the source's geodesics between matched samples.
    std::vector<int> moved(pair_count);
    tbb::parallel_for(0, pair_count, [&](int p) {
      std::vector<NearSample> others;
      for (int q = 0; q < pair_count; ++q) {
        const double d =
            source_shape.samples.geodesics(source_samples[p], source_samples[q]) / kappa;
        if (q != p && d <= params.landmark_factor * r) others.push_back({q, d});
      }
      moved[p] = others.empty()
                     ? target_vertices[p]
                     : placement.descend(target_graph.graph, target_vertices[p], others).first;
    });
    if (moved == target_vertices) break;
    target_vertices = std::move(moved);
    // The moved samples' fields again; after the last round only the vertices are placed
    // by them, within the placement radius.
    const bool last = round + 1 == params.landmark_rounds && !params.exhaustive;
    target_fields.compute_moved(field_vertices, target_vertices, target_graph,
                                last ? placement_radius : target_radius, target_scratch);
  }
  // Outward from the matched samples: each vertex starts from its nearest sample's image
  // and from its neighbours' images already placed.
  const EdgeGraph& sg = source_graph.graph;
  std::vector<double> energy(source.vertex_count(), infinity);
  const auto place = [&](int v, int start) {
    const auto [u, e] = placement.descend(target_graph.graph, start, near.of(v));
    if (e < energy[v]) image[v] = u, energy[v] = e;
  };
  for (const int v : order) {
    int start = target_vertices[near.of(v).begin()->pair];
    double start_energy = placement.mismatch(start, near.of(v));
    for (int e = sg.offsets[v]; e < sg.offsets[v + 1]; ++e) {
      const int w = image[sg.neighbours[e]];
      if (w < 0) continue;
      const double candidate = placement.mismatch(w, near.of(v));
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
