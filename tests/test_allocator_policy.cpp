// The process's allocator policy (engine/allocator_policy.hpp): once it is set, a block of
// tens of megabytes comes from the heap rather than from a mapping of its own, and freeing
// it keeps the memory in the heap for the next one. Without the policy glibc maps such a
// block (its mmap threshold starts at 128 KiB and rises only after a block that large was
// mapped and freed) and returns it to the kernel when it is freed.
#include <catch2/catch.hpp>
#include <cstdlib>

#include "allocator_policy.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

// Elsewhere the policy is a no-op; under AddressSanitizer (scripts/test-sanitize) the
// sanitizer's allocator serves every block and ignores it.
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
TEST_CASE("after retain_freed_memory a large block is served and kept by the heap", "[allocator]") {
  isopart::retain_freed_memory();
  // Just below the largest threshold glibc accepts (32 MiB), the one the policy sets.
  const std::size_t size = 31u << 20;
  const std::size_t mappings_before = mallinfo2().hblks;
  void* block = std::malloc(size);
  REQUIRE(block != nullptr);
  static_cast<volatile char*>(block)[size - 1] = 1;  // used, so the compiler keeps the call
  CHECK(mallinfo2().hblks == mappings_before);
  std::free(block);
  CHECK(mallinfo2().fordblks >= size);  // free bytes still held by the heap
}
#endif
