// Helpers for the store and indexer tests: temporary folders, small test meshes written
// as OFF files, bitwise comparisons, and running the isopart executable.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesh.hpp"
#include "mesh_io.hpp"
#include "primitive_meshes.hpp"
#include "shape_descriptor.hpp"

extern char** environ;

namespace isopart_test {

// A fresh folder under the system temporary folder, removed with its contents.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "isopart_test_XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// The mesh with each axis scaled by `stretch`, so that different stretches of one mesh
// give different shapes.
inline isopart::Mesh stretched(isopart::Mesh mesh, const Eigen::Vector3d& stretch) {
  for (auto& p : mesh.positions) p = p.cwiseProduct(stretch);
  return mesh;
}

// Writes `count` distinct small meshes shape_000.off, shape_001.off, ... into `folder`.
inline void write_test_collection(const std::filesystem::path& folder, int count,
                                  int subdivisions = 2) {
  std::filesystem::create_directories(folder);
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d stretch(1.0 + 0.05 * (k % 10), 1.0 + 0.07 * (k / 10), 0.8);
    char name[32];
    std::snprintf(name, sizeof name, "shape_%03d.off", k);
    isopart::write_off(stretched(isopart::icosphere(subdivisions), stretch),
                       (folder / name).string());
  }
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream content;
  content << in.rdbuf();
  return content.str();
}

// The shared data's bunny rescaled by `scale`, written as FOLDER/small.off (as loaded), and
// the ground truth of `isopart match --gt` for it, FOLDER/truth.txt: line v is the bunny
// file's vertex of the copy's vertex v.
struct ScaledBunny {
  std::string bunny, small, truth;  // paths
  isopart::Mesh mesh;               // the bunny as loaded
};
inline ScaledBunny write_scaled_bunny(const std::filesystem::path& folder, double scale) {
  ScaledBunny b{std::string(ISOPART_TEST_DATA) + "/bunny.off",
                (folder / "small.off").string(),
                (folder / "truth.txt").string(),
                {}};
  b.mesh = isopart::load_mesh(b.bunny).mesh;
  isopart::write_off(isopart::scaled(b.mesh, scale), b.small);
  std::string lines;
  for (int v = 0; v < b.mesh.vertex_count(); ++v)
    lines += std::to_string(b.mesh.file_vertex_id(v)) + "\n";
  write_text(b.truth, lines);
  return b;
}

inline bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

inline bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!same_bits(a.data()[i], b.data()[i])) return false;
  return true;
}

inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_bits(a[i], b[i])) return false;
  return true;
}

inline bool same_bits(const std::vector<Eigen::Vector3d>& a,
                      const std::vector<Eigen::Vector3d>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!same_bits(a[i][k], b[i][k])) return false;
  return true;
}

// x rounded to the nearest float32. Through a volatile: GCC 12.2 at -O2 and above
// compiled `v[k] = static_cast<float>(v[k])` over the coordinates of Eigen::Vector3d
// into code that left x and y unrounded (z was rounded); plain arrays were not affected.
inline double to_float32(double x) {
  volatile float rounded = static_cast<float>(x);
  return rounded;
}

// The descriptor as the store keeps it (schema/blob_codec.hpp): geodesics, insertion
// radii, positions and normals rounded to float32.
inline isopart::ShapeDescriptor at_store_precision(isopart::ShapeDescriptor d) {
  for (Eigen::Index k = 0; k < d.samples.geodesics.size(); ++k)
    d.samples.geodesics.data()[k] = to_float32(d.samples.geodesics.data()[k]);
  for (double& r : d.samples.insertion_radii) r = to_float32(r);
  for (auto* vectors :
       {&d.sample_positions, &d.sample_normals, &d.surface.positions, &d.surface.normals})
    for (Eigen::Vector3d& v : *vectors)
      for (int k = 0; k < 3; ++k) v[k] = to_float32(v[k]);
  return d;
}

// Starts `command` (command[0] is the executable's path) with stdin from /dev/null and
// stdout and stderr sent to files; returns its pid.
inline pid_t spawn_command(const std::vector<std::string>& command, const std::string& out_file,
                           const std::string& err_file) {
  std::vector<std::string> argv_strings = command;
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int result = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (result != 0) throw std::runtime_error("posix_spawn failed for " + command[0]);
  return pid;
}

// The isopart executable with `arguments`.
inline pid_t spawn_isopart(const std::vector<std::string>& arguments, const std::string& out_file,
                           const std::string& err_file) {
  std::vector<std::string> command = {ISOPART_BINARY};
  command.insert(command.end(), arguments.begin(), arguments.end());
  return spawn_command(command, out_file, err_file);
}

struct ProcessResult {
  int exit_code = -1;  // -1 when ended by a signal
  std::string out;
  std::string err;
};

// Runs `command` to the end.
inline ProcessResult run_command(const std::vector<std::string>& command) {
  TempDir scratch;
  const pid_t pid = spawn_command(command, scratch / "out", scratch / "err");
  int status = 0;
  waitpid(pid, &status, 0);
  ProcessResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = read_text(scratch / "out");
  result.err = read_text(scratch / "err");
  return result;
}

// Runs isopart to the end.
inline ProcessResult run_isopart(const std::vector<std::string>& arguments) {
  std::vector<std::string> command = {ISOPART_BINARY};
  command.insert(command.end(), arguments.begin(), arguments.end());
  return run_command(command);
}

}  // namespace isopart_test
