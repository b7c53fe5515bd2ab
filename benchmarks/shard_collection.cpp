// A large collection fast to index, for measuring sharded indexing and queries
// (scripts/shard-scaling): COUNT small closed shapes, icospheres (642 vertices) stretched
// along three random axes and bumped, each distinct; plus query.off, a noisy copy of one
// of them (the hit every query must find first).
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <filesystem>
#include <random>

#include "mesh_io.hpp"
#include "primitive_meshes.hpp"

namespace {

isopart::Mesh varied_shape(const isopart::Mesh& sphere, std::mt19937& rng) {
  std::uniform_real_distribution<double> stretch(0.5, 1.8), angle(0, 3.14159265358979),
      bump(-0.06, 0.06);
  const Eigen::Matrix3d rotation = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  const Eigen::Vector3d axes(stretch(rng), stretch(rng), stretch(rng));
  // A few smooth bumps, so that extremities differ beyond the ellipsoid's.
  std::uniform_real_distribution<double> coordinate(-1, 1);
  std::vector<Eigen::Vector3d> centres(4);
  for (auto& c : centres)
    c = Eigen::Vector3d(coordinate(rng), coordinate(rng), coordinate(rng)).normalized();
  std::vector<double> heights(4);
  for (double& h : heights) h = 6 * bump(rng);
  isopart::Mesh mesh = sphere;
  for (auto& p : mesh.positions) {
    double scale = 1;
    for (int c = 0; c < 4; ++c) scale += heights[c] * std::exp(-8 * (p - centres[c]).squaredNorm());
    p = rotation * (p * scale).cwiseProduct(axes);
  }
  return mesh;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes COUNT distinct small shapes and query.off into OUTDIR"};
  std::string out;
  int count = 2000, subdivisions = 3, query_of = 1234;
  unsigned seed = 16;
  app.add_option("OUTDIR", out)->required();
  app.add_option("COUNT", count)->check(CLI::PositiveNumber);
  app.add_option("--subdivisions", subdivisions, "icosphere refinement (3: 642 vertices)");
  app.add_option("--query-of", query_of, "the shape query.off is a noisy copy of");
  app.add_option("--seed", seed);
  CLI11_PARSE(app, argc, argv);

  const std::filesystem::path folder = std::filesystem::path(out) / "shapes";
  std::filesystem::create_directories(folder);
  const isopart::Mesh sphere = isopart::icosphere(subdivisions);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 0.004);
  for (int k = 0; k < count; ++k) {
    isopart::Mesh mesh = varied_shape(sphere, rng);
    isopart::write_off(mesh, (folder / fmt::format("shape_{:05d}.off", k)).string());
    if (k == query_of % count) {
      for (auto& p : mesh.positions) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      isopart::write_off(mesh, (std::filesystem::path(out) / "query.off").string());
    }
  }
  fmt::print("{} shapes in {}, query.off from shape_{:05d}\n", count, folder.string(),
             query_of % count);
}
