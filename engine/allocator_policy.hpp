// How the process's allocator treats large blocks. A description allocates and frees many
// blocks of megabytes: while the heat solver is built (CGAL's meshes, the layout, the
// operators, the ordering and the factors, with their temporaries) and then once per batch of
// geodesic solves (at 50K vertices and eight sources, 3.3 MB of heat and 13 MB of face directions).
// glibc serves each block above its mmap threshold from fresh pages and returns it to the kernel
// when freed, so each pays for page faults and for the kernel's zeroing of pages that are then
// overwritten. Executables call this once at start; the engine never does (it is a process policy,
// not a geometry one).
#pragma once

namespace isopart {

// Serves large blocks from the heap and keeps freed memory there for the next request
// instead of unmapping it. A no-op where the C library is not glibc.
void retain_freed_memory();

}  // namespace isopart
