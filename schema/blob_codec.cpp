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
  Bytes bytes;
  bytes.reserve(vectors.size() * 3 * sizeof(double));
  for (const Eigen::Vector3d& v : vectors)
    for (int k = 0; k < 3; ++k) append_little_endian(bytes, v[k]);
  return bytes;
}

std::vector<Eigen::Vector3d> decode_vectors3(std::span<const std::byte> bytes, std::size_t count,
                                             std::string_view what) {
  const std::vector<double> flat = decode<double, double>(bytes, 3 * count, what);
  std::vector<Eigen::Vector3d> vectors(count);
  for (std::size_t i = 0; i < count; ++i)
    vectors[i] = Eigen::Vector3d(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return vectors;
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

}  // namespace isopart
