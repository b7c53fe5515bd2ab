#include "signature_ranking.hpp"

#include <algorithm>

#include "pair_signature.hpp"

namespace isopart {

bool signature_ranks_before(double distance_a, const std::string& name_a, double distance_b,
                            const std::string& name_b) {
  if (distance_a != distance_b) return distance_a < distance_b;
  return name_a < name_b;
}

std::vector<SignatureRanked> rank_by_signature(const Eigen::MatrixXd& query_geodesics,
                                               std::span<const float> scan_signature,
                                               const std::vector<ExtremityBlock>& blocks,
                                               const RankingParams& params, RankingStats* stats) {
  const int m = static_cast<int>(query_geodesics.rows());
  std::vector<std::pair<double, int>> candidates;  // (distance, block)
  for (int b = 0; b < static_cast<int>(blocks.size()); ++b) {
    const ExtremityBlock& block = blocks[b];
    if (block.pair_signature.size() != scan_signature.size() || block.geodesics.rows() < m)
      continue;
    candidates.emplace_back(signature_distance(scan_signature, block.pair_signature), b);
  }
  const auto before = [&](const std::pair<double, int>& x, const std::pair<double, int>& y) {
    return signature_ranks_before(x.first, blocks[x.second].name, y.first, blocks[y.second].name);
  };
  const auto top =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(params.top, 0)), candidates.size());
  std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(top),
                    candidates.end(), before);
  candidates.resize(top);

  // The chosen shapes' best maps, by the same search as the paper's stage 1.
  std::vector<ExtremityBlock> chosen;
  for (const auto& [distance, b] : candidates) chosen.push_back(blocks[b]);
  RankingParams search = params;
  search.top = static_cast<int>(chosen.size());
  search.external = nullptr;
  std::vector<SparseMap> best(chosen.size());
  std::vector<bool> found(chosen.size(), false);
  for (const RankedShape& r : rank_shapes(query_geodesics, chosen, search, stats)) {
    best[r.block] = r.best;
    found[r.block] = true;
  }
  std::vector<SignatureRanked> ranked;
  for (std::size_t i = 0; i < chosen.size(); ++i)
    if (found[i]) ranked.push_back({candidates[i].second, candidates[i].first, best[i]});
  return ranked;
}

}  // namespace isopart
