// The shape store over SQLite: opening and migrating, and every read and write of shape
// records (tables in schema/migrations, BLOB layouts in blob_codec.hpp).
#include "store.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "blob_codec.hpp"
#include "migration_functions.hpp"
#include "pair_signature.hpp"
#include "sqlite_connection.hpp"

namespace isopart {
namespace {

constexpr std::int64_t isopart_application_id = 0x49534F50;  // 'ISOP'
// From this version on, geodesic matrices keep one triangle (blob_codec.hpp) and a
// file_vertex_ids equal to vertex_ids is stored empty.
constexpr int triangle_layout_version = 3;
// From this version on, insertion radii, positions and normals are float32.
constexpr int float32_samples_version = 4;

// Columns of a full record, in the order read_shape() expects them (then the surface points).
constexpr std::string_view shape_columns =
    "s.name, s.label, s.source_path, s.content_hash, s.file_size, s.vertex_count, "
    "s.face_count, s.area, s.max_geodesic, s.bbox_min_x, s.bbox_min_y, s.bbox_min_z, "
    "s.bbox_max_x, s.bbox_max_y, s.bbox_max_z, s.geodesic_backend, s.base_vertices, "
    "s.max_samples, s.dense_radius_factor, s.sampling_margin, s.algorithm_version, "
    "s.sample_count, p.vertex_ids, p.file_vertex_ids, p.insertion_radii, p.positions, "
    "p.normals, p.geodesics";

// From this version on, shapes hold their pair signature.
constexpr int pair_signature_version = 5;
// From this version on, shape_samples hold the surface points (surface_points.hpp): the
// positions then the normals, float32.
constexpr int surface_points_version = 6;

// Columns of a ranking scan's row, in the order read_extremities() expects them.
std::string extremity_columns(int schema_version) {
  return fmt::format(
      "s.shape_id, s.name, s.label, s.vertex_count, s.sample_count, s.area, s.max_geodesic, "
      "s.dense_radius_factor, s.extremity_count, s.extremity_geodesics, {}",
      schema_version >= pair_signature_version ? "s.pair_signature" : "NULL");
}

std::string full_record_query(int schema_version, std::string_view tail) {
  return fmt::format("SELECT {}, {} FROM shapes s JOIN shape_samples p USING (shape_id) {}",
                     shape_columns,
                     schema_version >= surface_points_version ? "p.surface_points" : "NULL", tail);
}

DescriptorParams read_params(const SqliteStatement& row, int first, int* algorithm_version,
                             std::string_view owner) {
  DescriptorParams params;
  try {
    params.backend = parse_geodesic_backend(row.column_text(first));
  } catch (const std::invalid_argument& e) {
    throw StoreError(fmt::format("{}: {}", owner, e.what()));
  }
  params.base_vertices = static_cast<int>(row.column_integer(first + 1));
  params.max_samples = static_cast<int>(row.column_integer(first + 2));
  params.dense_radius_factor = row.column_double(first + 3);
  params.sampling_margin = row.column_double(first + 4);
  *algorithm_version = static_cast<int>(row.column_integer(first + 5));
  return params;
}

// A stored geodesic matrix (full or extremity block) of `stored` x `stored`, its top-left
// `block` x `block`, in the layout of `schema_version`.
Eigen::MatrixXd decode_geodesics(std::span<const std::byte> bytes, int stored, int block,
                                 int schema_version, std::string_view what) {
  if (schema_version >= triangle_layout_version)
    return decode_float32_lower_triangle(bytes, stored, block, what);
  return decode_float32_block(bytes, stored, stored, block, what);
}

constexpr std::int64_t max_stored_samples = 1 << 20;

bool all_finite(const std::vector<Eigen::Vector3d>& vectors) {
  return std::all_of(vectors.begin(), vectors.end(), [](const auto& v) { return v.allFinite(); });
}

// Empty when a decoded record is usable: counts positive, ids in range, every value
// finite (distances and radii also non-negative), the box ordered.
std::string record_problem(const ShapeDescriptor& d) {
  if (d.vertex_count <= 0 || d.face_count <= 0)
    return fmt::format("{} vertices and {} faces", d.vertex_count, d.face_count);
  if (!(std::isfinite(d.area) && d.area > 0)) return fmt::format("area {}", d.area);
  if (!(std::isfinite(d.samples.max_geodesic) && d.samples.max_geodesic >= 0))
    return fmt::format("largest geodesic {}", d.samples.max_geodesic);
  for (int k = 0; k < 3; ++k)
    if (!(std::isfinite(d.bounding_box[k]) && std::isfinite(d.bounding_box[k + 3]) &&
          d.bounding_box[k] <= d.bounding_box[k + 3]))
      return "bounding box not finite or not ordered";
  if (!(std::isfinite(d.params.dense_radius_factor) && d.params.dense_radius_factor > 0))
    return fmt::format("radius factor {}", d.params.dense_radius_factor);
  for (const int v : d.samples.vertices)
    if (v < 0 || v >= d.vertex_count) return fmt::format("sample vertex {} out of range", v);
  for (const int v : d.sample_file_vertex_ids)
    if (v < 0) return fmt::format("sample file vertex {} out of range", v);
  for (const double r : d.samples.insertion_radii)
    if (!(std::isfinite(r) && r >= 0)) return fmt::format("insertion radius {}", r);
  if (!all_finite(d.sample_positions)) return "sample position not finite";
  if (!all_finite(d.sample_normals)) return "sample normal not finite";
  if (!all_finite(d.surface.positions) || !all_finite(d.surface.normals))
    return "surface point not finite";
  if (!d.samples.geodesics.allFinite() || (d.samples.geodesics.array() < 0).any())
    return "geodesic distance not finite or negative";
  return {};
}

// Reads a full record (bit-exact: values are not judged here, see record_problem); throws
// StoreError naming the shape and `database` when it cannot be decoded.
StoredShape read_shape(const SqliteStatement& row, int schema_version, std::string_view database) {
  StoredShape shape;
  shape.name = row.column_text(0);
  shape.label = row.column_text(1);
  shape.source_path = row.column_text(2);
  shape.content_hash = row.column_text(3);
  shape.file_size = row.column_integer(4);
  ShapeDescriptor& d = shape.descriptor;
  d.vertex_count = static_cast<int>(row.column_integer(5));
  d.face_count = static_cast<int>(row.column_integer(6));
  d.area = row.column_double(7);
  d.samples.max_geodesic = row.column_double(8);
  for (int k = 0; k < 6; ++k) d.bounding_box[k] = row.column_double(9 + k);
  const std::string owner = fmt::format("{}: shape '{}'", database, shape.name);
  d.params = read_params(row, 15, &d.algorithm_version, owner);
  const std::int64_t stored_u = row.column_integer(21);
  if (stored_u < 0 || stored_u > d.vertex_count || stored_u > max_stored_samples)
    throw StoreError(fmt::format("{}: damaged record: {} samples for {} vertices", owner, stored_u,
                                 d.vertex_count));
  const int u = static_cast<int>(stored_u);
  const std::string n = fmt::format("{}: shape '{}'", database, shape.name);
  const auto count = static_cast<std::size_t>(u);
  d.samples.vertices = decode_int32(row.column_blob(22), count, fmt::format("{}.vertex_ids", n));
  const auto file_vertex_ids = row.column_blob(23);
  d.sample_file_vertex_ids =
      file_vertex_ids.empty() && schema_version >= triangle_layout_version
          ? d.samples.vertices
          : decode_int32(file_vertex_ids, count, fmt::format("{}.file_vertex_ids", n));
  const bool float32_samples = schema_version >= float32_samples_version;
  const auto values = float32_samples ? decode_float32 : decode_float64;
  const auto vectors = float32_samples ? decode_float32_vectors3 : decode_vectors3;
  d.samples.insertion_radii =
      values(row.column_blob(24), count, fmt::format("{}.insertion_radii", n));
  d.sample_positions = vectors(row.column_blob(25), count, fmt::format("{}.positions", n));
  d.sample_normals = vectors(row.column_blob(26), count, fmt::format("{}.normals", n));
  d.samples.geodesics =
      decode_geodesics(row.column_blob(27), u, u, schema_version, fmt::format("{}.geodesics", n));
  const auto surface = row.column_blob(28);
  if (!surface.empty()) {
    // 6 float32 values a point: positions, then normals.
    if (surface.size() % 24 != 0)
      throw StoreError(
          fmt::format("{}: damaged record: surface points of {} bytes", owner, surface.size()));
    const std::size_t points = surface.size() / 24;
    std::vector<Eigen::Vector3d> both =
        decode_float32_vectors3(surface, 2 * points, fmt::format("{}.surface_points", n));
    d.surface.positions.assign(both.begin(), both.begin() + static_cast<std::ptrdiff_t>(points));
    d.surface.normals.assign(both.begin() + static_cast<std::ptrdiff_t>(points), both.end());
  }
  return shape;
}

// Empty when the descriptor is self-consistent, else what is wrong.
std::string descriptor_problem(const ShapeDescriptor& d) {
  const std::size_t u = d.samples.vertices.size();
  if (d.samples.insertion_radii.size() != u) return "insertion radii and samples differ in count";
  if (d.sample_file_vertex_ids.size() != u) return "file vertex ids and samples differ in count";
  if (d.sample_positions.size() != u) return "positions and samples differ in count";
  if (d.sample_normals.size() != u) return "normals and samples differ in count";
  if (d.surface.normals.size() != d.surface.positions.size())
    return "surface points and normals differ in count";
  if (static_cast<std::size_t>(d.samples.geodesics.rows()) != u ||
      static_cast<std::size_t>(d.samples.geodesics.cols()) != u)
    return fmt::format("geodesic matrix is {}x{} for {} samples", d.samples.geodesics.rows(),
                       d.samples.geodesics.cols(), u);
  return {};
}

}  // namespace

struct Store::Impl {
  SqliteConnection connection;
  int schema_version = 0;
  // Prepared once, on first use (a table may not exist in an older test database).
  std::unique_ptr<SqliteStatement> insert_shape, insert_samples, delete_samples, delete_shape,
      select_by_name, select_all, select_extremities_by_name, select_all_extremities, select_matrix,
      select_summaries, select_fingerprints, update_metadata, count_shapes, insert_run,
      update_signature;
  // Messages for records the ranking scan skipped as damaged.
  std::vector<std::string> damaged_records;

