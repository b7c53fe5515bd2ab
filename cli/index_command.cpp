// `isopart index DB PATH...`: index mesh files and folders into a shape database,
// incrementally and in parallel, with a progress line on a terminal and a summary.
#include <fmt/core.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "index_run.hpp"
#include "input_report.hpp"
#include "match_options.hpp"
#include "progress_line.hpp"
#include "rank_world.hpp"
#include "report_format.hpp"
#include "sharded_index.hpp"
#include "sharded_wire.hpp"
#include "store.hpp"

namespace isopart {
// A file's stage times in the summary JSON: {hash, load, describe, write}.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(StageSeconds, hash, load, describe, write)
}  // namespace isopart

namespace {

using isopart::FileOutcome;
using isopart::FileStatus;
using isopart::IndexProgress;
using isopart::IndexSummary;

struct IndexCommandOptions {
  std::string database;
  std::vector<std::string> paths;
  std::string label;
  bool has_label = false;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool force = false;
  bool include_partial_scans = false;
  bool allow_outside_paths = false;
  bool json = false;
  bool quiet = false;
  std::string backend = isopart::to_string(isopart::DescriptorParams{}.backend);
  isopart::DescriptorParams params;
  std::string shards;   // a sharded collection's folder instead of DB
  int shard_count = 8;  // when the sharded collection is created
  int ranks = 1;        // processes that indexed it (mpirun's ranks)
};

// Set by SIGINT/SIGTERM: no new file is started, finished ones are written. A second
// signal ends the process at once (the database stays consistent either way).
std::atomic<bool> stop_requested{false};

extern "C" void request_stop(int signal_number) {
  if (stop_requested.exchange(true)) {
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
  }
}

// Installs request_stop for SIGINT and SIGTERM while alive.
class StopOnSignal {
 public:
  StopOnSignal() {
    stop_requested = false;
    struct sigaction action {};
    action.sa_handler = request_stop;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_interrupt_);
    sigaction(SIGTERM, &action, &previous_terminate_);
  }
  ~StopOnSignal() {
    sigaction(SIGINT, &previous_interrupt_, nullptr);
    sigaction(SIGTERM, &previous_terminate_, nullptr);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

 private:
  struct sigaction previous_interrupt_ {};
  struct sigaction previous_terminate_ {};
};

// Messages and the progress line on stderr; the line is redrawn below each message.
class Reporter {
 public:
  Reporter(bool show_progress, bool show_notes)
      : show_progress_(show_progress), show_notes_(show_notes) {}

