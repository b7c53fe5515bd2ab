#include "edge_distances.hpp"

#include <algorithm>
#include <cstring>
#include <functional>
#include <queue>
#include <utility>

namespace isopart {

namespace {

using Entry = std::pair<double, int>;
using MinQueue = std::priority_queue<Entry, std::vector<Entry>, std::greater<>>;

// A non-negative float and a vertex in one word ordered as the float: the bits of a
// non-negative float order as its value.
std::uint64_t heap_entry(float distance, int vertex) {
  std::uint32_t bits;
  std::memcpy(&bits, &distance, sizeof bits);
  return std::uint64_t{bits} << 32 | static_cast<std::uint32_t>(vertex);
}
float entry_distance(std::uint64_t entry) {
  const auto bits = static_cast<std::uint32_t>(entry >> 32);
  float distance;
  std::memcpy(&distance, &bits, sizeof distance);
  return distance;
}
int entry_vertex(std::uint64_t entry) {
  return static_cast<int>(entry & 0xffffffffu);
}

}  // namespace

WeightedEdgeGraph weighted_edge_graph(const Mesh& mesh) {
  WeightedEdgeGraph weighted{edge_graph(mesh), {}};
  const EdgeGraph& g = weighted.graph;
  weighted.lengths.reserve(g.neighbours.size());
  for (int v = 0; v < weighted.vertex_count(); ++v)
    for (int e = g.offsets[v]; e < g.offsets[v + 1]; ++e)
      weighted.lengths.push_back((mesh.positions[v] - mesh.positions[g.neighbours[e]]).norm());
  return weighted;
}

EdgeBall edge_ball(const WeightedEdgeGraph& graph, int source, double radius,
                   EdgeBallScratch& scratch) {
  constexpr float unreached = std::numeric_limits<float>::infinity();
  const EdgeGraph& g = graph.graph;
  std::vector<float>& distance = scratch.distance;
  if (static_cast<int>(distance.size()) != graph.vertex_count())
    distance.assign(graph.vertex_count(), unreached);
  auto& heap = scratch.heap;  // a min-heap by distance
  const std::greater<std::uint64_t> later;
  heap.clear();
  scratch.touched.clear();
  EdgeBall ball;
  distance[source] = 0;
  scratch.touched.push_back(source);
  heap.push_back(heap_entry(0.0f, source));
  const auto limit = static_cast<float>(radius);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), later);
    const std::uint64_t top = heap.back();
    heap.pop_back();
    const float d = entry_distance(top);
    const int v = entry_vertex(top);
    if (d > distance[v]) continue;
    ball.vertices.push_back(v);
    ball.distances.push_back(d);
    for (int e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
      const float candidate = d + static_cast<float>(graph.lengths[e]);
      const int w = g.neighbours[e];
      if (candidate <= limit && candidate < distance[w]) {
        if (distance[w] == unreached) scratch.touched.push_back(w);
        distance[w] = candidate;
        heap.push_back(heap_entry(candidate, w));
        std::push_heap(heap.begin(), heap.end(), later);
      }
    }
  }
  for (const int v : scratch.touched) distance[v] = unreached;
  return ball;
}

std::vector<double> edge_distances_to(const WeightedEdgeGraph& graph, int source,
                                      const std::vector<int>& targets) {
  const EdgeGraph& g = graph.graph;
  std::vector<double> distance(graph.vertex_count(), std::numeric_limits<double>::infinity());
  std::vector<char> wanted(graph.vertex_count(), 0);
  int remaining = 0;
  for (const int t : targets)
    if (!wanted[t]) wanted[t] = 1, ++remaining;
  MinQueue queue;
  distance[source] = 0;
  queue.emplace(0.0, source);
  while (!queue.empty() && remaining > 0) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    if (wanted[v]) wanted[v] = 0, --remaining;
    for (int e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
      const double candidate = d + graph.lengths[e];
      if (candidate < distance[g.neighbours[e]]) {
        distance[g.neighbours[e]] = candidate;
        queue.emplace(candidate, g.neighbours[e]);
      }
    }
  }
  std::vector<double> out;
  out.reserve(targets.size());
  for (const int t : targets) out.push_back(distance[t]);
  return out;
}

}  // namespace isopart