  Impl(const std::string& path, int flags,
       SqliteConnection::OpenMode mode = SqliteConnection::OpenMode::normal)
      : connection(path, flags, mode) {}

  SqliteStatement& statement(std::unique_ptr<SqliteStatement>& slot, std::string_view sql) {
    if (!slot) slot = std::make_unique<SqliteStatement>(connection, sql);
    return *slot;
  }

  [[noreturn]] void fail(std::string_view problem) const {
    throw StoreError(fmt::format("{}: {}", connection.path(), problem));
  }

  // Refuses anything that is not an isopart database, reading only: a foreign SQLite file,
  // a non-SQLite file or an empty file is never written.
  void check_identity() {
    std::int64_t version = 0, application_id = 0;
    try {
      version = connection.query_integer("PRAGMA user_version");
      application_id = connection.query_integer("PRAGMA application_id");
    } catch (const StoreError&) {
      if (sqlite3_errcode(connection.handle()) == SQLITE_NOTADB)
        fail("not an isopart database (not an SQLite file)");
      throw;
    }
    if (application_id != isopart_application_id) {
      if (connection.query_integer("SELECT count(*) FROM sqlite_schema") == 0 && version == 0)
        fail("not an isopart database (an empty SQLite database); isopart creates its own");
      fail(fmt::format("not an isopart database (an SQLite database with application id {:#x})",
                       application_id));
    }
    if (version > latest_schema_version())
      fail(fmt::format(
          "schema version {} is newer than this isopart supports (version {}); use a newer "
          "isopart",
          version, latest_schema_version()));
    schema_version = static_cast<int>(version);
  }

