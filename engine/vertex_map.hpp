// A map for every vertex of the source (a scan) into the target, extended from a dense map
// of matched samples (source sample, target sample) at scale kappa. Each source vertex v
// knows its distances d_k to its nearest matched source samples s_k; at the target's scale
// they are d_k / kappa from the matched target samples t_k, and v's image is the target
// vertex u minimising the squared mismatch sum_k (d(u, t_k) - d_k / kappa)^2 (geodesic
// trilateration), found by descent over the target's edges from the image of v's nearest
// matched sample and of v's neighbours already placed. A vertex farther than
// reach_factor times the source's dense sampling radius (kappa r) from every matched
// sample has no image (-1).
//
// Distances are along edges: one ball per matched sample on either mesh, the target's
// computed again for the samples each landmark round moves (below).
#pragma once

#include <utility>
#include <vector>

#include "mesh.hpp"
#include "mesh_io.hpp"
#include "shape_descriptor.hpp"

namespace isopart {

enum class VertexMapMethod {
  nearest_sample,  // the image of v's nearest matched sample
  trilateration,   // the least squared mismatch to the nearest matched samples' distances
};

struct VertexMapParams {
  VertexMapMethod method = VertexMapMethod::trilateration;
  // Matched samples v's image is placed by (the K nearest).
  int nearest_samples = 10;
  // No image beyond reach_factor x kappa r of every matched sample, r the target's dense
  // radius: the dense samples are r apart, so a vertex of the matched region lies within
  // about r of one.
  double reach_factor = 2;
  // A vertex is placed by its nearest matched samples within field_factor x kappa r.
  double field_factor = 3;
  // A second sweep, in the reverse order, that starts each vertex's descent from its
  // neighbours' images too.
  bool second_sweep = false;
  // Rounds that first move each matched target sample to the target vertex whose distances
  // to the others' images best match the source sample's geodesics to theirs (over kappa):
  // a matched target sample is only the nearest sample to the true image, up to r off.
  int landmark_rounds = 3;
  // A matched target sample is moved by the matched samples within landmark_factor x r of it.
  double landmark_factor = 4;
  // After the last landmark round the moved samples' balls reach only as far as the
  // vertices are placed by them (field_factor x r); `exhaustive` keeps them at the
  // landmark radius as in every round before (the slower reference).
  bool exhaustive = false;
};

// image[v] = target vertex of source vertex v (internal ids of both meshes), -1 for none.
// `pairs` are (source sample, target sample) indices into the descriptors' sequences,
// the descriptors those of `source` and `target`.
std::vector<int> vertex_map(const Mesh& source, const ShapeDescriptor& source_shape,
                            const Mesh& target, const ShapeDescriptor& target_shape,
                            const std::vector<std::pair<int, int>>& pairs, double kappa,
                            const VertexMapParams& params = {});

// The same map in file vertex ids: entry f of the result, for f < source_file_vertices, is
// the target file vertex of source file vertex f, -1 for none or for a vertex the loader
// dropped.
std::vector<int> file_vertex_map(const std::vector<int>& image, const Mesh& source,
                                 int source_file_vertices, const Mesh& target);

// The length of a per-vertex map of `source` in file ids: the vertices its file lists.
int vertex_map_length(const LoadedMesh& source);

}  // namespace isopart
