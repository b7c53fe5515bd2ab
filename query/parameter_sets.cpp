#include "parameter_sets.hpp"

#include <fmt/format.h>

#include "geodesics.hpp"

namespace isopart {

std::string describe_parameters(const DescriptorParams& params, int algorithm_version) {
  return fmt::format(
      "{} geodesics, {} base vertices, at most {} samples, radius factor {}, sampling margin {}, "
      "algorithm {}",
      to_string(params.backend), params.base_vertices, params.max_samples,
      params.dense_radius_factor, params.sampling_margin, algorithm_version);
}

std::string shape_count_text(int shapes) {
  return fmt::format("{} shape{}", shapes, shapes == 1 ? "" : "s");
}

std::string mixed_parameter_sets_problem(const std::string& database,
                                         std::span<const ParameterSetCount> sets) {
  if (sets.size() <= 1) return {};
  std::string listed;
  for (std::size_t k = 0; k < sets.size(); ++k)
    listed += fmt::format("{}{} with {}",
                          k == 0                 ? ""
                          : k + 1 == sets.size() ? " and "
                                                 : ", ",
                          shape_count_text(sets[k].shapes),
                          describe_parameters(sets[k].params, sets[k].algorithm_version));
  return fmt::format(
      "{}: shapes described with {} parameter sets, which a query cannot compare: {}; describe "
      "them all alike with `isopart index --force {} PATH...` (and the options wanted)",
      database, sets.size(), listed, database);
}

}  // namespace isopart