  void configure() {
    connection.query_text("PRAGMA journal_mode = WAL");
    connection.execute("PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON;");
  }

  // Each pending migration in its own transaction, with the version it reaches.
  void migrate(int target) {
    register_migration_functions(connection.handle());
    for (const Migration& migration : schema_migrations()) {
      if (migration.version <= schema_version || migration.version > target) continue;
      SqliteTransaction transaction(connection);
      // Another process may have migrated between our check and our write lock.
      const auto current = static_cast<int>(connection.query_integer("PRAGMA user_version"));
      if (current < migration.version) {
        try {
          connection.execute(migration.sql);
        } catch (const StoreError& e) {
          fail(fmt::format("migration {} failed: {}", migration.name, e.what()));
        }
        connection.execute(fmt::format("PRAGMA user_version = {}", migration.version));
      }
      transaction.commit();
      schema_version = std::max(current, migration.version);
    }
  }

  // The top-left size x size of a geodesic matrix in the layout of this database's version.
  Bytes encode_geodesics(const Eigen::MatrixXd& geodesics, int size,
                         const std::string& name) const {
    if (schema_version >= triangle_layout_version)
      return encode_float32_lower_triangle(geodesics, size, fmt::format("shape '{}'", name));
    return encode_float32_matrix(geodesics, size, size);
  }

