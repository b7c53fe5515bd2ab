#include "sharded_wire.hpp"

#include <cstring>
#include <stdexcept>

namespace isopart {

void WireWriter::put_bytes(const void* data, std::size_t size) {
  if (size == 0) return;  // an empty vector's data() may be null
  message_.append(static_cast<const char*>(data), size);
}
void WireWriter::put_int(std::int64_t value) {
  put_bytes(&value, sizeof value);
}
void WireWriter::put_double(double value) {
  put_bytes(&value, sizeof value);
}
void WireWriter::put_string(std::string_view text) {
  put_int(static_cast<std::int64_t>(text.size()));
  put_bytes(text.data(), text.size());
}
void WireWriter::put_ints(const std::vector<int>& values) {
  put_int(static_cast<std::int64_t>(values.size()));
  put_bytes(values.data(), values.size() * sizeof(int));
}
void WireWriter::put_doubles(const std::vector<double>& values) {
  put_int(static_cast<std::int64_t>(values.size()));
  put_bytes(values.data(), values.size() * sizeof(double));
}
void WireWriter::put_vectors3(const std::vector<Eigen::Vector3d>& values) {
  put_int(static_cast<std::int64_t>(values.size()));
  for (const Eigen::Vector3d& v : values) put_bytes(v.data(), 3 * sizeof(double));
}
void WireWriter::put_matrix(const Eigen::MatrixXd& matrix) {
  put_int(matrix.rows());
  put_int(matrix.cols());
  put_bytes(matrix.data(), static_cast<std::size_t>(matrix.size()) * sizeof(double));
}

void WireReader::get_bytes(void* data, std::size_t size) {
  if (rest_.size() < size) throw std::runtime_error("sharded query: truncated message");
  if (size == 0) return;  // an empty vector's data() may be null
  std::memcpy(data, rest_.data(), size);
  rest_.remove_prefix(size);
}
std::size_t WireReader::get_count(std::size_t element_size) {
  const std::int64_t count = get_int();
  if (count < 0 || static_cast<std::uint64_t>(count) > rest_.size() / element_size)
    throw std::runtime_error("sharded query: truncated message");
  return static_cast<std::size_t>(count);
}
std::int64_t WireReader::get_int() {
  std::int64_t value = 0;
  get_bytes(&value, sizeof value);
  return value;
}
double WireReader::get_double() {
  double value = 0;
  get_bytes(&value, sizeof value);
  return value;
}
std::string WireReader::get_string() {
  std::string text(get_count(1), '\0');
  get_bytes(text.data(), text.size());
  return text;
}
std::vector<int> WireReader::get_ints() {
  std::vector<int> values(get_count(sizeof(int)));
  get_bytes(values.data(), values.size() * sizeof(int));
  return values;
}
std::vector<double> WireReader::get_doubles() {
  std::vector<double> values(get_count(sizeof(double)));
  get_bytes(values.data(), values.size() * sizeof(double));
  return values;
}
std::vector<Eigen::Vector3d> WireReader::get_vectors3() {
  std::vector<Eigen::Vector3d> values(get_count(3 * sizeof(double)));
  for (Eigen::Vector3d& v : values) get_bytes(v.data(), 3 * sizeof(double));
  return values;
}
Eigen::MatrixXd WireReader::get_matrix() {
  const std::int64_t rows = get_int();
  const std::int64_t cols = get_int();
  if (rows < 0 || cols < 0 ||
      (rows > 0 && static_cast<std::uint64_t>(cols) >
                       rest_.size() / sizeof(double) / static_cast<std::uint64_t>(rows)))
    throw std::runtime_error("sharded query: truncated message");
  Eigen::MatrixXd matrix(rows, cols);
  get_bytes(matrix.data(), static_cast<std::size_t>(matrix.size()) * sizeof(double));
  return matrix;
}

void put_stored_shape(WireWriter& out, const StoredShape& shape) {
  out.put_string(shape.name);
  out.put_string(shape.label);
  out.put_string(shape.source_path);
  out.put_string(shape.content_hash);
  out.put_int(shape.file_size);
  const ShapeDescriptor& d = shape.descriptor;
  out.put_int(d.vertex_count);
  out.put_int(d.face_count);
  out.put_double(d.area);
  for (double v : d.bounding_box) out.put_double(v);
  out.put_ints(d.samples.vertices);
  out.put_doubles(d.samples.insertion_radii);
  out.put_matrix(d.samples.geodesics);
  out.put_double(d.samples.max_geodesic);
  out.put_ints(d.sample_file_vertex_ids);
  out.put_vectors3(d.sample_positions);
  out.put_vectors3(d.sample_normals);
  out.put_vectors3(d.surface.positions);
  out.put_vectors3(d.surface.normals);
  out.put_doubles(d.sample_boundary_distances);
  out.put_string(to_string(d.params.backend));
  out.put_int(d.params.base_vertices);
  out.put_int(d.params.max_samples);
  out.put_double(d.params.dense_radius_factor);
  out.put_double(d.params.sampling_margin);
  out.put_int(d.algorithm_version);
}

StoredShape get_stored_shape(WireReader& in) {
  StoredShape shape;
  shape.name = in.get_string();
  shape.label = in.get_string();
  shape.source_path = in.get_string();
  shape.content_hash = in.get_string();
  shape.file_size = in.get_int();
  ShapeDescriptor& d = shape.descriptor;
  d.vertex_count = static_cast<int>(in.get_int());
  d.face_count = static_cast<int>(in.get_int());
  d.area = in.get_double();
  for (double& v : d.bounding_box) v = in.get_double();
  d.samples.vertices = in.get_ints();
  d.samples.insertion_radii = in.get_doubles();
  d.samples.geodesics = in.get_matrix();
  d.samples.max_geodesic = in.get_double();
  d.sample_file_vertex_ids = in.get_ints();
  d.sample_positions = in.get_vectors3();
  d.sample_normals = in.get_vectors3();
  d.surface.positions = in.get_vectors3();
  d.surface.normals = in.get_vectors3();
  d.sample_boundary_distances = in.get_doubles();
  d.params.backend = parse_geodesic_backend(in.get_string());
  d.params.base_vertices = static_cast<int>(in.get_int());
  d.params.max_samples = static_cast<int>(in.get_int());
  d.params.dense_radius_factor = in.get_double();
  d.params.sampling_margin = in.get_double();
  d.algorithm_version = static_cast<int>(in.get_int());
  return shape;
}

}  // namespace isopart
