#include "result_pages.hpp"

#include <fmt/core.h>

#include "hit_page.hpp"
#include "report_format.hpp"

namespace isopart_cli {

namespace {

using namespace isopart;

// The orientation step's verdict on the chosen map (a mirror map of the stored shape is
// known to the matcher when it could repair a reversed map through it).
std::string orientation_verdict(const MatchCandidate& chosen) {
  if (chosen.mirror_composed) return "repaired: a reversed map composed with the mirror self-map";
  return chosen.orientation >= 0 ? "preserving" : "reversed: a left/right flip";
}

void add_match_facts(PageHit& hit, const MatchResult& match, double kappa) {
  hit.facts.emplace_back("D^_iso", fmt::format("{:.4f}", match.dense().dhat_iso));
  hit.facts.emplace_back("kappa", fmt::format("{:.4f}", kappa));
  hit.facts.emplace_back("verified", fmt::format("{:.3f}", match.score()));
  hit.facts.emplace_back("orientation", fmt::format("{:+.2f}", match.best().orientation));
  hit.facts.emplace_back("flip", orientation_verdict(match.best()));
  hit.facts.emplace_back("dense pairs", fmt::format("{}", match.dense().pairs.size()));
}

}  // namespace

int write_query_page(const QueryResult& result, const std::string& scan_path,
                     const std::string& html_path, int max_hits) {
  Page page;
  page.title = fmt::format("isopart query {}", scan_path);
  page.scan_name = scan_path;
  page.scan = page_mesh(result.scan.mesh);
  page.notes.push_back(fmt::format(
      "{} stored shapes ranked; the refined hits below, best first. Colours: each stored shape's "
      "position field, carried to the scan through the hit's dense map; numbers: the sparse "
      "extremity pairs. kappa = the scan's scale relative to the hit. {}.",
      result.stored_shapes, order_score_legend()));
  int failures = 0;
  for (std::size_t r = 0; r < result.hits.size(); ++r) {
    const QueryHit& hit = result.hits[r];
    if (!hit.refined) continue;
    if (static_cast<int>(page.hits.size()) == max_hits) break;
    try {
      const Mesh stored = load_mesh(hit.source_path).mesh;
      PageHit view = correspondence_hit(result.scan_shape, page.scan, result.scan.mesh, stored,
                                        hit.shape.descriptor, hit.match.dense().pairs,
                                        sample_pairs(hit.match.sparse()));
      view.title = fmt::format("{}. {}", r + 1, hit.name);
      view.facts = {{"rank", fmt::format("{}", r + 1)},
                    {"name", hit.name},
                    {"label", hit.label},
                    {"order score", fmt::format("{:.6f}", order_score(hit.ordering))},
                    {"placed by", fmt::format("{} {:.4f}", to_string(hit.ordering.tier),
                                              hit.ordering.tier_score)},
                    {"D_iso", fmt::format("{:.4f}", hit.search_distortion)},
                    {"stage 2", fmt::format("{:.4f}", hit.ordering.stage2_score)}};
      add_match_facts(view, hit.match, hit.kappa);
      page.hits.push_back(std::move(view));
    } catch (const std::exception& e) {  // the stored file may have moved since indexing
      fmt::print(stderr, "isopart query: hit {} '{}' not in the view: {}\n", r + 1,
                 printable(hit.name), printable(e.what()));
      ++failures;
    }
  }
  write_html_page(page, html_path);
  return failures;
}

void write_match_page(const MatchPageInput& input, const std::string& html_path) {
  Page page;
  page.title = fmt::format("isopart match {} {}", input.source_path, input.target_path);
  page.scan_name = input.source_path;
  page.scan = page_mesh(input.source);
  page.notes.push_back(
      "Colours: the target's position field, carried to the source through the chosen dense "
      "map; numbers: the sparse extremity pairs. kappa = source scale / target scale.");
  PageHit view = correspondence_hit(input.source_shape, page.scan, input.source, input.target,
                                    input.target_shape, input.result.dense().pairs,
                                    sample_pairs(input.result.sparse()));
  view.title = input.target_path;
  view.facts = {{"target", input.target_path}, {"D_iso", fmt::format("{:.4f}", input.d_iso)}};
  add_match_facts(view, input.result, input.result.kappa());
  if (input.d_grd_dense >= 0)
    view.facts.emplace_back("D_grd dense", fmt::format("{:.4f}", input.d_grd_dense));
  page.hits.push_back(std::move(view));
  write_html_page(page, html_path);
}

}  // namespace isopart_cli
