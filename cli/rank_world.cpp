#include "rank_world.hpp"

#include <fmt/core.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "report_format.hpp"
#ifdef ISOPART_WITH_MPI
#include "mpi_rank_group.hpp"
#endif

namespace isopart_cli {
namespace {

// The world size mpirun (Open MPI, or a PMI launcher) gives its processes; 0 when not
// started by one.
int launcher_world_size() {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* value = std::getenv(variable)) return std::atoi(value);
  return 0;
}

}  // namespace

std::unique_ptr<isopart::RankGroup> join_rank_world() {
  const int world = launcher_world_size();
#ifdef ISOPART_WITH_MPI
  if (world > 0) return isopart::join_mpi_world();
#else
  if (world > 1)
    throw std::runtime_error(fmt::format(
        "started by mpirun with {} ranks, but this isopart was built without MPI (install "
        "libopenmpi-dev and rebuild), or run it without mpirun",
        world));
#endif
  return std::make_unique<isopart::LocalGroup>();
}

void run_on_ranks(isopart::RankGroup& group, const std::function<void()>& body) {
  try {
    body();
  } catch (const isopart::GroupFailure& failure) {
    // Rank 0 says it before any rank exits: mpirun ends the whole job at the first non-zero
    // exit, which could otherwise cut rank 0 off before its line is written.
    if (failure.report()) {
      fmt::print(stderr, "isopart: {}\n", printable(failure.what()));
      std::fflush(stderr);
    }
    isopart::Message said;
    group.broadcast(said, 0);
    throw ExitStatus{1};
  } catch (const ExitStatus&) {
    throw;
  } catch (const std::exception& e) {
    if (group.size() == 1) throw;
    fmt::print(stderr, "isopart: rank {}: {}\n", group.rank(), printable(e.what()));
    std::fflush(stderr);
    group.abort(1);
  }
}

}  // namespace isopart_cli
