// The processes that answer one sharded command together: MPI ranks (mpi/), or this
// process alone (LocalGroup). The query and the indexer see only this interface, so that
// nothing outside mpi/ includes mpi.h and the sharded code runs without a cluster.
// Every operation is collective: all ranks call it, in the same order.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace isopart {

// A message: bytes in a string (see sharded_wire.hpp for the encoding).
using Message = std::string;

// A non-blocking element-wise minimum over all ranks (MPI_Iallreduce, MPI_MIN).
class PendingMinimum {
 public:
  virtual ~PendingMinimum() = default;
  // True once every rank's values are in; never blocks.
  virtual bool test() = 0;
  // The minimum, valid once test() returned true.
  virtual const std::vector<double>& values() const = 0;
};

class RankGroup {
 public:
  virtual ~RankGroup() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // `message` of rank `root` everywhere.
  virtual void broadcast(Message& message, int root) = 0;
  // At `root`: every rank's message, by rank; elsewhere empty.
  virtual std::vector<Message> gather(const Message& message, int root) = 0;
  virtual std::unique_ptr<PendingMinimum> start_minimum(std::vector<double> values) = 0;
  // Ends every rank at once (a failure on one rank the others cannot learn of).
  [[noreturn]] virtual void abort(int exit_code) = 0;
};

// This process alone: rank 0 of 1.
class LocalGroup final : public RankGroup {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void broadcast(Message&, int) override {}
  std::vector<Message> gather(const Message& message, int) override { return {message}; }
  std::unique_ptr<PendingMinimum> start_minimum(std::vector<double> values) override;
  [[noreturn]] void abort(int exit_code) override;
};

// Thrown on every rank when some rank failed at an agreement point: rank 0's carries the
// failing ranks' messages (what to print), the others' carry none.
class GroupFailure : public std::runtime_error {
 public:
  GroupFailure(const std::string& message, bool report)
      : std::runtime_error(message), report_(report) {}
  bool report() const { return report_; }

 private:
  bool report_;
};

// An agreement point: each rank says whether its last step failed; if any did, every rank
// throws GroupFailure (rank 0's naming the first failure, in rank order).
void agree(RankGroup& group, const std::optional<std::string>& failure);

}  // namespace isopart