  void write_shape(const StoredShape& shape) {
    const ShapeDescriptor& d = shape.descriptor;
    const int u = d.samples.size();
    const int e = std::min(u, stored_extremity_count);
    delete_by_name(shape.name);
    {
      StatementUse insert(statement(insert_shape,
                                    "INSERT INTO shapes (name, label, source_path, content_hash, "
                                    "file_size, vertex_count, face_count, area, max_geodesic, "
                                    "bbox_min_x, bbox_min_y, bbox_min_z, bbox_max_x, bbox_max_y, "
                                    "bbox_max_z, geodesic_backend, base_vertices, max_samples, "
                                    "dense_radius_factor, sampling_margin, algorithm_version, "
                                    "sample_count, extremity_count, extremity_geodesics) VALUES "
                                    "(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                                    "?, ?, ?, ?)"));
      insert->bind(std::string_view(shape.name))
          .bind_text_or_null(shape.label)
          .bind(std::string_view(shape.source_path))
          .bind(std::string_view(shape.content_hash))
          .bind(shape.file_size)
          .bind(d.vertex_count)
          .bind(d.face_count)
          .bind(d.area)
          .bind(d.samples.max_geodesic);
      for (double coordinate : d.bounding_box) insert->bind(coordinate);
      insert->bind(std::string_view(to_string(d.params.backend)))
          .bind(d.params.base_vertices)
          .bind(d.params.max_samples)
          .bind(d.params.dense_radius_factor)
          .bind(d.params.sampling_margin)
          .bind(d.algorithm_version)
          .bind(u)
          .bind(e)
          .bind_blob(encode_geodesics(d.samples.geodesics, e, shape.name));
      insert->run();
    }
    const std::int64_t shape_id = sqlite3_last_insert_rowid(connection.handle());
    if (schema_version >= pair_signature_version) {
      // From the values as stored (float32), so that a migrated record and a fresh one agree.
      const auto as_stored = [](const std::vector<Eigen::Vector3d>& vectors) {
        std::vector<Eigen::Vector3d> rounded;
        for (const Eigen::Vector3d& v : vectors) rounded.push_back(v.cast<float>().cast<double>());
        return rounded;
      };
      const std::vector<float> signature =
          pair_signature(as_stored(d.sample_positions), as_stored(d.sample_normals),
                         d.samples.geodesics.cast<float>().cast<double>());
      StatementUse update(
          statement(update_signature, "UPDATE shapes SET pair_signature = ? WHERE shape_id = ?"));
      update->bind_blob(encode_float32(std::vector<double>(signature.begin(), signature.end())))
          .bind(shape_id)
          .run();
    }
    const bool float32_samples = schema_version >= float32_samples_version;
    StatementUse insert(
        statement(insert_samples, schema_version >= surface_points_version
                                      ? "INSERT INTO shape_samples (shape_id, vertex_ids, "
                                        "file_vertex_ids, insertion_radii, positions, normals, "
                                        "geodesics, surface_points) VALUES (?, ?, ?, ?, ?, ?, ?, ?)"
                                      : "INSERT INTO shape_samples (shape_id, vertex_ids, "
                                        "file_vertex_ids, insertion_radii, positions, normals, "
                                        "geodesics) VALUES (?, ?, ?, ?, ?, ?, ?)"));
    insert->bind(shape_id)
        .bind_blob(encode_int32(d.samples.vertices))
        .bind_blob(schema_version >= triangle_layout_version &&
                           d.sample_file_vertex_ids == d.samples.vertices
                       ? Bytes{}
                       : encode_int32(d.sample_file_vertex_ids))
        .bind_blob(float32_samples ? encode_float32(d.samples.insertion_radii)
                                   : encode_float64(d.samples.insertion_radii))
        .bind_blob(float32_samples ? encode_float32_vectors3(d.sample_positions)
                                   : encode_vectors3(d.sample_positions))
        .bind_blob(float32_samples ? encode_float32_vectors3(d.sample_normals)
                                   : encode_vectors3(d.sample_normals))
        .bind_blob(encode_geodesics(d.samples.geodesics, u, shape.name));
    if (schema_version >= surface_points_version) {
      std::vector<Eigen::Vector3d> both = d.surface.positions;
      both.insert(both.end(), d.surface.normals.begin(), d.surface.normals.end());
      insert->bind_blob(encode_float32_vectors3(both));
    }
    insert->run();
  }

  // True when a shape of that name existed.
  bool delete_by_name(std::string_view name) {
    {
      StatementUse remove(statement(delete_samples,
                                    "DELETE FROM shape_samples WHERE shape_id = "
                                    "(SELECT shape_id FROM shapes WHERE name = ?)"));
      remove->bind(name).run();
    }
    StatementUse remove(statement(delete_shape, "DELETE FROM shapes WHERE name = ?"));
    remove->bind(name).run();
    return connection.changes() > 0;
  }

  void write_metadata(const ShapeMetadataUpdate& update) {
    StatementUse write(statement(update_metadata,
                                 "UPDATE shapes SET label = iif(?, ?, label), source_path = ? "
                                 "WHERE name = ?"));
    write->bind(update.label ? 1 : 0)
        .bind_text_or_null(update.label.value_or(""))
        .bind(std::string_view(update.source_path))
        .bind(std::string_view(update.name))
        .run();
  }

  // Reads the extremity columns of the current row, at most n x n.
  ExtremityBlock read_extremities(const SqliteStatement& row, int n) {
    ExtremityBlock block;
    const std::int64_t shape_id = row.column_integer(0);
    block.name = row.column_text(1);
    block.label = row.column_text(2);
    block.vertex_count = static_cast<int>(row.column_integer(3));
    block.sample_count = static_cast<int>(row.column_integer(4));
    block.area = row.column_double(5);
    block.max_geodesic = row.column_double(6);
    block.dense_radius_factor = row.column_double(7);
    const std::int64_t stored_extremities = row.column_integer(8);
    const std::string owner = fmt::format("{}: shape '{}'", connection.path(), block.name);
    if (block.sample_count < 0 || block.sample_count > max_stored_samples ||
        stored_extremities < 0 || stored_extremities > block.sample_count)
      throw StoreError(fmt::format("{}: damaged record: {} extremities of {} samples", owner,
                                   stored_extremities, block.sample_count));
    if (const auto signature = row.column_blob(10); !signature.empty()) {
      const std::vector<double> values = decode_float32(signature, signature.size() / sizeof(float),
                                                        fmt::format("{}.pair_signature", owner));
      block.pair_signature.assign(values.begin(), values.end());
    }
    const int stored = static_cast<int>(stored_extremities);
    const int wanted = std::clamp(n, 0, block.sample_count);
    if (wanted <= stored) {
      block.geodesics = decode_geodesics(row.column_blob(9), stored, wanted, schema_version,
                                         fmt::format("{}.extremity_geodesics", owner));
      check_block(block, owner);
      return block;
    }
    StatementUse matrix(
        statement(select_matrix, "SELECT geodesics FROM shape_samples WHERE shape_id = ?"));
    matrix->bind(shape_id);
    if (!matrix->step()) fail(fmt::format("shape '{}' has no samples", block.name));
    block.geodesics = decode_geodesics(matrix->column_blob(0), block.sample_count, wanted,
                                       schema_version, fmt::format("{}.geodesics", owner));
    check_block(block, owner);
    return block;
  }

  // A block with values that cannot be distances is never ranked.
  static void check_block(const ExtremityBlock& block, std::string_view owner) {
    if (!block.geodesics.allFinite() || (block.geodesics.array() < 0).any() ||
        !(std::isfinite(block.area) && block.area > 0) ||
        !(std::isfinite(block.max_geodesic) && block.max_geodesic >= 0) ||
        !(std::isfinite(block.dense_radius_factor) && block.dense_radius_factor > 0))
      throw StoreError(
          fmt::format("{}: damaged record: extremity distances, area or radius not finite", owner));
  }
};

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;
Store::~Store() = default;

namespace {

// What opening a file SQLite finds damaged says (a salvaging opening reads it all the same).
constexpr std::string_view damaged_file_advice =
    "the file is damaged (database disk image is malformed); `isopart check` names the damaged "
    "shapes, `isopart recover` copies the readable ones into a new database";

[[noreturn]] void fail_open(const std::string& path, std::string_view problem) {
  throw StoreError(fmt::format("{}: {}", path, problem));
}

// Removes what a creation killed before its link left next to `path`: the private files
// `path.new-PID-N` (and their journals) of processes that no longer exist. A live PID's
// files are left alone, whoever it is.
void remove_abandoned_creations(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string prefix = target.filename().string() + ".new-";
  const auto is_digit = [](char c) { return c >= '0' && c <= '9'; };
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());  // PID-N, then -journal, -wal, ...
    const std::size_t dash = rest.find('-');
    if (dash == 0 || dash > 9 || dash + 1 >= rest.size() || !is_digit(rest[dash + 1]) ||
        !std::all_of(rest.begin(), rest.begin() + static_cast<long>(dash), is_digit))
      continue;
    const auto pid = static_cast<pid_t>(std::stol(rest.substr(0, dash)));
    if (pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove(it->path(), ignored);
    }
  }
}

}  // namespace

