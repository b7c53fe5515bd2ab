// verification_study: does the verification score tell a right map from a wrong one?
// For every partial scan of a collection (matched to another stored pose of its class, as
// `isopart bench` pairs them), every sparse candidate's D_grd, and for the candidates the
// matcher refined fully, their verification score and dense D_grd; then whether a right
// candidate exists, whether the chosen one is right, and the same under the paper's rule.
// The summary counts the pairs where a right orientation-preserving map was among the
// shortlisted candidates (what a perfect final choice would reach) and sorts the chosen maps
// by kind (right, near right, half turn, flip, not chosen, lost in screening, no right
// sparse candidate). A measurement program, not a test.
#include <fmt/core.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <array>
#include <fstream>
#include <map>
#include <mutex>
#include <numeric>

#include "area_balance.hpp"
#include "chord_balance.hpp"
#include "collection_reader.hpp"
#include "correspondence_evaluation.hpp"
#include "evaluation.hpp"
#include "map_refinement.hpp"
#include "match.hpp"
#include "mesh_io.hpp"
#include "mirror_symmetry.hpp"
#include "orientation.hpp"
#include "query_run.hpp"
#include "store.hpp"

namespace {

using namespace isopart;

// Distance fields cached per source vertex (the targets' samples recur across candidates).
class CachedSolver : public GeodesicSolver {
 public:
  explicit CachedSolver(const GeodesicSolver& solver) : solver_(solver) {}
  std::vector<double> distances_from(int source) const override {
    auto it = cache_.find(source);
    if (it == cache_.end()) it = cache_.emplace(source, solver_.distances_from(source)).first;
    return it->second;
  }

 private:
  const GeodesicSolver& solver_;
  mutable std::map<int, std::vector<double>> cache_;
};

// Why a chosen map is wrong, first match in this order.
enum class Failure {
  none,                // the chosen map is right
  near_right,          // D_grd within 1.5 times the threshold, not a flip
  half_turn,           // near the mirrored truth, yet orientation-preserving
  flip,                // near the mirrored truth, orientation-reversing
  not_chosen,          // a right orientation-preserving map was shortlisted, another chosen
  lost_in_screening,   // a right sparse map existed, no shortlisted map is right
  no_right_candidate,  // no right sparse map among the K
};
constexpr std::array<const char*, 7> failure_names{
    "right",
    "near right (D_grd <= 1.5 x threshold)",
    "half turn (near the mirror, orientation-preserving)",
    "flip (near the mirror, reversing)",
    "a right preserving map was shortlisted, another chosen",
    "a right sparse map lost in screening",
    "no right sparse candidate"};

struct PairLine {
  std::string text;
  bool exists = false, chosen_right = false, paper_right = false, has_truth = false;
  double kappa_error = 0;
  bool right_shortlisted = false;      // a right orientation-preserving map among the shortlisted
  bool truth_verifies_better = false;  // than the chosen map
  Failure failure = Failure::none;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Verification score against ground truth, per candidate"};
  std::string collection_path, database;
  int k = MatchParams{}.candidates, max_pairs = -1, threads = 2;
  bool verbose = false;
  bool every_candidate = false;
  std::string kind;
  app.add_option("COLLECTION", collection_path)->required();
  app.add_option("DB", database, "index of the collection's complete shapes")->required();
  app.add_option("-K", k);
  int source_samples = MatchParams{}.source_samples;
  app.add_option("-M", source_samples, "query samples matched (M)");
  int shortlist = MatchParams{}.shortlist, screening = MatchParams{}.screening_rounds;
  app.add_option("--shortlist", shortlist, "candidates refined fully");
  app.add_option("--screening-rounds", screening, "refinement rounds of every candidate");
  int rounds = MatchParams{}.refinement.rounds;
  app.add_option("--rounds", rounds, "refinement rounds of the shortlisted candidates");
  app.add_option("--max", max_pairs);
  app.add_option("-j", threads);
  app.add_option("--kind", kind, "only partials whose cut text contains this");
  bool complete = false;
  app.add_flag("--complete", complete, "complete pairs (each pose to the next) instead");
  app.add_flag("-v", verbose, "one line per shortlisted candidate");
  app.add_flag("--every-candidate", every_candidate,
               "with -v, every candidate (screened ones with their screening figures)");
  bool retrieval = false;
  int survivors = QueryParams{}.survivors;
  app.add_flag("--retrieval", retrieval, "rank the store for every partial instead");
  app.add_option("-R", survivors, "stage-1 survivors matched");
  double perturb = 0;
  app.add_option("--perturb", perturb,
                 "scale each scan's intrinsic lengths by 1 + this (1e-7: what near ties alone "
                 "change)");
  CLI11_PARSE(app, argc, argv);
  // The matcher both modes run, with the options given.
  MatchParams matcher;
  matcher.candidates = k;
  matcher.source_samples = source_samples;
  matcher.shortlist = shortlist;
  matcher.screening_rounds = screening;
  matcher.refinement.rounds = rounds;

