#include "allocator_policy.hpp"

#include <cstdlib>  // defines __GLIBC__ where the C library is glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace isopart {

void retain_freed_memory() {
#if defined(__GLIBC__)
  // 32 MiB is the largest mmap threshold glibc accepts on 64-bit systems; blocks above it
  // are still mapped one by one. A description stays below it: at the vertex budget of
  // 100K vertices its largest buffer, the face directions, takes about 26 MB.
  // Setting either value turns off glibc's own adjustment of both, so both are set.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
#endif
}

}  // namespace isopart
