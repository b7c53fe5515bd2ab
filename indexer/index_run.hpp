// An indexing run: mesh files -> stored shape records. Incremental (a file whose content
// hash, parameters and algorithm version match its stored record is skipped), parallel
// across files (descriptors computed on `threads` workers), one writer (this thread)
// committing finished shapes in batched transactions. A file that fails is reported and
// the run goes on.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "input_changes.hpp"
#include "mesh_discovery.hpp"
#include "shape_descriptor.hpp"
#include "store.hpp"

namespace isopart {

struct IndexOptions {
  DescriptorParams params;
  // Workers, at most max_worker_threads() (engine/worker_threads.hpp).
  int threads = 1;
  // Recompute every file, unchanged or not, and let a file replace a shape indexed from
  // another file (without it such a file fails, saying so).
  bool force = false;
  bool include_partial_scans = false;  // also the "partial" entries of manifests
  bool allow_outside_paths = false;    // manifest entries outside their folder (DiscoveryRules)
  // When set (e.g. by a signal handler) no new file is started; the run then ends with
  // what was finished written, within about half a second (files still being described
  // are abandoned).
  const std::atomic<bool>* stop = nullptr;
};

enum class FileStatus { indexed, skipped, failed };
std::string_view to_string(FileStatus status);

struct StageSeconds {
  double hash = 0;
  double load = 0;
  double describe = 0;  // geodesic setup and farthest-point sampling
  double write = 0;     // the file's share of its batch's transaction
  double total() const { return hash + load + describe + write; }
};

struct FileOutcome {
  std::string path;
  std::string name;
  FileStatus status = FileStatus::failed;
  std::string error;  // "PATH: reason" when failed
  int vertices = 0;
  int samples = 0;
  InputChanges input;  // what the file became, for indexed files
  StageSeconds seconds;
};

struct IndexProgress {
  int done = 0;
  int total = 0;
  double elapsed_seconds = 0;
};

struct IndexCallbacks {
  std::function<void(const FileOutcome&)> on_file;        // after the file's record is committed
  std::function<void(std::string_view)> on_note;          // e.g. "kept the largest component"
  std::function<void(const IndexProgress&)> on_progress;  // at least every 0.2 s
};

struct IndexSummary {
  int total = 0;
  int indexed = 0;
  int skipped = 0;
  int failed = 0;
  int not_started = 0;  // left when stopped
  bool interrupted = false;
  // Stopped while workers were still inside files: they were left running (detached), so
  // the process should end soon after reporting (the database is consistent).
  bool workers_abandoned = false;
  double seconds = 0;
  std::int64_t vertices_indexed = 0;
  StageSeconds stage_totals;  // summed over files (so over threads)
  std::vector<FileOutcome> files;
};

// Discovery (see mesh_discovery.hpp), then index_entries; discovery errors count as
// failed files. Records the run in the store.
IndexSummary index_paths(Store& store, std::span<const std::string> paths,
                         const std::optional<std::string>& label, const IndexOptions& options,
                         const IndexCallbacks& callbacks = {});

IndexSummary index_entries(Store& store, std::span<const IndexEntry> entries,
                           const IndexOptions& options, const IndexCallbacks& callbacks = {});

// The run's counts and time in the store's run log; a failure to record is a note, not an
// error (the shapes are committed already).
void record_run(Store& store, const IndexSummary& summary, const IndexOptions& options,
                const IndexCallbacks& callbacks);

}  // namespace isopart
