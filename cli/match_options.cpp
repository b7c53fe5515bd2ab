#include "match_options.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <charconv>
#include <string>

#include "worker_threads.hpp"

namespace isopart_cli {

CLI::Option* add_threads_option(CLI::App& command, const std::string& name, int& threads,
                                const std::string& what) {
  const int most = isopart::max_worker_threads();
  const auto clamp = [most](std::string value) {
    long long count = 0;
    const char* end = value.data() + value.size();
    const auto [stop, error] = std::from_chars(value.data(), end, count);
    if (stop != end || value.empty()) return value;  // not a count: the check says so
    if (error == std::errc::result_out_of_range) count = value[0] == '-' ? -1 : most;
    if (count > most) count = most;
    return std::to_string(count);
  };
  return command
      .add_option(
          name, threads,
          fmt::format("{} (at most {}: four per core, at most 256; more are clamped)", what, most))
      ->check(CLI::PositiveNumber)
      ->transform(clamp);
}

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
      ->check(CLI::Range(1, isopart::max_candidates));
  command.add_option("--measure", options.measure, "search measure: d1 (eq. 1) or d2 (eq. 4)")
      ->check(CLI::IsMember({"d1", "d2"}))
      ->capture_default_str();
  command.add_flag("--paper", options.paper,
                   "the paper's pipeline: N = 10, K = 5, dense maps chosen by least D^_iso "
                   "(eq. 7), no refinement, verification or orientation step");
  command
      .add_option("--scan-scale-quantile", options.scan_scale_quantile,
                  "weight share at which a scan's kappa is fitted to its inliers' geodesic "
                  "ratios (default " +
                      fmt::format("{}", isopart::RefinementParams{}.scan_scale_quantile) +
                      ", the weighted median; higher trusts the least detoured pairs)")
      ->check(CLI::Range(0.05, 0.95));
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
  choices.scan_scale_quantile = options.scan_scale_quantile;
  return choices;
}

isopart::MatchParams match_params(const MatchOptions& options, int target_samples) {
  return isopart::match_params(match_choices(options), target_samples);
}

void require_at_least(const std::string& name, long long value, long long least) {
  if (value < least)
    throw CLI::ValidationError(name + " must be at least " + std::to_string(least) + ", not " +
                               std::to_string(value));
}

}  // namespace isopart_cli