// Creates a new database at `path` without ever writing a file that is there: the schema
// is built in a private file next to it, which is then linked into place (link() fails
// when `path` exists, so of two first-time writers one links and the other opens the
// winner's database).
void Store::create_database(const std::string& path, int target_version) {
  remove_abandoned_creations(path);
  static std::atomic<int> serial = 0;
  const std::string temporary = fmt::format("{}.new-{}-{}", path, ::getpid(), serial++);
  try {
    Impl impl(temporary, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX);
    impl.configure();
    impl.migrate(target_version);
  } catch (...) {
    std::filesystem::remove(temporary);
    throw;
  }  // closed: the WAL is checkpointed into the file and removed
  const int linked = ::link(temporary.c_str(), path.c_str());
  const int link_error = errno;
  std::filesystem::remove(temporary);
  if (linked != 0 && link_error != EEXIST)
    fail_open(path, fmt::format("cannot create database: {}", std::strerror(link_error)));
}

Store Store::open(const std::string& path, const StoreOptions& options) {
  const int target = options.schema_version > 0 ? options.schema_version : latest_schema_version();
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) {
    if (!options.create_if_missing || options.read_only) fail_open(path, "no such database");
    // Said here, or the error would name the private file that creation writes first.
    const std::filesystem::path folder = std::filesystem::path(path).parent_path();
    if (!folder.empty() && !std::filesystem::is_directory(folder, error))
      fail_open(path,
                fmt::format("cannot create database: folder {} does not exist", folder.string()));
    create_database(path, target);
  } else if (std::filesystem::is_directory(status)) {
    fail_open(path, "is a folder, not a database");
  } else if (std::filesystem::is_regular_file(status) &&
             std::filesystem::file_size(path, error) == 0) {
    fail_open(path, "is an empty file, not an isopart database");
  }

  if (options.read_only || options.salvage) {
    // In a folder SQLite cannot write, a WAL database cannot make its -shm file: then the
    // file is read as it is (immutable).
    const auto connect = [&](SqliteConnection::OpenMode mode) {
      auto impl = std::make_unique<Impl>(path, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, mode);
      // Lets SQLite read a file shorter than its header says (on a read-only connection).
      if (options.salvage) impl->connection.execute("PRAGMA writable_schema = ON");
      return impl;
    };
    auto impl = connect(SqliteConnection::OpenMode::normal);
    try {
      impl->check_identity();
    } catch (const StoreError&) {
      const int code = sqlite3_errcode(impl->connection.handle()) & 0xff;
      if (code == SQLITE_CORRUPT) impl->fail(damaged_file_advice);
      if (code != SQLITE_CANTOPEN && code != SQLITE_READONLY) throw;
      impl = connect(SqliteConnection::OpenMode::immutable);
      impl->check_identity();
    }
    if (impl->schema_version < target)
      impl->fail(fmt::format(
          "schema version {} is older than this isopart's ({}); run 'isopart index' on it once "
          "to migrate",
          impl->schema_version, target));
    impl->connection.execute("PRAGMA query_only = ON");
    return Store(std::move(impl));
  }
  // The identity is checked on a read-only connection before anything can write.
  {
    Impl probe(path, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX);
    try {
      probe.check_identity();
    } catch (const StoreError&) {
      if ((sqlite3_errcode(probe.connection.handle()) & 0xff) == SQLITE_CORRUPT)
        probe.fail(damaged_file_advice);
      throw;
    }
  }
  auto impl = std::make_unique<Impl>(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX);
  impl->check_identity();
  impl->configure();
  impl->migrate(target);
  return Store(std::move(impl));
}