  void failure(const FileOutcome& outcome) {
    if (outcome.status == FileStatus::failed) message(outcome.error);
  }
  void note(std::string_view text) {
    if (show_notes_) message(fmt::format("note: {}", text));
  }
  void progress(const IndexProgress& progress) {
    if (!show_progress_) return;
    const auto now = std::chrono::steady_clock::now();
    if (progress.done < progress.total && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    line_ = isopart::format_progress_line(progress);
    fmt::print(stderr, "\r{}\033[K", line_);
    std::fflush(stderr);
  }
  void finish() {
    if (!line_.empty()) fmt::print(stderr, "\r\033[K");
    line_.clear();
  }

 private:
  void message(std::string_view text) {
    if (!line_.empty()) fmt::print(stderr, "\r\033[K");
    fmt::print(stderr, "{}\n", text);
    if (!line_.empty()) fmt::print(stderr, "{}", line_);
    std::fflush(stderr);
  }

  bool show_progress_;
  bool show_notes_;
  std::string line_;
  std::chrono::steady_clock::time_point last_draw_{};
};

double per_second(double count, double seconds) {
  return seconds > 0 ? count / seconds : 0.0;
}

nlohmann::json summary_json(const IndexSummary& summary, const IndexCommandOptions& options) {
  nlohmann::json files = nlohmann::json::array(), failures = nlohmann::json::array();
  for (const FileOutcome& file : summary.files) {
    nlohmann::json entry = {{"file", file.path}, {"status", isopart::to_string(file.status)}};
    if (file.status == FileStatus::failed) {
      entry["error"] = file.error;
      failures.push_back({{"file", file.path}, {"error", file.error}});
    } else {
      entry["name"] = file.name;
    }
    if (file.status == FileStatus::indexed) {
      entry["vertices"] = file.vertices;
      entry["samples"] = file.samples;
      entry["seconds"] = file.seconds;
      if (file.input.load.file_vertices > 0) entry["input"] = isopart_cli::input_json(file.input);
    }
    files.push_back(std::move(entry));
  }
  return {{"database", options.database},
          {"total", summary.total},
          {"indexed", summary.indexed},
          {"skipped", summary.skipped},
          {"failed", summary.failed},
          {"not_started", summary.not_started},
          {"interrupted", summary.interrupted},
          {"threads", options.jobs},
          {"ranks", options.ranks},
          {"seconds", summary.seconds},
          {"shapes_per_second", per_second(summary.indexed, summary.seconds)},
          {"vertices_per_second", per_second(double(summary.vertices_indexed), summary.seconds)},
          {"stage_seconds", summary.stage_totals},
          {"failures", failures},
          {"files", files}};
}

void print_summary(const IndexSummary& summary, const IndexCommandOptions& options) {
  fmt::print("indexed {}, skipped {}, failed {} of {} files in {:.1f} s", summary.indexed,
             summary.skipped, summary.failed, summary.total, summary.seconds);
  if (summary.indexed > 0)
    fmt::print(": {:.2f} shapes/s, {:.0f} vertices/s (-j{})",
               per_second(summary.indexed, summary.seconds),
               per_second(double(summary.vertices_indexed), summary.seconds), options.jobs);
  fmt::print("\n");
  const isopart::StageSeconds& s = summary.stage_totals;
  if (summary.indexed > 0)
    fmt::print(
        "stages, summed over files: hash {:.2f} s, load {:.2f} s, describe {:.2f} s, "
        "write {:.2f} s\n",
        s.hash, s.load, s.describe, s.write);
  if (summary.interrupted)
    fmt::print("interrupted: {} files not started; the same command completes the set\n",
               summary.not_started);
}

// Failures, notes and progress go to the reporter.
isopart::IndexCallbacks reporter_callbacks(Reporter& reporter) {
  isopart::IndexCallbacks callbacks;
  callbacks.on_file = [&reporter](const FileOutcome& outcome) { reporter.failure(outcome); };
  callbacks.on_note = [&reporter](std::string_view text) { reporter.note(text); };
  callbacks.on_progress = [&reporter](const IndexProgress& progress) {
    reporter.progress(progress);
  };
  return callbacks;
}

isopart::IndexOptions index_options_of(const IndexCommandOptions& options) {
  isopart::IndexOptions index_options;
  index_options.params = options.params;
  index_options.threads = options.jobs;
  index_options.force = options.force;
  index_options.include_partial_scans = options.include_partial_scans;
  index_options.allow_outside_paths = options.allow_outside_paths;
  index_options.stop = &stop_requested;
  return index_options;
}

// Notes and failures go to stderr unless --json or --quiet; the progress line too when
// stderr is a terminal and this process may draw it (`may_draw`: not one rank of many).
Reporter reporter_of(const IndexCommandOptions& options, bool may_draw) {
  const bool talk = !options.json && !options.quiet;
  return Reporter(talk && may_draw && isatty(STDERR_FILENO) == 1, talk);
}

std::optional<std::string> label_of(const IndexCommandOptions& options) {
  return options.has_label ? std::optional<std::string>(options.label) : std::nullopt;
}

void run_index(IndexCommandOptions& options) {
  options.params.backend = isopart::parse_geodesic_backend(options.backend);
  std::optional<isopart::Store> open_store = isopart::Store::open(options.database);
  isopart::Store& store = *open_store;

  Reporter reporter = reporter_of(options, true);
  const isopart::IndexCallbacks callbacks = reporter_callbacks(reporter);
  const isopart::IndexOptions index_options = index_options_of(options);
  const std::optional<std::string> label = label_of(options);

  IndexSummary summary;
  {
    StopOnSignal stop_on_signal;
    summary = isopart::index_paths(store, options.paths, label, index_options, callbacks);
  }
  reporter.finish();
  if (summary.total == 0) fmt::print(stderr, "isopart: no mesh files found in the given paths\n");
  if (options.json)
    isopart_cli::print_json(summary_json(summary, options));
  else
    print_summary(summary, options);
  if (summary.workers_abandoned) {
    // Workers still inside a file were left running: close the database and end now,
    // without waiting for them or running exit-time destructors under them.
    open_store.reset();
    std::fflush(stdout);
    std::fflush(stderr);
    std::_Exit(130);
  }
  if (summary.interrupted) throw ExitStatus{130};
  if (summary.failed > 0) throw ExitStatus{1};
}

// Every rank's summary summed at rank 0 (seconds: the slowest rank's), then known to all.
IndexSummary combined_summary(isopart::RankGroup& group, const IndexSummary& mine) {
  isopart::WireWriter out;
  for (long long v : {mine.total, mine.indexed, mine.skipped, mine.failed, mine.not_started})
    out.put_int(v);
  out.put_int(mine.vertices_indexed);
  out.put_int(mine.workers_abandoned ? 1 : 0);
  for (double v : {mine.seconds, mine.stage_totals.hash, mine.stage_totals.load,
                   mine.stage_totals.describe, mine.stage_totals.write})
    out.put_double(v);
  out.put_int(static_cast<std::int64_t>(mine.files.size()));
  for (const FileOutcome& file : mine.files) {
    out.put_string(file.path);
    out.put_string(file.name);
    out.put_int(static_cast<int>(file.status));
    out.put_string(file.error);
    out.put_int(file.vertices);
    out.put_int(file.samples);
    for (double v :
         {file.seconds.hash, file.seconds.load, file.seconds.describe, file.seconds.write})
      out.put_double(v);
  }
  IndexSummary all;
  isopart::WireWriter sum;
  for (const isopart::Message& message : group.gather(out.message(), 0)) {
    isopart::WireReader in(message);
    all.total += static_cast<int>(in.get_int());
    all.indexed += static_cast<int>(in.get_int());
    all.skipped += static_cast<int>(in.get_int());
    all.failed += static_cast<int>(in.get_int());
    all.not_started += static_cast<int>(in.get_int());
    all.vertices_indexed += in.get_int();
    all.workers_abandoned = all.workers_abandoned || in.get_int() != 0;
    all.seconds = std::max(all.seconds, in.get_double());
    all.stage_totals.hash += in.get_double();
    all.stage_totals.load += in.get_double();
    all.stage_totals.describe += in.get_double();
    all.stage_totals.write += in.get_double();
    const std::int64_t files = in.get_int();
    for (std::int64_t f = 0; f < files; ++f) {
      FileOutcome& file = all.files.emplace_back();
      file.path = in.get_string();
      file.name = in.get_string();
      file.status = static_cast<FileStatus>(in.get_int());
      file.error = in.get_string();
      file.vertices = static_cast<int>(in.get_int());
      file.samples = static_cast<int>(in.get_int());
      file.seconds = {in.get_double(), in.get_double(), in.get_double(), in.get_double()};
    }
  }
  // Only what every rank needs to end alike travels back.
  for (long long v : {all.total, all.failed, all.not_started}) sum.put_int(v);
  sum.put_int(all.workers_abandoned ? 1 : 0);
  group.broadcast(sum.message(), 0);
  if (group.rank() != 0) {
    isopart::WireReader in(sum.message());
    all.total = static_cast<int>(in.get_int());
    all.failed = static_cast<int>(in.get_int());
    all.not_started = static_cast<int>(in.get_int());
    all.workers_abandoned = in.get_int() != 0;
  }
  all.interrupted = all.not_started > 0;
  return all;
}

// `isopart index --shards DIR PATH...`: this rank's share of the shards (all of them when
// alone); rank 0 creates or checks the collection first.
void sharded_index_on_rank(IndexCommandOptions& options, isopart::RankGroup& group) {
  std::optional<std::string> failure;
  isopart::ShardManifest manifest;
  if (group.rank() == 0) {
    try {
      manifest = isopart::create_or_open_sharded_collection(options.shards, options.params,
                                                            options.shard_count);
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  isopart::agree(group, failure);
  if (group.rank() != 0) {
    try {
      manifest = isopart::read_shard_manifest(options.shards);
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  isopart::agree(group, failure);

  const bool alone = group.size() == 1;
  Reporter reporter = reporter_of(options, alone);
  const isopart::IndexCallbacks callbacks = reporter_callbacks(reporter);
  const isopart::IndexOptions index_options = index_options_of(options);
  const std::optional<std::string> label = label_of(options);

  IndexSummary mine;
  {
    StopOnSignal stop_on_signal;
    mine = isopart::index_sharded(options.shards, manifest, options.paths, label, index_options,
                                  {group.rank(), group.size()}, callbacks);
  }
  reporter.finish();
  const IndexSummary summary = alone ? mine : combined_summary(group, mine);
  options.database = options.shards;
  options.ranks = group.size();
  if (group.rank() == 0) {
    if (summary.total == 0) fmt::print(stderr, "isopart: no mesh files found in the given paths\n");
    if (options.json)
      isopart_cli::print_json(summary_json(summary, options));
    else
      print_summary(summary, options);
  }
  if (summary.workers_abandoned) {
    std::fflush(stdout);
    std::fflush(stderr);
    std::_Exit(130);
  }
  if (summary.interrupted) throw ExitStatus{130};
  if (summary.failed > 0) throw ExitStatus{1};
}

void run_sharded_index(IndexCommandOptions& options) {
  options.params.backend = isopart::parse_geodesic_backend(options.backend);
  const std::unique_ptr<isopart::RankGroup> group = isopart_cli::join_rank_world();
  isopart_cli::run_on_ranks(*group, [&] { sharded_index_on_rank(options, *group); });
}

}  // namespace

void add_index_command(CLI::App& app) {
  auto options = std::make_shared<IndexCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "index", "Index mesh files and folders (recursively) into a shape database");
  // Both positionals are checked in the callback: with --shards there is no DB.
  cmd->add_option("DB", options->database, "database file (created if missing)");
  cmd->add_option("PATH", options->paths, "mesh files (.off .obj .ply .stl) and folders");
  cmd->add_option("--shards", options->shards,
                  "index into this sharded collection's folder instead of DB (created if "
                  "missing; under mpirun each rank indexes its share of the shards)");
  cmd->add_option("--shard-count", options->shard_count,
                  "shards of a sharded collection created by this run")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  isopart_cli::add_threads_option(*cmd, "-j,--jobs", options->jobs, "files described in parallel")
      ->capture_default_str();
  cmd->add_flag(
      "--force", options->force,
      "recompute every file, changed or not, and replace shapes indexed from other files");
  cmd->add_flag("--allow-outside-paths", options->allow_outside_paths,
                "index manifest entries that resolve outside their manifest's folder (a "
                "\"../\" path, an absolute path, a link out of it); refused otherwise");
  cmd->add_flag("--partials", options->include_partial_scans,
                "also index the partial scans (queries) a manifest lists");
  CLI::Option* label =
      cmd->add_option("--label", options->label, "class label of every file (overrides manifests)");
  cmd->add_flag("--json", options->json, "no progress; print the summary as one JSON object");
  cmd->add_flag("-q,--quiet", options->quiet, "no progress line and no notes");
  cmd->add_option("--geodesics", options->backend, "geodesic backend: heat or dijkstra")
      ->check(CLI::IsMember({"heat", "dijkstra"}))
      ->capture_default_str();
  cmd->add_option("--base-vertices", options->params.base_vertices,
                  "sources of the integral geodesic estimate")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-samples", options->params.max_samples,
                  "cap on the farthest-point sequence length U")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--radius-factor", options->params.dense_radius_factor,
                  "dense radius r = f sqrt(A/pi)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--sampling-margin", options->params.sampling_margin, "sample down to margin * r")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->callback([options, label] {
    options->has_label = label->count() > 0;
    if (!options->shards.empty()) {
      if (!options->database.empty())
        options->paths.insert(options->paths.begin(), options->database);
      if (options->paths.empty()) throw CLI::RequiredError("PATH");
      run_sharded_index(*options);
      return;
    }
    if (options->database.empty()) throw CLI::RequiredError("DB");
    if (options->paths.empty()) throw CLI::RequiredError("PATH");
    run_index(*options);
  });
}
