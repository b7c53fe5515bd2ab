// The processes a `--shards` command runs on: mpirun's ranks when isopart was started by
// mpirun and built with MPI, else this process alone.
#pragma once

#include <functional>
#include <memory>

#include "rank_group.hpp"

namespace isopart_cli {

// Throws std::runtime_error when started by mpirun with several ranks in a build without
// MPI (each process would otherwise do the whole job).
std::unique_ptr<isopart::RankGroup> join_rank_world();

// Runs `body` on every rank. A GroupFailure becomes rank 0's error message (the others end
// with status 1, silently); any other exception on one rank of several is printed with
// the rank and ends every rank (MPI_Abort), since the others may be waiting for it.
void run_on_ranks(isopart::RankGroup& group, const std::function<void()>& body);

}  // namespace isopart_cli