const std::string& Store::path() const {
  return impl_->connection.path();
}

int Store::schema_version() const {
  return impl_->schema_version;
}

void Store::put(const StoredShape& shape) {
  put_batch(std::span(&shape, 1));
}

void Store::put_batch(std::span<const StoredShape> shapes,
                      std::span<const ShapeMetadataUpdate> updates) {
  for (const StoredShape& shape : shapes) {
    if (shape.name.empty()) impl_->fail("refusing to store a shape without a name");
    const std::string problem = descriptor_problem(shape.descriptor);
    if (!problem.empty()) impl_->fail(fmt::format("shape '{}': {}", shape.name, problem));
  }
  SqliteTransaction transaction(impl_->connection);
  for (const StoredShape& shape : shapes) impl_->write_shape(shape);
  for (const ShapeMetadataUpdate& update : updates) impl_->write_metadata(update);
  transaction.commit();
}

std::optional<StoredShape> Store::get(std::string_view name) {
  StatementUse select(impl_->statement(
      impl_->select_by_name, full_record_query(impl_->schema_version, "WHERE s.name = ?")));
  select->bind(name);
  if (!select->step()) return std::nullopt;
  return read_shape(*select, impl_->schema_version, impl_->connection.path());
}

void Store::for_each_shape(const std::function<void(const StoredShape&)>& visit) {
  StatementUse select(impl_->statement(
      impl_->select_all, full_record_query(impl_->schema_version, "ORDER BY s.name")));
  while (select->step())
    visit(read_shape(*select, impl_->schema_version, impl_->connection.path()));
}

std::optional<ExtremityBlock> Store::extremities(std::string_view name, int n) {
  StatementUse select(impl_->statement(impl_->select_extremities_by_name,
                                       fmt::format("SELECT {} FROM shapes s WHERE s.name = ?",
                                                   extremity_columns(impl_->schema_version))));
  select->bind(name);
  if (!select->step()) return std::nullopt;
  return impl_->read_extremities(*select, n);
}

void Store::scan_extremities(int n, const std::function<void(const ExtremityBlock&)>& visit) {
  StatementUse select(impl_->statement(impl_->select_all_extremities,
                                       fmt::format("SELECT {} FROM shapes s ORDER BY s.name",
                                                   extremity_columns(impl_->schema_version))));
  while (select->step()) {
    std::optional<ExtremityBlock> block;
    try {
      block = impl_->read_extremities(*select, n);
    } catch (const StoreError& e) {
      impl_->damaged_records.push_back(e.what());  // never ranked; `isopart check` lists it
      continue;
    }
    visit(*block);
  }
}

const std::vector<std::string>& Store::damaged_records_skipped() const {
  return impl_->damaged_records;
}

namespace {

// What SQLite said in a StoreError of `database` ("DB: database error: reason" -> "reason").
std::string sqlite_reason(const StoreError& error, const std::string& database) {
  std::string_view text = error.what();
  for (const std::string& prefix : {database + ": ", std::string("database error: ")})
    if (text.starts_with(prefix)) text.remove_prefix(prefix.size());
  return std::string(text);
}

bool names_shape(const StoreError& error) {
  return std::string_view(error.what()).find(": shape '") != std::string_view::npos;
}

}  // namespace

std::optional<StoredShape> Store::get_valid(std::string_view name) {
  try {
    std::optional<StoredShape> shape = get(name);
    if (!shape) return shape;
    const std::string problem = record_problem(shape->descriptor);
    if (!problem.empty()) impl_->fail(fmt::format("shape '{}': damaged record: {}", name, problem));
    extremities(name, stored_extremity_count);
    return shape;
  } catch (const StoreError& e) {
    if (names_shape(e)) throw;
    impl_->fail(fmt::format("shape '{}': damaged record: {}", name, sqlite_reason(e, path())));
  }
}

