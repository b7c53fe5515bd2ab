// The indexing run: workers hash, load and describe files; this thread writes the
// finished records in batched transactions and reports (contract in index_run.hpp).
#include "index_run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "content_hash.hpp"
#include "mesh_io.hpp"
#include "worker_threads.hpp"

namespace isopart {
namespace {

using Clock = std::chrono::steady_clock;

// Shapes per write transaction at most: batching amortises commits, the cap bounds
// what an interruption can roll back.
constexpr std::size_t max_batch = 32;
// How often the writer wakes without a result, to see a stop request (set by a signal
// handler, which cannot wake it); progress without a result is reported less often.
constexpr auto poll_interval = std::chrono::milliseconds(25);
constexpr auto progress_interval = std::chrono::milliseconds(200);
// After a stop request, how long files already being described may take to finish. With
// the poll, the writes of those files and closing the database, a stop stays well within a
// second on a loaded machine (measured by scripts/kill-audit).
constexpr auto stop_grace = std::chrono::milliseconds(250);

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What a worker hands to the writer for one file.
struct WorkResult {
  FileOutcome outcome;
  std::optional<StoredShape> shape;             // to be written (indexed)
  std::optional<ShapeMetadataUpdate> metadata;  // skipped, but label or path changed
  std::vector<std::string> notes;
};

using FingerprintMap = std::map<std::string, ShapeFingerprint, std::less<>>;

std::optional<ShapeMetadataUpdate> metadata_change(const IndexEntry& entry,
                                                   const ShapeFingerprint& stored) {
  const bool relabel = entry.label && *entry.label != stored.label;
  if (!relabel && entry.absolute_path == stored.source_path) return std::nullopt;
  ShapeMetadataUpdate update;
  update.name = entry.name;
  if (relabel) update.label = entry.label;
  update.source_path = entry.absolute_path;
  return update;
}

WorkResult process_entry(const IndexEntry& entry, const FingerprintMap& stored,
                         const IndexOptions& options) {
  WorkResult result;
  FileOutcome& outcome = result.outcome;
  outcome.path = entry.path;
  outcome.name = entry.name;
  try {
    auto start = Clock::now();
    const FileHash hash = hash_file(entry.path);
    outcome.seconds.hash = seconds_since(start);

    const auto previous = stored.find(entry.name);
    if (previous != stored.end()) {
      const ShapeFingerprint& old = previous->second;
      const bool unchanged = old.content_hash == hash.hash && old.params == options.params &&
                             old.algorithm_version == descriptor_algorithm_version;
      if (unchanged && !options.force) {
        outcome.status = FileStatus::skipped;
        result.metadata = metadata_change(entry, old);
        return result;
      }
      if (old.source_path != entry.absolute_path && !options.force)
        throw std::runtime_error(
            fmt::format("'{}' is indexed from {}, another file; --force replaces it", entry.name,
                        old.source_path));
    }

    start = Clock::now();
    LoadedMesh loaded = load_mesh(entry.path);
    outcome.seconds.load = seconds_since(start);

    start = Clock::now();
    StoredShape shape;
    shape.descriptor = describe_shape(loaded.mesh, options.params);
    outcome.seconds.describe = seconds_since(start);
    outcome.input = input_changes(loaded, shape.descriptor.measured_vertex_count);
    if (outcome.input.changed())
      result.notes.push_back(fmt::format("{}: {}", entry.path, input_changes_text(outcome.input)));

    shape.name = entry.name;
    // A file without a label given keeps its stored one, if any.
    shape.label = entry.label ? *entry.label
                              : (previous != stored.end() ? previous->second.label : std::string());
    shape.source_path = entry.absolute_path;
    shape.content_hash = hash.hash;
    shape.file_size = hash.size;
    outcome.vertices = shape.descriptor.vertex_count;
    outcome.samples = shape.descriptor.samples.size();
    outcome.status = FileStatus::indexed;
    result.shape = std::move(shape);
  } catch (const MeshError& e) {
    outcome.status = FileStatus::failed;
    outcome.error = e.what();  // already "PATH: reason"
  } catch (const std::exception& e) {
    outcome.status = FileStatus::failed;
    const std::string_view message = e.what();
    outcome.error = message.starts_with(entry.path) ? std::string(message)
                                                    : fmt::format("{}: {}", entry.path, message);
  }
  return result;
}

// The writer's side: commits a batch, then accounts for and reports each file.
class BatchWriter {
 public:
  BatchWriter(Store& store, const IndexCallbacks& callbacks, IndexSummary& summary)
      : store_(store), callbacks_(callbacks), summary_(summary) {}

