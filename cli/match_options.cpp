#include "match_options.hpp"

#include <string>

namespace isopart_cli {

void add_match_options(CLI::App& command, MatchOptions& options) {
  command.add_option("-M,--source-samples", options.m, "query samples matched (M)")
      ->check(CLI::Range(3, 8))
      ->capture_default_str();
  command
      .add_option("-N,--extremities", options.n,
                  "stored extremities matched into (N; default " +
                      std::to_string(isopart::stored_extremity_count) + ", the paper's " +
                      std::to_string(isopart::paper_target_extremities) + " with --paper)")
      ->check(CLI::Range(3, isopart::stored_extremity_count));
  command
      .add_option("-K,--candidates", options.k,
                  "sparse candidates densified (K; default " +
                      std::to_string(isopart::MatchParams{}.candidates) + ", the paper's " +
                      std::to_string(isopart::paper_candidates) + " with --paper)")
      ->check(CLI::Range(1, 1000));
  command.add_option("--measure", options.measure, "search measure: d1 (eq. 1) or d2 (eq. 4)")
      ->check(CLI::IsMember({"d1", "d2"}))
      ->capture_default_str();
  command.add_flag("--paper", options.paper,
                   "the paper's pipeline: N = 10, K = 5, dense maps chosen by least D^_iso "
                   "(eq. 7), no refinement, verification or orientation step");
  command.add_flag("--no-verify", options.no_verify,
                   "isopart's N, K and orientation step, but one dense map per candidate "
                   "chosen by least D^_iso (no refinement or verification)");
}

isopart::MatchChoices match_choices(const MatchOptions& options) {
  isopart::MatchChoices choices;
  choices.source_samples = options.m;
  choices.target_extremities = options.n;
  choices.candidates = options.k;
  choices.measure = isopart::parse_distortion_measure(options.measure);
  choices.paper = options.paper;
  choices.verify = !options.no_verify;
  return choices;
}

isopart::MatchParams match_params(const MatchOptions& options, int target_samples) {
  return isopart::match_params(match_choices(options), target_samples);
}

}  // namespace isopart_cli