ReadableShapes Store::readable_shapes() {
  ReadableShapes readable;
  SqliteStatement select(impl_->connection,
                         "SELECT shape_id, name, source_path FROM shapes WHERE shape_id > ? "
                         "ORDER BY shape_id");
  SqliteStatement next(impl_->connection,
                       "SELECT shape_id FROM shapes WHERE shape_id > ? ORDER BY shape_id LIMIT 1");
  std::int64_t after = 0;  // shape ids are positive
  while (true) {
    try {
      select.reset();
      select.bind(after);
      while (select.step()) {
        after = select.column_integer(0);
        readable.shapes.push_back({select.column_text(1), select.column_text(2)});
      }
      select.reset();
      return readable;
    } catch (const StoreError& e) {
      select.reset();
      // Seek past the unreadable stretch: the first id beyond it that SQLite can reach.
      std::optional<std::int64_t> resume;
      bool past_the_end = false;
      for (std::int64_t gap = 1;
           gap > 0 && gap <= (std::int64_t{1} << 40) && !resume && !past_the_end; gap *= 2) {
        try {
          next.reset();
          next.bind(after + gap);
          if (next.step())
            resume = next.column_integer(0);
          else
            past_the_end = true;
        } catch (const StoreError&) {
        }
        next.reset();
      }
      readable.unreadable.push_back(
          resume ? fmt::format("{}: shapes with ids {} to {} cannot be listed ({}): their names "
                               "are lost",
                               path(), after + 1, *resume - 1, sqlite_reason(e, path()))
                 : fmt::format("{}: shapes after id {} cannot be listed ({}): their names are lost",
                               path(), after, sqlite_reason(e, path())));
      if (!resume) return readable;
      after = *resume - 1;
    }
  }
}

StoreCheckReport Store::check_report() {
  StoreCheckReport report;
  std::string integrity;
  try {
    integrity = integrity_check();
  } catch (const StoreError& e) {
    integrity = sqlite_reason(e, path());
  }
  if (integrity != "ok") {
    report.page_problems =
        static_cast<int>(std::count(integrity.begin(), integrity.end(), '\n')) + 1;
    report.problems.push_back(fmt::format(
        "{}: SQLite's integrity check finds {} problem(s) in the file's pages; the shapes they "
        "damage are named below",
        path(), report.page_problems));
  }
  try {
    const std::int64_t orphans = impl_->connection.query_integer(
        "SELECT count(*) FROM shapes s WHERE NOT EXISTS "
        "(SELECT 1 FROM shape_samples p WHERE p.shape_id = s.shape_id)");
    if (orphans > 0)
      report.problems.push_back(fmt::format("{}: {} shapes without samples", path(), orphans));
  } catch (const StoreError& e) {
    if (report.page_problems == 0)  // else said by the integrity check's line
      report.problems.push_back(fmt::format("{}: shapes without samples cannot be counted ({})",
                                            path(), sqlite_reason(e, path())));
  }
  ReadableShapes readable = readable_shapes();
  for (std::string& line : readable.unreadable) report.problems.push_back(std::move(line));
  std::sort(readable.shapes.begin(), readable.shapes.end(),
            [](const ShapeListing& a, const ShapeListing& b) { return a.name < b.name; });
  report.shapes_read = static_cast<int>(readable.shapes.size());
  for (const ShapeListing& shape : readable.shapes) {
    try {
      get_valid(shape.name);
    } catch (const StoreError& e) {
      report.problems.push_back(e.what());
      report.damaged_shapes.push_back(shape.name);
    }
  }
  if (report.page_problems > 0 && report.damaged_shapes.empty() && readable.unreadable.empty())
    report.problems.push_back(fmt::format(
        "{}: every shape's record reads back whole: the damage is in SQLite's own pages "
        "(indexes, free pages)",
        path()));
  return report;
}

std::vector<ShapeSummary> Store::list() {
  StatementUse select(impl_->statement(
      impl_->select_summaries,
      "SELECT name, label, source_path, indexed_at, vertex_count, face_count, sample_count, "
      "area FROM shapes ORDER BY name"));
  std::vector<ShapeSummary> summaries;
  while (select->step()) {
    ShapeSummary& s = summaries.emplace_back();
    s.name = select->column_text(0);
    s.label = select->column_text(1);
    s.source_path = select->column_text(2);
    s.indexed_at = select->column_text(3);
    s.vertex_count = static_cast<int>(select->column_integer(4));
    s.face_count = static_cast<int>(select->column_integer(5));
    s.sample_count = static_cast<int>(select->column_integer(6));
    s.area = select->column_double(7);
  }
  return summaries;
}

std::vector<ShapeFingerprint> Store::fingerprints() {
  StatementUse select(impl_->statement(
      impl_->select_fingerprints,
      "SELECT name, label, source_path, content_hash, geodesic_backend, base_vertices, "
      "max_samples, dense_radius_factor, sampling_margin, algorithm_version FROM shapes "
      "ORDER BY name"));
  std::vector<ShapeFingerprint> fingerprints;
  while (select->step()) {
    ShapeFingerprint& f = fingerprints.emplace_back();
    f.name = select->column_text(0);
    f.label = select->column_text(1);
    f.source_path = select->column_text(2);
    f.content_hash = select->column_text(3);
    f.params = read_params(*select, 4, &f.algorithm_version,
                           fmt::format("{}: shape '{}'", path(), f.name));
  }
  return fingerprints;
}

