#include "whole_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace isopart {

namespace {

std::atomic<unsigned> temporary_serial{0};

}  // namespace

void write_whole_file(const std::string& path, std::string_view content) {
  namespace fs = std::filesystem;
  struct stat existing {};
  if (::lstat(path.c_str(), &existing) == 0 && S_ISLNK(existing.st_mode))
    throw std::runtime_error(path + ": exists as a symbolic link; not written through");
  const fs::path target(path);
  const fs::path folder = target.parent_path();
  std::string temporary;
  int fd = -1;
  for (int attempt = 0; fd < 0 && attempt < 100; ++attempt) {
    std::string name = ".";  // appended (GCC 12 warns falsely on "." + a string)
    name += target.filename().string();
    name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(temporary_serial++);
    temporary = (folder / name).string();
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    std::error_code ignored;
    if (!folder.empty() && !fs::is_directory(folder, ignored))
      throw std::runtime_error(path + ": cannot open for writing (folder " + folder.string() +
                               " does not exist)");
    throw std::runtime_error(path + ": cannot open for writing");
  }
  int error = 0;
  for (std::size_t done = 0; done < content.size() && error == 0;) {
    const ssize_t wrote = ::write(fd, content.data() + done, content.size() - done);
    if (wrote < 0 && errno != EINTR) error = errno;
    if (wrote > 0) done += static_cast<std::size_t>(wrote);
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && ::rename(temporary.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    throw std::runtime_error(path + ": write failed (" + std::strerror(error) + ")");
  }
}

}  // namespace isopart