  const synth::Collection collection = synth::read_collection(collection_path);
  Store store = Store::open(database, {.create_if_missing = false});
  const DescriptorParams indexing = indexing_params(store);
  std::vector<bench::CorrespondencePair> pairs;
  for (const auto& p : bench::plan_correspondence_pairs(collection.manifest, {}))
    if (complete
            ? p.type == bench::PairType::complete
            : p.type == bench::PairType::partial && p.source->cut.find(kind) != std::string::npos)
      pairs.push_back(p);
  if (max_pairs >= 0 && static_cast<int>(pairs.size()) > max_pairs) pairs.resize(max_pairs);

  if (retrieval) {
    int top1 = 0, stage1 = 0, queries = 0, top1_paper = 0;
    std::ofstream features("verification_features.txt");
    for (const ManifestEntry& e : collection.manifest.shapes) {
      if (e.kind != "partial" || e.cut.find(kind) == std::string::npos) continue;
      QueryParams params;
      params.survivors = survivors;
      params.top = survivors;
      params.match = matcher;
      params.threads = threads;
      const QueryResult r = run_query(store, collection.path_of(e.file).string(), params);
      QueryParams paper;
      paper.match = paper_match_params();
      paper.survivors = QueryParams{}.survivors;
      paper.threads = threads;
      const QueryResult p = run_query(store, collection.path_of(e.file).string(), paper);
      int stage1_rank = -1;
      std::vector<std::pair<double, std::string>> by_stage1;
      for (const QueryHit& h : r.hits) by_stage1.emplace_back(h.search_distortion, h.label);
      std::sort(by_stage1.begin(), by_stage1.end());
      for (int i = 0; i < static_cast<int>(by_stage1.size()); ++i)
        if (by_stage1[i].second == e.label) {
          stage1_rank = i;
          break;
        }
      for (const QueryHit& h : r.hits) {
        if (!h.matched) continue;
        const auto& gs = r.scan_shape.samples.geodesics;
        const auto& gt = h.shape.descriptor.samples.geodesics;
        const double diameter = h.shape.descriptor.samples.max_geodesic;
        const auto& pairs = h.match.dense().pairs;
        double t03 = 0, t05 = 0, t10 = 0, one_sided = 0;
        long long count = 0;
        for (std::size_t a = 0; a < pairs.size(); ++a)
          for (std::size_t b = a + 1; b < pairs.size(); ++b) {
            const double err = (gs(pairs[a].first, pairs[b].first) / h.match.kappa() -
                                gt(pairs[a].second, pairs[b].second)) /
                               diameter;
            t03 += std::min(std::abs(err), 0.03);
            t05 += std::min(std::abs(err), 0.05);
            t10 += std::min(std::abs(err), 0.10);
            one_sided += std::min(err < 0 ? -err : 0.5 * err, 0.05);
            ++count;
          }
        const auto& v = h.match.best().verification;
        features << fmt::format(
            "{} {} {} {} {:.5f} {:.5f} {:.5f} {} {} {} {:.5f} {:.5f} {:.5f} {:.5f} {:.5f} {} "
            "{:.5f} {:.5f} {:.5f}\n",
            e.name, e.label, h.label, h.name, v.score, v.pair_consistency, h.match.dense().dhat_iso,
            v.inliers, v.unexplained, pairs.size(), t03 / count, t05 / count, t10 / count,
            one_sided / count, h.search_distortion,
            e.cut.find("range") != std::string::npos ? "scan" : "cut", h.stage2_score,
            h.match.best().chord_imbalance,
            area_imbalance(r.scan_shape, h.shape.descriptor, pairs, h.match.kappa()).value_or(-1));
      }
      for (const QueryHit& h : p.hits)
        if (h.matched)
          features << fmt::format("{} {} {} {} paper {:.5f}\n", e.name, e.label, h.label, h.name,
                                  h.match.dense().dhat_iso);
      ++queries;
      top1 += r.hits[0].label == e.label;
      top1_paper += p.hits[0].label == e.label;
      stage1 += stage1_rank >= 0;
      std::string hits;
      for (int i = 0; i < std::min<int>(4, r.hits.size()); ++i)
        hits += fmt::format(" {}:{:.3f}/{}", r.hits[i].name, r.hits[i].match.score(),
                            r.hits[i].match.best().verification.unexplained);
      fmt::print("{:<20} {} stage-1 rank {:>2} | paper top {:<10} | {} {:.2f} s [{}]\n", e.name,
                 r.hits[0].label == e.label ? "RIGHT" : "wrong", stage1_rank, p.hits[0].name, hits,
                 r.timings.stage2 + r.timings.ranking_search, e.cut);
    }
    fmt::print("\n{} queries: P@1 {} (paper {}), right class among stage-1 top {}: {}\n", queries,
               top1, top1_paper, survivors, stage1);
    return 0;
  }

