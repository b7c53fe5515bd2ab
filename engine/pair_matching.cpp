#include "pair_matching.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "stopwatch.hpp"

namespace isopart {

MatchParams match_params(const MatchChoices& choices, int target_samples) {
  MatchParams params = choices.paper ? paper_match_params() : MatchParams{};
  if (!choices.verify) params.verify = false;
  params.source_samples = choices.source_samples;
  if (choices.target_extremities > 0)
    params.target_extremities = choices.target_extremities;
  else if (target_samples > 0)
    params.target_extremities = std::min(params.target_extremities, target_samples);
  if (choices.candidates > 0) params.candidates = choices.candidates;
  params.measure = choices.measure;
  if (!std::isnan(choices.scan_scale_quantile))
    params.refinement.scan_scale_quantile = choices.scan_scale_quantile;
  return params;
}

double PairMatchOptions::dense_radius_factor() const {
  return radius_factor.value_or(pair_radius_factor(match.paper));
}

PairMatch match_meshes(const Mesh& source, const std::string& source_name, const Mesh& target,
                       const std::string& target_name, const PairMatchOptions& options) {
  DescriptorParams descriptor;
  descriptor.backend = options.backend;
  descriptor.dense_radius_factor = options.dense_radius_factor();
  descriptor.close_notches = options.closes_notches();
  PairMatch pair;
  const auto start = std::chrono::steady_clock::now();
  pair.source_shape = describe_named_shape(source, source_name, descriptor);
  pair.target_shape = describe_named_shape(target, target_name, descriptor);
  pair.describe_seconds = seconds_since(start);
  pair.params = match_params(options.match, pair.target_shape.samples.size());
  require_samples(pair.source_shape, pair.params.source_samples, "M", source_name);
  require_samples(pair.target_shape, pair.params.target_extremities, "N", target_name);
  pair.result = match_shapes(pair.source_shape, pair.target_shape, pair.params);
  const auto extension_start = std::chrono::steady_clock::now();
  pair.vertex_image = vertex_map(source, pair.source_shape, target, pair.target_shape,
                                 pair.result.dense().pairs, pair.result.kappa());
  pair.vertex_map_seconds = seconds_since(extension_start);
  return pair;
}

}  // namespace isopart
