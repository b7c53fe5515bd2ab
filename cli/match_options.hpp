// The matcher's options, registered once for `match`, `query` and `bench`: -M, -N, -K,
// --measure, --paper, --no-verify, with their ranges checked in one place.
#pragma once

#include <CLI/CLI.hpp>
#include <limits>
#include <string>

#include "match.hpp"
#include "pair_matching.hpp"

namespace isopart_cli {

struct MatchOptions {
  int m = isopart::MatchParams{}.source_samples;
  int n = 0;  // 0: the default N (the paper's 10 with --paper)
  int k = 0;  // 0: the default K (the paper's 5 with --paper)
  std::string measure = "d1";
  bool paper = false;      // the paper's pipeline: N = 10, K = 5, least D̂_iso
  bool no_verify = false;  // keep isopart's N, K and orientation step, choose by D̂_iso
  double scan_scale_quantile = std::numeric_limits<double>::quiet_NaN();  // NaN: default
};

void add_match_options(CLI::App& command, MatchOptions& options);

// A worker count option (-j): positive, and clamped to isopart::max_worker_threads() (four
// per core, at most 256), as its help says.
CLI::Option* add_threads_option(CLI::App& command, const std::string& name, int& threads,
                                const std::string& what);

// An option's former name, kept for one release: it sets the same value and is hidden from
// --help.
template <typename T>
void add_hidden_alias(CLI::App& command, const std::string& name, T& value) {
  command.add_option(name, value)->group("");
}

// Throws CLI::ValidationError "NAME must be at least LEAST" when `value` is below it.
void require_at_least(const std::string& name, long long value, long long least);

// The options as the engine takes them (pair_matching.hpp).
isopart::MatchChoices match_choices(const MatchOptions& options);

// The engine's parameters for these options (isopart::match_params). `target_samples` > 0
// caps the default N at what a small target has.
isopart::MatchParams match_params(const MatchOptions& options, int target_samples = 0);

}  // namespace isopart_cli
