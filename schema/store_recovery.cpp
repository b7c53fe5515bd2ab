#include "store_recovery.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "store.hpp"

namespace isopart {
namespace {

// Records per transaction: a few megabytes in memory at most.
constexpr std::size_t copy_batch = 16;

// The temporary database and any journal files SQLite left beside it.
void remove_temporary(const std::string& temporary) {
  std::error_code ignored;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"})
    std::filesystem::remove(temporary + suffix, ignored);
}

}  // namespace

RecoveryReport recover_store(const std::string& source, const std::string& destination) {
  std::error_code error;
  if (std::filesystem::exists(std::filesystem::symlink_status(destination, error)))
    throw StoreError(fmt::format("{}: exists; recover writes a new database", destination));
  Store damaged =
      Store::open(source, {.create_if_missing = false, .read_only = true, .salvage = true});
  const std::string temporary = fmt::format("{}.recovering-{}", destination, ::getpid());
  remove_temporary(temporary);
  RecoveryReport report;
  try {
    {
      Store recovered = Store::open(temporary);
      ReadableShapes readable = damaged.readable_shapes();
      report.unreadable = std::move(readable.unreadable);
      std::vector<StoredShape> batch;
      const auto flush = [&] {
        recovered.put_batch(batch);
        report.shapes_copied += static_cast<int>(batch.size());
        batch.clear();
      };
      for (const ShapeListing& shape : readable.shapes) {
        try {
          std::optional<StoredShape> record = damaged.get_valid(shape.name);
          if (!record) continue;  // removed meanwhile
          batch.push_back(std::move(*record));
        } catch (const StoreError& e) {
          report.lost.push_back({shape.name, shape.source_path, e.what()});
          continue;
        }
        if (batch.size() == copy_batch) flush();
      }
      flush();
    }  // closed: its WAL is checkpointed into the file and removed
    if (::link(temporary.c_str(), destination.c_str()) != 0)
      throw StoreError(
          fmt::format("{}: cannot create database: {}", destination, std::strerror(errno)));
  } catch (...) {
    remove_temporary(temporary);
    throw;
  }
  remove_temporary(temporary);
  return report;
}

}  // namespace isopart
