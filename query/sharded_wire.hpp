// The messages of a sharded query: little-endian-as-the-machine packed values (the ranks
// of one job run one build on one architecture), read back in the order written. Doubles
// travel bit for bit, so that a record gathered from another rank is the record stored.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rank_group.hpp"
#include "stored_shape.hpp"

namespace isopart {

class WireWriter {
 public:
  void put_int(std::int64_t value);
  void put_double(double value);
  void put_string(std::string_view text);
  void put_ints(const std::vector<int>& values);
  void put_doubles(const std::vector<double>& values);
  void put_vectors3(const std::vector<Eigen::Vector3d>& values);
  void put_matrix(const Eigen::MatrixXd& matrix);
  Message& message() { return message_; }

 private:
  void put_bytes(const void* data, std::size_t size);
  Message message_;
};

// Throws std::runtime_error on a message shorter than what is read from it.
class WireReader {
 public:
  explicit WireReader(std::string_view message) : rest_(message) {}
  std::int64_t get_int();
  double get_double();
  std::string get_string();
  std::vector<int> get_ints();
  std::vector<double> get_doubles();
  std::vector<Eigen::Vector3d> get_vectors3();
  Eigen::MatrixXd get_matrix();
  bool at_end() const { return rest_.empty(); }

 private:
  void get_bytes(void* data, std::size_t size);
  std::size_t get_count(std::size_t element_size);
  std::string_view rest_;
};

void put_stored_shape(WireWriter& out, const StoredShape& shape);
StoredShape get_stored_shape(WireReader& in);

}  // namespace isopart
