// Little-endian packing of the store's BLOBs (layouts in blob_codec.hpp).
#include "blob_codec.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstring>

#include "store_error.hpp"

namespace isopart {
namespace {

// Appends the little-endian bytes of a 4- or 8-byte value.
template <typename Value>
void append_little_endian(Bytes& bytes, Value value) {
  using Unsigned = std::conditional_t<sizeof(Value) == 4, std::uint32_t, std::uint64_t>;
  const Unsigned bits = std::bit_cast<Unsigned>(value);
  if constexpr (std::endian::native == std::endian::little) {
    const auto* raw = reinterpret_cast<const std::byte*>(&bits);
    bytes.insert(bytes.end(), raw, raw + sizeof bits);
  } else {
    for (std::size_t k = 0; k < sizeof bits; ++k)
      bytes.push_back(static_cast<std::byte>((bits >> (8 * k)) & 0xff));
  }
}

template <typename Value>
Value read_little_endian(const std::byte* data) {
  using Unsigned = std::conditional_t<sizeof(Value) == 4, std::uint32_t, std::uint64_t>;
  Unsigned bits = 0;
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(&bits, data, sizeof bits);
  } else {
    for (std::size_t k = 0; k < sizeof bits; ++k)
      bits |= static_cast<Unsigned>(std::to_integer<unsigned>(data[k])) << (8 * k);
  }
  return std::bit_cast<Value>(bits);
}

void check_size(std::span<const std::byte> bytes, std::size_t expected, std::string_view what) {
  if (bytes.size() != expected)
    throw StoreError(
        fmt::format("corrupt BLOB {}: {} bytes, expected {}", what, bytes.size(), expected));
}

template <typename Stored, typename Value>
Bytes encode(std::span<const Value> values) {
  Bytes bytes;
  bytes.reserve(values.size() * sizeof(Stored));
  for (Value v : values) append_little_endian(bytes, static_cast<Stored>(v));
  return bytes;
}

template <typename Stored, typename Value>
std::vector<Value> decode(std::span<const std::byte> bytes, std::size_t count,
                          std::string_view what) {
  check_size(bytes, count * sizeof(Stored), what);
  std::vector<Value> values(count);
  for (std::size_t i = 0; i < count; ++i)
    values[i] = static_cast<Value>(read_little_endian<Stored>(bytes.data() + i * sizeof(Stored)));
  return values;
}

// U x 3 vectors, x y z per vector, each coordinate as `Stored`.
template <typename Stored>
Bytes encode_vectors(std::span<const Eigen::Vector3d> vectors) {
  Bytes bytes;
  bytes.reserve(vectors.size() * 3 * sizeof(Stored));
  for (const Eigen::Vector3d& v : vectors)
    for (int k = 0; k < 3; ++k) append_little_endian(bytes, static_cast<Stored>(v[k]));
  return bytes;
}

template <typename Stored>
std::vector<Eigen::Vector3d> decode_vectors(std::span<const std::byte> bytes, std::size_t count,
                                            std::string_view what) {
  const std::vector<double> flat = decode<Stored, double>(bytes, 3 * count, what);
  std::vector<Eigen::Vector3d> vectors(count);
  for (std::size_t i = 0; i < count; ++i)
    vectors[i] = Eigen::Vector3d(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return vectors;
}

}  // namespace

Bytes encode_int32(std::span<const int> values) {
  return encode<std::int32_t>(values);
}

std::vector<int> decode_int32(std::span<const std::byte> bytes, std::size_t count,
                              std::string_view what) {
  return decode<std::int32_t, int>(bytes, count, what);
}

Bytes encode_float64(std::span<const double> values) {
  return encode<double>(values);
}

std::vector<double> decode_float64(std::span<const std::byte> bytes, std::size_t count,
                                   std::string_view what) {
  return decode<double, double>(bytes, count, what);
}

Bytes encode_vectors3(std::span<const Eigen::Vector3d> vectors) {
  return encode_vectors<double>(vectors);
}

std::vector<Eigen::Vector3d> decode_vectors3(std::span<const std::byte> bytes, std::size_t count,
                                             std::string_view what) {
  return decode_vectors<double>(bytes, count, what);
}

Bytes encode_float32(std::span<const double> values) {
  return encode<float>(values);
}

std::vector<double> decode_float32(std::span<const std::byte> bytes, std::size_t count,
                                   std::string_view what) {
  return decode<float, double>(bytes, count, what);
}

Bytes encode_float32_vectors3(std::span<const Eigen::Vector3d> vectors) {
  return encode_vectors<float>(vectors);
}

std::vector<Eigen::Vector3d> decode_float32_vectors3(std::span<const std::byte> bytes,
                                                     std::size_t count, std::string_view what) {
  return decode_vectors<float>(bytes, count, what);
}

Bytes float64_to_float32(std::span<const std::byte> bytes, std::string_view what) {
  if (bytes.size() % sizeof(double) != 0)
    throw StoreError(fmt::format("corrupt BLOB {}: {} bytes, not a whole number of float64", what,
                                 bytes.size()));
  return encode<float>(
      std::span<const double>(decode<double, double>(bytes, bytes.size() / sizeof(double), what)));
}

Bytes encode_float32_matrix(const Eigen::MatrixXd& matrix, int rows, int cols) {
  Bytes bytes;
  bytes.reserve(static_cast<std::size_t>(rows) * cols * sizeof(float));
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) append_little_endian(bytes, static_cast<float>(matrix(i, j)));
  return bytes;
}

