// Shortest paths along mesh edges that stop early: within a radius of the source, or once
// given vertices are reached. An upper bound of the geodesic (as the Dijkstra backend of
// geodesics.hpp), for fields needed only near their source.
#pragma once

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "geodesics.hpp"

namespace isopart {

// The edge graph with the length of every entry of graph.neighbours.
struct WeightedEdgeGraph {
  EdgeGraph graph;
  std::vector<double> lengths;

  int vertex_count() const { return static_cast<int>(graph.offsets.size()) - 1; }
};
WeightedEdgeGraph weighted_edge_graph(const Mesh& mesh);

// The vertices within `radius` of a source along edges, nearest first, with their distances.
struct EdgeBall {
  std::vector<int> vertices;
  std::vector<float> distances;
};

// Reusable working memory of edge_ball: one per thread.
struct EdgeBallScratch {
  std::vector<float> distance;  // +infinity except during a search
  std::vector<int> touched;
  std::vector<std::uint64_t> heap;  // (distance bits, vertex) in one word
};

EdgeBall edge_ball(const WeightedEdgeGraph& graph, int source, double radius,
                   EdgeBallScratch& scratch);

// Distances from `source` to each of `targets` (in their order) along edges, the search
// ending once every target is reached; +infinity for a target in another component.
std::vector<double> edge_distances_to(const WeightedEdgeGraph& graph, int source,
                                      const std::vector<int>& targets);

}  // namespace isopart
