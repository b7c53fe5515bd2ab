// Content hash of a file (64-bit FNV-1a over its bytes): what tells an unchanged file
// from a changed one between indexing runs.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace isopart {

struct FileHash {
  std::string hash;  // "fnv1a64:" + 16 lowercase hex digits
  std::int64_t size = 0;
};

// Throws std::runtime_error "PATH: cannot read (reason)".
FileHash hash_file(const std::string& path);

std::uint64_t fnv1a64(std::span<const char> bytes, std::uint64_t state = 0xcbf29ce484222325ull);

}  // namespace isopart
