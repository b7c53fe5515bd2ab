// 64-bit FNV-1a over a file's bytes, read in chunks.
#include "content_hash.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace isopart {

std::uint64_t fnv1a64(std::span<const char> bytes, std::uint64_t state) {
  constexpr std::uint64_t prime = 0x100000001b3ull;
  for (char c : bytes) {
    state ^= static_cast<unsigned char>(c);
    state *= prime;
  }
  return state;
}

FileHash hash_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error(fmt::format("{}: cannot read ({})", path, std::strerror(errno)));
  std::vector<char> chunk(1 << 20);
  std::uint64_t state = fnv1a64({});
  FileHash result;
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    state = fnv1a64(std::span(chunk.data(), got), state);
    result.size += static_cast<std::int64_t>(got);
  }
  if (in.bad()) throw std::runtime_error(fmt::format("{}: read error", path));
  result.hash = fmt::format("fnv1a64:{:016x}", state);
  return result;
}

}  // namespace isopart
