// The descriptor parameter sets a store's shapes were described with, in words: a query
// compares shapes described alike only, so a store (or a shard) holding more than one set,
// or another set than its collection's, is refused by name with how to cure it.
#pragma once

#include <span>
#include <string>

#include "shape_descriptor.hpp"
#include "stored_shape.hpp"

namespace isopart {

// "heat geodesics, 32 base vertices, at most 400 samples, radius factor 0.17, sampling
// margin 0.8, algorithm 2"
std::string describe_parameters(const DescriptorParams& params, int algorithm_version);

// "1 shape", "3 shapes".
std::string shape_count_text(int shapes);

// Empty when `sets` (Store::parameter_sets) hold at most one set; else one line naming
// `database`, every set with its number of shapes, and `isopart index --force` as the cure.
std::string mixed_parameter_sets_problem(const std::string& database,
                                         std::span<const ParameterSetCount> sets);

}  // namespace isopart