  void write(std::vector<WorkResult>& batch) {
    std::vector<StoredShape> shapes;
    std::vector<ShapeMetadataUpdate> updates;
    std::vector<WorkResult*> owners;  // of each shape, in order
    for (WorkResult& result : batch) {
      if (result.shape) {
        shapes.push_back(std::move(*result.shape));
        owners.push_back(&result);
      }
      if (result.metadata) updates.push_back(std::move(*result.metadata));
    }
    const auto start = Clock::now();
    if (!shapes.empty() || !updates.empty()) {
      try {
        store_.put_batch(shapes, updates);
      } catch (const StoreError&) {
        write_one_by_one(shapes, updates, owners);
      }
    }
    const double share = shapes.empty() ? 0.0 : seconds_since(start) / shapes.size();
    for (WorkResult* owner : owners) owner->outcome.seconds.write = share;
    for (WorkResult& result : batch) account(result);
  }

 private:
  // After a failed batch: each record alone, so that one bad record fails alone.
  void write_one_by_one(const std::vector<StoredShape>& shapes,
                        const std::vector<ShapeMetadataUpdate>& updates,
                        const std::vector<WorkResult*>& owners) {
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      try {
        store_.put(shapes[i]);
      } catch (const StoreError& e) {
        owners[i]->outcome.status = FileStatus::failed;
        owners[i]->outcome.error =
            fmt::format("{}: not stored: {}", owners[i]->outcome.path, e.what());
      }
    }
    for (const ShapeMetadataUpdate& update : updates) {
      try {
        store_.put_batch({}, std::span(&update, 1));
      } catch (const StoreError& e) {
        if (callbacks_.on_note) callbacks_.on_note(e.what());
      }
    }
  }

  void account(WorkResult& result) {
    FileOutcome& outcome = result.outcome;
    if (callbacks_.on_note)
      for (const std::string& note : result.notes) callbacks_.on_note(note);
    switch (outcome.status) {
      case FileStatus::indexed:
        ++summary_.indexed;
        summary_.vertices_indexed += outcome.vertices;
        break;
      case FileStatus::skipped:
        ++summary_.skipped;
        break;
      case FileStatus::failed:
        ++summary_.failed;
        break;
    }
    summary_.stage_totals.hash += outcome.seconds.hash;
    summary_.stage_totals.load += outcome.seconds.load;
    summary_.stage_totals.describe += outcome.seconds.describe;
    summary_.stage_totals.write += outcome.seconds.write;
    if (callbacks_.on_file) callbacks_.on_file(outcome);
    summary_.files.push_back(std::move(outcome));
  }

  Store& store_;
  const IndexCallbacks& callbacks_;
  IndexSummary& summary_;
};

// Results travelling from the workers to the writer.
struct ResultQueue {
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<WorkResult> results;
  int running_workers = 0;
};

}  // namespace

std::string_view to_string(FileStatus status) {
  switch (status) {
    case FileStatus::indexed:
      return "indexed";
    case FileStatus::skipped:
      return "skipped";
    case FileStatus::failed:
      return "failed";
  }
  return "failed";
}