Bytes encode_float32_matrix(const Eigen::MatrixXd& matrix) {
  return encode_float32_matrix(matrix, static_cast<int>(matrix.rows()),
                               static_cast<int>(matrix.cols()));
}

Eigen::MatrixXd decode_float32_matrix(std::span<const std::byte> bytes, int rows, int cols,
                                      std::string_view what) {
  check_size(bytes, static_cast<std::size_t>(rows) * cols * sizeof(float), what);
  Eigen::MatrixXd matrix(rows, cols);
  const std::byte* data = bytes.data();
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j, data += sizeof(float))
      matrix(i, j) = read_little_endian<float>(data);
  return matrix;
}

Eigen::MatrixXd decode_float32_block(std::span<const std::byte> bytes, int rows, int cols,
                                     int block, std::string_view what) {
  check_size(bytes, static_cast<std::size_t>(rows) * cols * sizeof(float), what);
  Eigen::MatrixXd matrix(block, block);
  for (int i = 0; i < block; ++i)
    for (int j = 0; j < block; ++j)
      matrix(i, j) =
          read_little_endian<float>(bytes.data() + (static_cast<std::size_t>(i) * cols + j) * 4);
  return matrix;
}

std::size_t lower_triangle_count(int size) {
  return size > 1 ? static_cast<std::size_t>(size) * (size - 1) / 2 : 0;
}

Bytes encode_float32_lower_triangle(const Eigen::MatrixXd& matrix, int size,
                                    std::string_view what) {
  Bytes bytes;
  bytes.reserve(lower_triangle_count(size) * sizeof(float));
  for (int i = 0; i < size; ++i) {
    if (static_cast<float>(matrix(i, i)) != 0.0f)
      throw StoreError(fmt::format("{}: diagonal element {} is not zero", what, i));
    for (int j = 0; j < i; ++j) {
      const auto lower = static_cast<float>(matrix(i, j));
      if (lower != static_cast<float>(matrix(j, i)))
        throw StoreError(fmt::format("{}: not symmetric at ({}, {})", what, i, j));
      append_little_endian(bytes, lower);
    }
  }
  return bytes;
}

Eigen::MatrixXd decode_float32_lower_triangle(std::span<const std::byte> bytes, int size, int block,
                                              std::string_view what) {
  check_size(bytes, lower_triangle_count(size) * sizeof(float), what);
  Eigen::MatrixXd matrix = Eigen::MatrixXd::Zero(block, block);
  const std::byte* data = bytes.data();
  for (int i = 1; i < block; ++i)
    for (int j = 0; j < i; ++j, data += sizeof(float))
      matrix(i, j) = matrix(j, i) = read_little_endian<float>(data);
  return matrix;
}

Bytes float32_matrix_to_lower_triangle(std::span<const std::byte> bytes, int size,
                                       std::string_view what) {
  check_size(bytes, static_cast<std::size_t>(size) * size * sizeof(float), what);
  Bytes triangle;
  triangle.reserve(lower_triangle_count(size) * sizeof(float));
  for (int i = 1; i < size; ++i) {
    const std::byte* row = bytes.data() + static_cast<std::size_t>(i) * size * sizeof(float);
    triangle.insert(triangle.end(), row, row + static_cast<std::size_t>(i) * sizeof(float));
  }
  return triangle;
}

}  // namespace isopart
