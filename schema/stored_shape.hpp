// The values the store reads and writes: a full shape record, and the lighter views a
// listing, a ranking scan or an incremental indexer needs.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "shape_descriptor.hpp"

namespace isopart {

// One stored shape: where it came from, and everything a query needs about it.
struct StoredShape {
  std::string name;          // unique in the database
  std::string label;         // class label; empty when none
  std::string source_path;   // absolute path of the indexed file
  std::string content_hash;  // "fnv1a64:" + 16 hex digits over the file bytes
  std::int64_t file_size = 0;
  ShapeDescriptor descriptor;
};

// One line of `isopart list`.
struct ShapeSummary {
  std::string name;
  std::string label;
  std::string source_path;
  std::string indexed_at;  // UTC, ISO 8601
  int vertex_count = 0;
  int face_count = 0;
  int sample_count = 0;
  double area = 0;
};

// What a ranking scan reads per shape: no sample sequence, only the geodesics between
// its first samples (the extremities).
struct ExtremityBlock {
  std::string name;
  std::string label;
  int vertex_count = 0;
  int sample_count = 0;
  double area = 0;
  double max_geodesic = 0;
  double dense_radius_factor = 0;
  Eigen::MatrixXd geodesics;  // n x n, n = min(requested, U); float32 values as doubles
  // Its pair signature (engine/pair_signature.hpp); empty in a database older than version
  // 5 or where it could not be computed.
  std::vector<float> pair_signature;
};

// What decides whether a file must be indexed again.
struct ShapeFingerprint {
  std::string name;
  std::string label;
  std::string source_path;
  std::string content_hash;
  DescriptorParams params;
  int algorithm_version = 0;
};

// Label and source path of a stored shape, changed without recomputing it.
struct ShapeMetadataUpdate {
  std::string name;
  std::optional<std::string> label;  // unchanged when absent; empty clears it
  std::string source_path;
};

// A shape's name and file, as a listing that reads past damaged pages finds them.
struct ShapeListing {
  std::string name;
  std::string source_path;
};

struct ReadableShapes {
  std::vector<ShapeListing> shapes;  // in shape id order
  // One line per stretch of the shape table that cannot be read (its shapes' names lost).
  std::vector<std::string> unreadable;
};

// What `check` found: every problem as one line, and which shapes they concern.
struct StoreCheckReport {
  std::vector<std::string> problems;
  std::vector<std::string> damaged_shapes;  // names whose records cannot be read or are invalid
  int page_problems = 0;                    // findings of SQLite's integrity check
  int shapes_read = 0;                      // shapes whose names could be read
};

struct IndexRunRecord {
  std::string finished_at;  // UTC, ISO 8601 (set by the store when recording)
  int indexed = 0;
  int skipped = 0;
  int failed = 0;
  bool interrupted = false;
  double seconds = 0;
  int threads = 0;
};

struct ParameterSetCount {
  DescriptorParams params;
  int algorithm_version = 0;
  int shapes = 0;
};

struct LabelCount {
  std::string label;  // empty: shapes without a label
  int shapes = 0;
};

struct StoreStats {
  std::string path;
  int schema_version = 0;
  std::string journal_mode;
  int shapes = 0;
  std::int64_t vertices = 0;
  std::int64_t faces = 0;
  std::int64_t samples = 0;
  std::vector<LabelCount> labels;  // by label, unlabelled last
  std::vector<ParameterSetCount> parameter_sets;
  std::int64_t geodesic_bytes = 0;   // U x U matrices
  std::int64_t extremity_bytes = 0;  // E x E blocks
  std::int64_t sample_bytes = 0;     // ids, radii, positions, normals
  std::int64_t surface_bytes = 0;    // surface points (schema version 6)
  std::int64_t file_bytes = 0;       // database file plus its WAL
  std::int64_t free_bytes = 0;       // pages on the free list (reclaimed by VACUUM)
  std::optional<IndexRunRecord> last_run;
};

}  // namespace isopart
