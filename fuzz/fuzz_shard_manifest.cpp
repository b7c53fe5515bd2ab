// libFuzzer target for the sharded collection's manifest (collection/shard_manifest.cpp):
// the bytes are parsed as shards.json, and an accepted manifest is checked for what the
// reader promises (shard names plain and unique, at least one, a recorded count at least
// 1). Refusing the input with std::runtime_error is fine; a crash, a sanitizer report, a
// hang or a broken promise is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <string_view>

#include "shard_manifest.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace isopart;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const ShardManifest manifest = shard_manifest_from_text(bytes, "fuzz/shards.json");
    const std::set<std::string> unique(manifest.shards.begin(), manifest.shards.end());
    if (manifest.shards.empty() || unique.size() != manifest.shards.size()) std::abort();
    for (const std::string& shard : manifest.shards)
      if (shard.empty() || shard == "." || shard == ".." ||
          shard.find_first_of("/\\") != std::string::npos || shard.find('\0') != std::string::npos)
        std::abort();
    if (manifest.recorded_shard_count && *manifest.recorded_shard_count < 1) std::abort();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