  std::vector<PairLine> lines(pairs.size());
  std::mutex store_mutex;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t i) {
      const auto& p = pairs[i];
      const Mesh scan = load_mesh(collection.path_of(p.source->file).string()).mesh;
      ShapeDescriptor source = describe_shape(scan, indexing);
      if (perturb != 0) rescale_intrinsic(source, 1 + perturb);
      std::optional<StoredShape> stored;
      {
        const std::lock_guard lock(store_mutex);
        stored = store.get(p.target->name);
      }
      const ShapeDescriptor& target = stored->descriptor;
      const Mesh target_mesh = load_mesh(collection.path_of(p.target->file).string()).mesh;
      const auto solver = make_geodesic_solver(target_mesh, indexing.backend);
      const CachedSolver cached(*solver);
      const bench::PairTruth truth =
          bench::pair_truth(collection, p, source.vertex_count, target.vertex_count);
      const double diameter = target.samples.max_geodesic;
      const auto d_grd = [&](const SampleCorrespondence& c, const std::vector<int>& map) {
        return ground_truth_distortion(to_file_vertices(c, source, target), map, target_mesh,
                                       cached, diameter);
      };
      const auto right = [&](const SampleCorrespondence& c) {
        const double e = d_grd(c, truth.truth);
        return e <= bench::right_map_d_grd &&
               (truth.mirrored.empty() || e <= d_grd(c, truth.mirrored));
      };

      MatchParams params = matcher;
      params.target_extremities = std::min(params.target_extremities, target.samples.size());
      const MatchResult result = match_shapes(source, target, params);
      MatchParams paper = paper_match_params();
      const MatchResult paper_result = match_shapes(source, target, paper);

      // The ground-truth map on the matcher's dense sets: each scan sample to the target
      // sample nearest in space to its true image; its orientation says what a right map
      // scores.
      double truth_orientation = NAN;
      Verification truth_verification;
      double truth_chord = 0;          // chord imbalance of the map truth_verification verifies
      double truth_kappa_error = NAN;  // of the robust kappa of the true map
      if (!truth.truth.empty()) {
        const std::vector<int> internal = internal_vertex_of_file_vertex(target_mesh);
        SampleCorrespondence gt_pairs;
        const double true_kappa = p.source->scale / p.target->scale;
        const int count = source.samples.prefix_with_radius(true_kappa * target.dense_radius());
        const int target_count = target.samples.prefix_with_radius(target.dense_radius());
        for (int s = 0; s < count; ++s) {
          const int file_v = source.sample_file_vertex_ids[s];
          if (file_v >= static_cast<int>(truth.truth.size()) || truth.truth[file_v] < 0) continue;
          const int t_file = truth.truth[file_v];
          if (t_file >= static_cast<int>(internal.size()) || internal[t_file] < 0) continue;
          const Eigen::Vector3d p = target_mesh.positions[internal[t_file]];
          int best = 0;
          for (int j = 1; j < target_count; ++j)
            if ((target.sample_positions[j] - p).norm() <
                (target.sample_positions[best] - p).norm())
              best = j;
          gt_pairs.emplace_back(s, best);
        }
        truth_orientation = orientation_consistency(source, target, gt_pairs);
        // The true map as the verification sees it: the better verified of the ground
        // truth at the true scale and the refinement seeded with it (when still right).
        const DenseSets sets{count, target_count, target.dense_radius()};
        truth_kappa_error =
            robust_scale_factor(source.samples.geodesics, target.samples.geodesics, gt_pairs) /
                true_kappa -
            1;
        truth_verification = verify_correspondence(source, target, gt_pairs, true_kappa, sets,
                                                   params.refinement.verification);
        truth_chord = chord_imbalance(source, target, gt_pairs).value_or(0);
        const RefinedMap refined = refine_dense_map(source, target, gt_pairs, true_kappa,
                                                    target.dense_radius(), params.refinement);
        const double refined_chord = chord_imbalance(source, target, refined.pairs).value_or(0);
        if (right(refined.pairs) && candidate_merit(refined.verification, refined_chord, params) >
                                        candidate_merit(truth_verification, truth_chord, params)) {
          truth_verification = refined.verification;
          truth_chord = refined_chord;
        }
      }
      PairLine& line = lines[i];
      line.has_truth = !truth.truth.empty();
      int first_right = -1;
      for (int c = 0; c < static_cast<int>(result.candidates.size()); ++c)
        if (!result.candidates[c].mirror_composed &&
            right(sample_pairs(result.candidates[c].sparse))) {
          first_right = c;
          break;
        }
      line.exists = first_right >= 0;
      line.chosen_right = right(result.dense().pairs);
      {
        const double error = d_grd(result.dense().pairs, truth.truth);
        const double mirrored =
            truth.mirrored.empty() ? INFINITY : d_grd(result.dense().pairs, truth.mirrored);
        line.right_shortlisted =
            std::any_of(result.candidates.begin(), result.candidates.end(), [&](const auto& m) {
              return m.shortlisted && m.orientation > 0 && right(m.dense.pairs);
            });
        line.truth_verifies_better =
            candidate_merit(truth_verification, truth_chord, params) >
            candidate_merit(result.best().verification, result.best().chord_imbalance, params);
        if (line.chosen_right)
          line.failure = Failure::none;
        else if (error <= 1.5 * bench::right_map_d_grd && error <= mirrored)
          line.failure = Failure::near_right;
        else if (mirrored <= bench::right_map_d_grd)
          line.failure = result.best().orientation > 0 ? Failure::half_turn : Failure::flip;
        else if (line.right_shortlisted)
          line.failure = Failure::not_chosen;
        else if (line.exists)
          line.failure = Failure::lost_in_screening;
        else
          line.failure = Failure::no_right_candidate;
      }
      line.paper_right = right(paper_result.dense().pairs);
      line.kappa_error = std::abs(result.kappa() / (p.source->scale / p.target->scale) - 1);
      line.text = fmt::format(
          "{:<22} -> {:<10} first right sparse {:>3} | chosen {:>2} {} score {:.3f} D_grd {:.3f} "
          "kappa err {:.3f} | paper {} D_grd {:.3f} | truth orient {:+.2f} score {:.3f} pairs "
          "{:.3f} kappa err {:+.3f}  [{}] {{{}}}\n",
          p.source->name, p.target->name, first_right, result.chosen,
          line.chosen_right ? "RIGHT" : "wrong", result.score(),
          d_grd(result.dense().pairs, truth.truth), line.kappa_error,
          line.paper_right ? "RIGHT" : "wrong", d_grd(paper_result.dense().pairs, truth.truth),
          truth_orientation, truth_verification.score, truth_verification.pair_consistency,
          truth_kappa_error, p.source->cut, failure_names[static_cast<int>(line.failure)]);
      const auto error_profile = [&](const MatchCandidate& m) {
        std::string out;
        const auto& gs = source.samples.geodesics;
        const auto& gt = target.samples.geodesics;
        for (const double tau : {0.02, 0.04, 0.06, 0.08}) {
          long long ok = 0, all = 0;
          for (std::size_t a = 0; a < m.dense.pairs.size(); ++a)
            for (std::size_t b = a + 1; b < m.dense.pairs.size(); ++b) {
              const double e = (gs(m.dense.pairs[a].first, m.dense.pairs[b].first) / m.kappa -
                                gt(m.dense.pairs[a].second, m.dense.pairs[b].second)) /
                               diameter;
              ok += std::abs(e) <= tau;
              ++all;
            }
          out += fmt::format(" {:.2f}", all ? double(ok) / all : 0.0);
        }
        return out;
      };
      if (verbose && complete && !truth.mirrored.empty()) {
        // The target's symmetric self-maps against its own truth: the identity, and the
        // left-right mirror (truth.mirrored read on a shared connectivity).
        const SelfSymmetries symmetries = self_symmetries(target);
        const auto self_error = [&](const std::vector<int>& self, const std::vector<int>& map) {
          SampleCorrespondence c;
          for (int j = 0; j < static_cast<int>(self.size()); ++j)
            if (self[j] >= 0) c.emplace_back(j, self[j]);
          return ground_truth_distortion(to_file_vertices(c, target, target), map, target_mesh,
                                         cached, diameter);
        };
        std::vector<int> identity(truth.truth.size());
        std::iota(identity.begin(), identity.end(), 0);
        std::vector<int> mirror(truth.truth.size(), -1);
        for (std::size_t v = 0; v < truth.truth.size(); ++v)
          mirror[truth.truth[v]] = truth.mirrored[v];
        line.text += "    self-maps:";
        for (const auto& [name, map] : {std::pair{"left-right", &symmetries.left_right},
                                        std::pair{"front-back", &symmetries.front_back}})
          line.text += map->mirror_of.empty()
                           ? fmt::format(" {} none;", name)
                           : fmt::format(" {} D_grd id {:.3f} mirror {:.3f} orient {:+.2f};", name,
                                         self_error(map->mirror_of, identity),
                                         self_error(map->mirror_of, mirror), map->orientation);
        line.text += "\n";
      }
      if (verbose)
        for (int c = 0; c < static_cast<int>(result.candidates.size()); ++c) {
          const MatchCandidate& m = result.candidates[c];
          if (!m.shortlisted && c != first_right && !every_candidate) continue;
          const SampleCorrespondence inliers = verified_pairs(m.dense.pairs, m.verification);
          const std::vector<char> reversed = reversed_neighbourhoods(source, target, inliers);
          const double reversed_share = inliers.empty()
                                            ? 0.0
                                            : std::count(reversed.begin(), reversed.end(), 1) /
                                                  static_cast<double>(inliers.size());
          line.text += fmt::format(
              "    cand {:>2}{} D_iso {:.4f} sparse D_grd {:.3f} | score {:.3f} pairs {:.3f} "
              "dense D_grd {:.3f} (mirror {:.3f}) orient {:+.2f} reversed {:.2f} kappa {:.3f} n {} "
              "|e|<=.02-.08:{}\n",
              c, m.mirror_composed ? "m" : (m.shortlisted ? "*" : " "), m.sparse.distortion,
              d_grd(sample_pairs(m.sparse), truth.truth), m.verification.score,
              m.verification.pair_consistency, d_grd(m.dense.pairs, truth.truth),
              truth.mirrored.empty() ? NAN : d_grd(m.dense.pairs, truth.mirrored), m.orientation,
              reversed_share, m.kappa, m.dense.pairs.size(), error_profile(m));
        }
    });
  });
  int exists = 0, chosen = 0, paper = 0, n = 0, shortlisted_right = 0;
  std::vector<double> kappa_errors;
  std::array<int, failure_names.size()> failures{}, searched{};
  for (const PairLine& l : lines) {
    fmt::print("{}", l.text);
    if (!l.has_truth) continue;
    ++n;
    ++failures[static_cast<int>(l.failure)];
    searched[static_cast<int>(l.failure)] += !l.chosen_right && l.truth_verifies_better;
    shortlisted_right += l.right_shortlisted;
    exists += l.exists;
    chosen += l.chosen_right;
    paper += l.paper_right;
    kappa_errors.push_back(l.kappa_error);
  }
  std::sort(kappa_errors.begin(), kappa_errors.end());
  fmt::print(
      "\n{} pairs: right sparse candidate exists {}, chosen dense map right {}, paper's "
      "dense map right {}; kappa error median {:.3f}\n",
      n, exists, chosen, paper, kappa_errors.empty() ? NAN : kappa_errors[kappa_errors.size() / 2]);
  fmt::print("a right orientation-preserving map among the shortlisted candidates: {}\n",
             shortlisted_right);
  const int search_failures = std::accumulate(searched.begin(), searched.end(), 0);
  fmt::print(
      "wrong choices: {} where the true map verifies better (the search missed it), {} where "
      "the chosen verifies at least as well (the score prefers a wrong map)\n",
      search_failures, n - chosen - search_failures);
  fmt::print("chosen maps by kind:");
  for (std::size_t f = 0; f < failure_names.size(); ++f)
    if (failures[f])
      fmt::print(" {} {}{};", failure_names[f], failures[f],
                 f == 0 ? std::string() : fmt::format(" ({} search)", searched[f]));
  fmt::print("\n");
}
