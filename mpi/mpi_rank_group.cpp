#include "mpi_rank_group.hpp"

#include <mpi.h>

#include <cstdint>
#include <limits>
#include <stdexcept>

namespace isopart {
namespace {

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

int message_size(const Message& message) {
  if (message.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("MPI: message over 2 GiB");
  return static_cast<int>(message.size());
}

class MpiMinimum final : public PendingMinimum {
 public:
  explicit MpiMinimum(std::vector<double> values)
      : sent_(std::move(values)), received_(sent_.size()) {
    check(MPI_Iallreduce(sent_.data(), received_.data(), static_cast<int>(sent_.size()), MPI_DOUBLE,
                         MPI_MIN, MPI_COMM_WORLD, &request_),
          "MPI_Iallreduce");
  }
  ~MpiMinimum() override {
    if (!done_) MPI_Wait(&request_, MPI_STATUS_IGNORE);
  }
  MpiMinimum(const MpiMinimum&) = delete;
  MpiMinimum& operator=(const MpiMinimum&) = delete;

  bool test() override {
    if (!done_) {
      int flag = 0;
      check(MPI_Test(&request_, &flag, MPI_STATUS_IGNORE), "MPI_Test");
      done_ = flag != 0;
    }
    return done_;
  }
  const std::vector<double>& values() const override { return received_; }

 private:
  std::vector<double> sent_, received_;
  MPI_Request request_{};
  bool done_ = false;
};

class MpiWorld final : public RankGroup {
 public:
  MpiWorld() {
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    if (provided < MPI_THREAD_FUNNELED) {
      MPI_Finalize();
      throw std::runtime_error("MPI: the library does not allow threads (MPI_THREAD_FUNNELED)");
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiWorld() override { MPI_Finalize(); }
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void broadcast(Message& message, int root) override {
    std::int64_t size = static_cast<std::int64_t>(message.size());
    check(MPI_Bcast(&size, 1, MPI_INT64_T, root, MPI_COMM_WORLD), "MPI_Bcast");
    message.resize(static_cast<std::size_t>(size));
    check(MPI_Bcast(message.data(), message_size(message), MPI_CHAR, root, MPI_COMM_WORLD),
          "MPI_Bcast");
  }

  std::vector<Message> gather(const Message& message, int root) override {
    int size = message_size(message);
    std::vector<int> sizes(rank_ == root ? size_ : 0);
    check(MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, root, MPI_COMM_WORLD),
          "MPI_Gather");
    std::vector<int> offsets(sizes.size());
    long long total = 0;
    for (std::size_t r = 0; r < sizes.size(); ++r) {
      offsets[r] = static_cast<int>(total);
      total += sizes[r];
    }
    if (total > std::numeric_limits<int>::max())
      throw std::runtime_error("MPI: gathered messages over 2 GiB");
    std::string all(static_cast<std::size_t>(total), '\0');
    check(MPI_Gatherv(message.data(), size, MPI_CHAR, all.data(), sizes.data(), offsets.data(),
                      MPI_CHAR, root, MPI_COMM_WORLD),
          "MPI_Gatherv");
    std::vector<Message> messages;
    for (std::size_t r = 0; r < sizes.size(); ++r)
      messages.push_back(all.substr(offsets[r], sizes[r]));
    return messages;
  }

  std::unique_ptr<PendingMinimum> start_minimum(std::vector<double> values) override {
    return std::make_unique<MpiMinimum>(std::move(values));
  }

  [[noreturn]] void abort(int exit_code) override {
    MPI_Abort(MPI_COMM_WORLD, exit_code);
    std::abort();
  }

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace

std::unique_ptr<RankGroup> join_mpi_world() {
  return std::make_unique<MpiWorld>();
}

}  // namespace isopart
