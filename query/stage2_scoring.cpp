#include "stage2_scoring.hpp"

#include <cmath>

namespace isopart {

double stage2_score(const Stage2Scoring& scoring, double dhat_iso, double area_imbalance,
                    double chord_imbalance) {
  return dhat_iso * std::exp(scoring.stage2_area_weight * area_imbalance +
                             scoring.stage2_chord_weight * chord_imbalance);
}

double rerank_score(const Stage2Scoring& scoring, double stage2_score, double refined_dhat_iso,
                    double refined_area_imbalance, double refined_chord_imbalance) {
  const double a = scoring.rerank_refined_exponent;
  return std::pow(stage2_score, 1 - a) * std::pow(refined_dhat_iso, a) *
         std::exp(scoring.rerank_chord_weight * refined_chord_imbalance +
                  scoring.rerank_area_weight * refined_area_imbalance);
}

}  // namespace isopart