IndexSummary index_entries(Store& store, std::span<const IndexEntry> entries,
                           const IndexOptions& options, const IndexCallbacks& callbacks) {
  const auto start = Clock::now();
  IndexSummary summary;
  summary.total = static_cast<int>(entries.size());

  // What the workers read and write lives as long as the last of them: after a stop, a
  // worker still inside one long file is abandoned rather than waited for.
  struct SharedWork {
    std::vector<IndexEntry> entries;
    FingerprintMap stored;
    IndexOptions options;
    ResultQueue queue;
    std::atomic<std::size_t> next{0};
  };
  const auto shared = std::make_shared<SharedWork>();
  shared->entries.assign(entries.begin(), entries.end());
  shared->options = options;
  for (ShapeFingerprint& fingerprint : store.fingerprints())
    shared->stored.emplace(fingerprint.name, std::move(fingerprint));

  ResultQueue& queue = shared->queue;
  const int threads = std::min(worker_count(options.threads), std::max(1, summary.total));
  queue.running_workers = threads;
  auto stopped = [stop = options.stop] { return stop && stop->load(); };
  auto work = [shared, stopped] {
    while (!stopped()) {
      const std::size_t i = shared->next.fetch_add(1);
      if (i >= shared->entries.size()) break;
      WorkResult result = process_entry(shared->entries[i], shared->stored, shared->options);
      std::lock_guard lock(shared->queue.mutex);
      shared->queue.results.push_back(std::move(result));
      shared->queue.ready.notify_one();
    }
    std::lock_guard lock(shared->queue.mutex);
    --shared->queue.running_workers;
    shared->queue.ready.notify_one();
  };
  WorkerThreads workers(threads, work);
  if (workers.started() < threads) {  // the system refused some: go on with the others
    std::lock_guard lock(queue.mutex);
    queue.running_workers -= threads - workers.started();
  }
  if (workers.started() == 0)
    throw std::runtime_error("cannot start a worker thread (out of memory or a process limit)");

  BatchWriter writer(store, callbacks, summary);
  int done = 0;
  std::optional<Clock::time_point> stop_seen;
  Clock::time_point last_progress = start;
  while (true) {
    std::vector<WorkResult> batch;
    bool finished = false;
    {
      std::unique_lock lock(queue.mutex);
      queue.ready.wait_for(lock, poll_interval,
                           [&] { return !queue.results.empty() || queue.running_workers == 0; });
      while (!queue.results.empty() && batch.size() < max_batch) {
        batch.push_back(std::move(queue.results.front()));
        queue.results.pop_front();
      }
      finished = batch.empty() && queue.results.empty() && queue.running_workers == 0;
    }
    if (finished) break;
    if (!batch.empty()) writer.write(batch);
    done += static_cast<int>(batch.size());
    if (callbacks.on_progress &&
        (!batch.empty() || Clock::now() - last_progress >= progress_interval)) {
      last_progress = Clock::now();
      callbacks.on_progress({done, summary.total, seconds_since(start)});
    }
    if (stopped() && batch.empty()) {
      if (!stop_seen) stop_seen = Clock::now();
      if (Clock::now() - *stop_seen > stop_grace) {
        summary.workers_abandoned = true;
        break;
      }
    }
  }
  if (summary.workers_abandoned)
    workers.detach();
  else
    workers.join();

  summary.not_started = summary.total - done;
  summary.interrupted = summary.not_started > 0;
  summary.seconds = seconds_since(start);
  return summary;
}

IndexSummary index_paths(Store& store, std::span<const std::string> paths,
                         const std::optional<std::string>& label, const IndexOptions& options,
                         const IndexCallbacks& callbacks) {
  const auto start = Clock::now();
  const Discovery discovery = discover_mesh_files(
      paths, label, {options.include_partial_scans, options.allow_outside_paths});
  if (callbacks.on_note)
    for (const std::string& note : discovery.notes) callbacks.on_note(note);
  std::vector<FileOutcome> discovery_failures;
  for (const std::string& error : discovery.errors) {
    FileOutcome& outcome = discovery_failures.emplace_back();
    outcome.path = error.substr(0, error.find(": "));
    outcome.status = FileStatus::failed;
    outcome.error = error;
    if (callbacks.on_file) callbacks.on_file(outcome);
  }

  IndexSummary summary = index_entries(store, discovery.entries, options, callbacks);
  summary.total += static_cast<int>(discovery_failures.size());
  summary.failed += static_cast<int>(discovery_failures.size());
  summary.files.insert(summary.files.begin(), discovery_failures.begin(), discovery_failures.end());
  summary.seconds = seconds_since(start);

  record_run(store, summary, options, callbacks);
  return summary;
}

void record_run(Store& store, const IndexSummary& summary, const IndexOptions& options,
                const IndexCallbacks& callbacks) {
  IndexRunRecord run;
  run.indexed = summary.indexed;
  run.skipped = summary.skipped;
  run.failed = summary.failed;
  run.interrupted = summary.interrupted;
  run.seconds = summary.seconds;
  run.threads = options.threads;
  try {
    store.record_run(run);
  } catch (const StoreError& e) {
    if (callbacks.on_note) callbacks.on_note(fmt::format("run not recorded: {}", e.what()));
  }
}

}  // namespace isopart
