// Isometric distortion measures of the paper, §2: D_iso^(1) (eqs. 1-3, scale
// invariant) and D_iso^(2) (eqs. 4-5, normalised geodesics), and D̂_iso (eq. 7).
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace isopart {

enum class DistortionMeasure { scale_invariant, normalized_geodesic };  // d1, d2
DistortionMeasure parse_distortion_measure(const std::string& name);    // "d1" | "d2"
std::string to_string(DistortionMeasure measure);

// eq. 3: rho = max(g_s / g_t, g_t / g_s).
double geodesic_ratio(double source_distance, double target_distance);

// A map between sample sets as index pairs into the two distance matrices.
using IndexPairs = std::vector<std::pair<int, int>>;

// eq. 1 with eq. 2: mean over correspondences of the mean, over pairs of the other
// correspondences, of |rho(i; a) - rho(i; c)|. Needs >= 3 correspondences.
// Eqs. 1-3 as written vanish for an isometry at any scale but otherwise grow or shrink
// with the units of the inputs; here each matrix is first divided by its largest entry
// (its sample set's diameter), which makes the value exactly invariant to rescaling either
// input and keeps every term a function of its own correspondences (so branch and bound
// still applies).
double scale_invariant_distortion(const Eigen::MatrixXd& source_geodesics,
                                  const Eigen::MatrixXd& target_geodesics, const IndexPairs& map);

// eq. 4 with eq. 5: geodesics normalised by the largest distance within each whole sample
// set (S or T, i.e. the whole matrix given). Needs >= 2 correspondences.
double normalized_geodesic_distortion(const Eigen::MatrixXd& source_geodesics,
                                      const Eigen::MatrixXd& target_geodesics,
                                      const IndexPairs& map);

double distortion(DistortionMeasure measure, const Eigen::MatrixXd& source_geodesics,
                  const Eigen::MatrixXd& target_geodesics, const IndexPairs& map);

// eq. 6: kappa = mean over pairs of correspondences of g(s_a, s_c) / g(t_b, t_d).
double scale_factor(const Eigen::MatrixXd& source_geodesics,
                    const Eigen::MatrixXd& target_geodesics, const IndexPairs& map);

// eq. 7's D̂_iso: D_iso^(2) with source geodesics divided by kappa and both normalised by
// the target's maximum geodesic.
double dense_distortion(const Eigen::MatrixXd& source_geodesics,
                        const Eigen::MatrixXd& target_geodesics, const IndexPairs& map,
                        double kappa, double target_max_geodesic);

}  // namespace isopart
