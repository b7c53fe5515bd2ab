// Chord balance of a dense map: how far the surface bends between matched samples, which
// geodesics alone never see. For two samples the ratio chord / geodesic is 1 on a plane
// and falls as the surface curves between them (2 sin(g / 2R) / (g / R) across a limb of
// radius R). It is scale free, so a scan and a stored shape at any relative scale compare
// directly: a limb thinner or thicker than the scan's bends across it at another rate.
// It is extrinsic, so pose changes it too where a path crosses a bent joint; each pair's
// say is therefore clamped, and only pairs a few dense radii long are counted.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <utility>
#include <vector>

#include "shape_descriptor.hpp"

namespace isopart {

struct ChordBalanceParams {
  double max_pair_length = 6.0;  // in units of the target's dense radius r
  double clamp = 0.15;           // largest |log| one pair contributes
};

// log(chord / geodesic) between every two samples of a shape, NaN where either is zero;
// empty when the shape has no sample positions. Computed once per shape, it makes each
// chord_imbalance a table lookup per pair.
Eigen::MatrixXd log_chord_ratios(const ShapeDescriptor& shape);

// Mean over the pairs of matched pairs ((i, j), (k, l)) with 0 < g_T(j, l) <= max_pair_length
// r of min(|log((c_S(i, k) / g_S(i, k)) / (c_T(j, l) / g_T(j, l)))|, clamp), where c is
// the chord between the samples' positions and g their geodesic. nullopt when no pair
// qualifies or a descriptor lacks sample positions.
std::optional<double> chord_imbalance(const ShapeDescriptor& scan, const ShapeDescriptor& target,
                                      const std::vector<std::pair<int, int>>& pairs,
                                      const ChordBalanceParams& params = {});

// The same from the two shapes' log_chord_ratios.
std::optional<double> chord_imbalance(const Eigen::MatrixXd& scan_ratios,
                                      const Eigen::MatrixXd& target_ratios,
                                      const ShapeDescriptor& target,
                                      const std::vector<std::pair<int, int>>& pairs,
                                      const ChordBalanceParams& params = {});

}  // namespace isopart
