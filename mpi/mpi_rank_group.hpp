// The MPI implementation of RankGroup (query/rank_group.hpp): the only code that includes
// mpi.h. Built when Open MPI is found (CMake option ISOPART_MPI); defines ISOPART_WITH_MPI
// for what links it.
#pragma once

#include <memory>

#include "rank_group.hpp"

namespace isopart {

// MPI_COMM_WORLD, MPI initialised with MPI_THREAD_FUNNELED (only the thread that joined
// calls MPI; scans run on others) and finalised when the group is destroyed. Once per
// process.
std::unique_ptr<RankGroup> join_mpi_world();

}  // namespace isopart
