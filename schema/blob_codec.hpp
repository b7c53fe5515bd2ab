// The BLOB layouts of the store: packed little-endian arrays without a header, matrices
// row-major (element (i, j) of an R x C matrix at index i * C + j).
//   int32   two's complement, 4 bytes     (sample vertex ids, file vertex ids)
//   float64 IEEE-754 binary64, 8 bytes    (insertion radii; positions and normals as
//                                          U x 3, x y z per sample)
//   float32 IEEE-754 binary32, 4 bytes    (geodesic matrices: each double rounded to the
//                                          nearest float)
// Decoding checks the byte count and throws StoreError naming `what` on a mismatch.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

namespace isopart {

using Bytes = std::vector<std::byte>;

Bytes encode_int32(std::span<const int> values);
std::vector<int> decode_int32(std::span<const std::byte> bytes, std::size_t count,
                              std::string_view what);

Bytes encode_float64(std::span<const double> values);
std::vector<double> decode_float64(std::span<const std::byte> bytes, std::size_t count,
                                   std::string_view what);

Bytes encode_vectors3(std::span<const Eigen::Vector3d> vectors);
std::vector<Eigen::Vector3d> decode_vectors3(std::span<const std::byte> bytes, std::size_t count,
                                             std::string_view what);

// The top-left rows x cols block of `matrix`, as float32 row-major.
Bytes encode_float32_matrix(const Eigen::MatrixXd& matrix, int rows, int cols);
Bytes encode_float32_matrix(const Eigen::MatrixXd& matrix);
Eigen::MatrixXd decode_float32_matrix(std::span<const std::byte> bytes, int rows, int cols,
                                      std::string_view what);
// The top-left block of a stored rows x cols float32 matrix, reading only its rows.
Eigen::MatrixXd decode_float32_block(std::span<const std::byte> bytes, int rows, int cols,
                                     int block, std::string_view what);

}  // namespace isopart
