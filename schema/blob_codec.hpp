// The BLOB layouts of the store: packed little-endian arrays without a header, matrices
// row-major (element (i, j) of an R x C matrix at index i * C + j).
//   int32   two's complement, 4 bytes     (sample vertex ids, file vertex ids)
//   float32 IEEE-754 binary32, 4 bytes    (geodesic matrices; from schema version 4 on also
//                                          insertion radii, and positions and normals as
//                                          U x 3, x y z per sample: each double rounded
//                                          to the nearest float)
//   float64 IEEE-754 binary64, 8 bytes    (insertion radii, positions and normals in
//                                          versions 1 to 3)
// A geodesic matrix is symmetric with a zero diagonal, so from schema version 3 on only its
// strict lower triangle is stored, row by row: (1,0), (2,0), (2,1), (3,0), ..., element
// (i, j) with i > j at index i (i - 1) / 2 + j. The top-left b x b block is then the first
// b (b - 1) / 2 values. (Versions 1 and 2 stored the full matrix row-major.)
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

// The same arrays with each double rounded to the nearest float32 (decoded exactly back
// to double).
Bytes encode_float32(std::span<const double> values);
std::vector<double> decode_float32(std::span<const std::byte> bytes, std::size_t count,
                                   std::string_view what);
Bytes encode_float32_vectors3(std::span<const Eigen::Vector3d> vectors);
std::vector<Eigen::Vector3d> decode_float32_vectors3(std::span<const std::byte> bytes,
                                                     std::size_t count, std::string_view what);
// Byte-wise conversion of a float64 array (versions 1 to 3) to float32 (version 4), for
// the migration; throws StoreError naming `what` unless its length is a multiple of 8.
Bytes float64_to_float32(std::span<const std::byte> bytes, std::string_view what);

// The top-left rows x cols block of `matrix`, as float32 row-major.
Bytes encode_float32_matrix(const Eigen::MatrixXd& matrix, int rows, int cols);
Bytes encode_float32_matrix(const Eigen::MatrixXd& matrix);
Eigen::MatrixXd decode_float32_matrix(std::span<const std::byte> bytes, int rows, int cols,
                                      std::string_view what);
// The top-left block of a stored rows x cols float32 matrix, reading only its rows.
Eigen::MatrixXd decode_float32_block(std::span<const std::byte> bytes, int rows, int cols,
                                     int block, std::string_view what);

// Values in the strict lower triangle of a size x size matrix.
std::size_t lower_triangle_count(int size);

// The strict lower triangle of the top-left size x size block of `matrix`, as float32.
// Throws StoreError naming `what` unless that block is symmetric with a zero diagonal
// once rounded to float32 (the layout would lose the other triangle otherwise).
Bytes encode_float32_lower_triangle(const Eigen::MatrixXd& matrix, int size, std::string_view what);
// The top-left block x block of a stored size x size lower triangle, as the full
// symmetric matrix with a zero diagonal; reads only the first rows.
Eigen::MatrixXd decode_float32_lower_triangle(std::span<const std::byte> bytes, int size, int block,
                                              std::string_view what);
// Byte-wise conversion of a stored size x size row-major float32 matrix (versions 1 and
// 2) to its strict lower triangle (version 3), for the migration.
Bytes float32_matrix_to_lower_triangle(std::span<const std::byte> bytes, int size,
                                       std::string_view what);

}  // namespace isopart