int Store::shape_count() {
  StatementUse count(impl_->statement(impl_->count_shapes, "SELECT count(*) FROM shapes"));
  return count->step() ? static_cast<int>(count->column_integer(0)) : 0;
}

std::vector<std::string> Store::remove(std::span<const std::string> names) {
  std::vector<std::string> missing;
  SqliteTransaction transaction(impl_->connection);
  for (const std::string& name : names) {
    try {
      if (!impl_->delete_by_name(name)) missing.push_back(name);
    } catch (const StoreError& e) {
      impl_->fail(fmt::format("cannot remove shape '{}': {}; nothing was removed", name,
                              sqlite_reason(e, path())));
    }
  }
  transaction.commit();
  return missing;
}

void Store::record_run(const IndexRunRecord& run) {
  SqliteTransaction transaction(impl_->connection);
  {
    StatementUse insert(impl_->statement(
        impl_->insert_run,
        "INSERT INTO index_runs (indexed, skipped, failed, interrupted, seconds, threads) "
        "VALUES (?, ?, ?, ?, ?, ?)"));
    insert->bind(run.indexed)
        .bind(run.skipped)
        .bind(run.failed)
        .bind(run.interrupted ? 1 : 0)
        .bind(run.seconds)
        .bind(run.threads)
        .run();
  }
  transaction.commit();
}

std::vector<ParameterSetCount> Store::parameter_sets() {
  SqliteStatement sets(impl_->connection,
                       "SELECT geodesic_backend, base_vertices, max_samples, "
                       "dense_radius_factor, sampling_margin, algorithm_version, count(*) "
                       "FROM shapes GROUP BY 1, 2, 3, 4, 5, 6 ORDER BY 7 DESC");
  std::vector<ParameterSetCount> result;
  while (sets.step()) {
    ParameterSetCount& set = result.emplace_back();
    set.params = read_params(sets, 0, &set.algorithm_version, path());
    set.shapes = static_cast<int>(sets.column_integer(6));
  }
  return result;
}

StoreStats Store::stats() {
  SqliteConnection& c = impl_->connection;
  StoreStats stats;
  stats.path = c.path();
  stats.schema_version = impl_->schema_version;
  stats.journal_mode = c.query_text("PRAGMA journal_mode");
  {
    SqliteStatement totals(c,
                           "SELECT count(*), total(vertex_count), total(face_count), "
                           "total(sample_count), total(length(extremity_geodesics)) FROM shapes");
    totals.step();
    stats.shapes = static_cast<int>(totals.column_integer(0));
    stats.vertices = totals.column_integer(1);
    stats.faces = totals.column_integer(2);
    stats.samples = totals.column_integer(3);
    stats.extremity_bytes = totals.column_integer(4);
  }
  {
    SqliteStatement bytes(c,
                          fmt::format("SELECT total(length(geodesics)), total(length(vertex_ids) + "
                                      "length(file_vertex_ids) + length(insertion_radii) + "
                                      "length(positions) + length(normals)), {} FROM shape_samples",
                                      impl_->schema_version >= surface_points_version
                                          ? "total(length(surface_points))"
                                          : "0"));
    bytes.step();
    stats.geodesic_bytes = bytes.column_integer(0);
    stats.sample_bytes = bytes.column_integer(1);
    stats.surface_bytes = bytes.column_integer(2);
  }
  {
    SqliteStatement labels(c,
                           "SELECT label, count(*) FROM shapes GROUP BY label "
                           "ORDER BY label IS NULL, label");
    while (labels.step())
      stats.labels.push_back({labels.column_text(0), static_cast<int>(labels.column_integer(1))});
  }
  stats.parameter_sets = parameter_sets();
  if (impl_->schema_version >= 2) {
    SqliteStatement run(c,
                        "SELECT finished_at, indexed, skipped, failed, interrupted, seconds, "
                        "threads FROM index_runs ORDER BY run_id DESC LIMIT 1");
    if (run.step()) {
      IndexRunRecord& r = stats.last_run.emplace();
      r.finished_at = run.column_text(0);
      r.indexed = static_cast<int>(run.column_integer(1));
      r.skipped = static_cast<int>(run.column_integer(2));
      r.failed = static_cast<int>(run.column_integer(3));
      r.interrupted = run.column_integer(4) != 0;
      r.seconds = run.column_double(5);
      r.threads = static_cast<int>(run.column_integer(6));
    }
  }
  stats.free_bytes = c.query_integer("PRAGMA freelist_count") * c.query_integer("PRAGMA page_size");
  std::error_code error;
  for (const std::string& file : {c.path(), c.path() + "-wal"}) {
    const auto size = std::filesystem::file_size(file, error);
    if (!error) stats.file_bytes += static_cast<std::int64_t>(size);
  }
  return stats;
}

std::string Store::integrity_check() {
  SqliteStatement check(impl_->connection, "PRAGMA integrity_check");
  std::string findings;
  while (check.step()) {
    if (!findings.empty()) findings += '\n';
    findings += check.column_text(0);
  }
  return findings;
}

}  // namespace isopart
