#include "result_pages.hpp"

#include <fmt/core.h>

#include <cmath>
#include <optional>

#include "correspondence_evaluation.hpp"
#include "hit_page.hpp"
#include "report_format.hpp"
#include "vertex_map.hpp"

namespace isopart_cli {

namespace {

using namespace isopart;

// The orientation step's verdict on the chosen map in plain words, with the orientation
// consistency of its dense map (+1: every local frame agrees, -1: every one is mirrored).
std::string orientation_verdict(const MatchCandidate& chosen) {
  if (chosen.mirror_composed)
    return fmt::format(
        "repaired: the map had come out mirror-reversed (left for right) and was sent through "
        "the shape's own mirror symmetry ({:+.2f})",
        chosen.orientation);
  return chosen.orientation >= 0
             ? fmt::format("kept: left stays left, front stays front ({:+.2f})", chosen.orientation)
             : fmt::format("mirror-reversed: the scan's left lands on the shape's right ({:+.2f})",
                           chosen.orientation);
}

void add_match_facts(PageHit& hit, const MatchResult& match, double kappa) {
  hit.kappa = kappa;
  hit.facts.emplace_back("D^_iso", fmt::format("{:.4f}", match.dense().dhat_iso));
  hit.facts.emplace_back("kappa", fmt::format("{:.4f}", kappa));
  hit.facts.emplace_back("verification score", fmt::format("{:.3f}", match.score()));
  hit.facts.emplace_back("orientation", orientation_verdict(match.best()));
  hit.facts.emplace_back("dense pairs", fmt::format("{}", match.dense().pairs.size()));
}

// A hit's calibrated confidence, where query hits carry one (a finite `confidence` member);
// none otherwise.
template <typename Hit>
std::optional<double> hit_confidence(const Hit& hit) {
  if constexpr (requires { hit.confidence.has_value(); }) {
    if (hit.confidence.has_value() && std::isfinite(static_cast<double>(*hit.confidence)))
      return static_cast<double>(*hit.confidence);
  } else if constexpr (requires { static_cast<double>(hit.confidence); }) {
    if (std::isfinite(static_cast<double>(hit.confidence)))
      return static_cast<double>(hit.confidence);
  }
  return std::nullopt;
}

Page correspondence_page(const std::string& title, const std::string& scan_name, const Mesh& scan) {
  Page page;
  page.title = title;
  page.scan_name = scan_name;
  page.scan = page_mesh(scan);
  page.legend = correspondence_legend();
  return page;
}

}  // namespace

int write_query_page(const QueryResult& result, const std::string& scan_path,
                     const std::string& html_path, int max_hits, const std::string& scan_label) {
  Page page =
      correspondence_page(fmt::format("isopart query {}", scan_path), scan_path, result.scan.mesh);
  page.notes.push_back(fmt::format(
      "{} stored shapes ranked; the matched hits below, best first (click a row to view it). "
      "kappa = the scan's scale relative to the hit. {}.",
      result.stored_shapes, order_score_legend()));
  int failures = 0;
  for (std::size_t r = 0; r < result.hits.size(); ++r) {
    const QueryHit& hit = result.hits[r];
    if (!hit.matched) continue;
    if (static_cast<int>(page.hits.size()) == max_hits) break;
    try {
      const Mesh stored = load_mesh(hit.source_path).mesh;
      const std::vector<int> image =
          vertex_map(result.scan.mesh, result.scan_shape, stored, hit.shape.descriptor,
                     hit.match.dense().pairs, hit.match.kappa());
      PageHit view =
          correspondence_hit(result.scan_shape, page.scan, result.scan.mesh, stored,
                             hit.shape.descriptor, image, sample_pairs(hit.match.sparse()));
      view.title = fmt::format("{}. {}", r + 1, hit.name);
      view.facts = {{"rank", fmt::format("{}", r + 1)},
                    {"name", hit.name},
                    {"label", hit.label},
                    {"order score", fmt::format("{:.6f}", order_score(hit.ordering))},
                    {"placed by", fmt::format("{} {:.4f}", to_string(hit.ordering.tier),
                                              hit.ordering.tier_score)},
                    {"D_iso", fmt::format("{:.4f}", hit.search_distortion)},
                    {"stage 2", fmt::format("{:.4f}", hit.ordering.stage2_score)}};
      if (const std::optional<double> confidence = hit_confidence(hit))
        view.facts.emplace_back("confidence", fmt::format("{:.3f}", *confidence));
      if (!scan_label.empty())
        view.facts.emplace_back(
            "right", hit.label == scan_label
                         ? fmt::format("yes: the scan's class, {}", printable(scan_label))
                         : fmt::format("no: the scan is a {}", printable(scan_label)));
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
  Page page =
      correspondence_page(fmt::format("isopart match {} {}", input.source_path, input.target_path),
                          input.source_path, input.source);
  page.notes.push_back(
      "The source (left) beside the target (right), coloured through the chosen map. kappa = "
      "source scale / target scale.");
  PageHit view = correspondence_hit(input.source_shape, page.scan, input.source, input.target,
                                    input.target_shape, input.vertex_image,
                                    sample_pairs(input.result.sparse()));
  view.title = input.target_path;
  view.facts = {{"target", input.target_path}, {"D_iso", fmt::format("{:.4f}", input.d_iso)}};
  if (input.d_grd_dense >= 0) {
    view.facts.emplace_back("D_grd dense", fmt::format("{:.4f}", input.d_grd_dense));
    view.facts.emplace_back("right", input.d_grd_dense <= bench::right_map_d_grd
                                         ? fmt::format("yes: D_grd {:.3f} <= {} against the truth",
                                                       input.d_grd_dense, bench::right_map_d_grd)
                                         : fmt::format("no: D_grd {:.3f} > {} against the truth",
                                                       input.d_grd_dense, bench::right_map_d_grd));
  }
  add_match_facts(view, input.result, input.result.kappa());
  page.hits.push_back(std::move(view));
  write_html_page(page, html_path);
}

}  // namespace isopart_cli
