// The lengthening of depth noise against flat and curved meshes whose noise is known, and
// the descriptor of a noisy scan against the flat distances it stands for.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "noise_lengthening.hpp"
#include "primitive_meshes.hpp"
#include "scan_boundary.hpp"
#include "shape_descriptor.hpp"

using namespace isopart;

namespace {

double summed_edge_length(const Mesh& mesh) {
  double sum = 0;
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i)
      sum += (mesh.positions[t[i]] - mesh.positions[t[(i + 1) % 3]]).norm();
  return sum;
}

// The disc with each vertex raised by a normal draw of deviation `sigma` (depth noise seen
// from above).
Mesh raised(const Mesh& disc, double sigma, unsigned seed) {
  Mesh noisy = disc;
  std::mt19937 random(seed);
  std::normal_distribution<double> depth(0.0, sigma);
  for (auto& p : noisy.positions) p.z() += depth(random);
  return noisy;
}

// The icosphere's upper half (faces with every corner at z >= 0): an open, curved mesh.
Mesh hemisphere(int subdivisions) {
  const Mesh sphere = icosphere(subdivisions);
  Mesh cap;
  std::vector<int> index(sphere.vertex_count(), -1);
  for (const auto& t : sphere.triangles) {
    if (sphere.positions[t[0]].z() < 0 || sphere.positions[t[1]].z() < 0 ||
        sphere.positions[t[2]].z() < 0)
      continue;
    std::array<int, 3> face{};
    for (int i = 0; i < 3; ++i) {
      if (index[t[i]] < 0) {
        index[t[i]] = cap.vertex_count();
        cap.positions.push_back(sphere.positions[t[i]]);
      }
      face[i] = index[t[i]];
    }
    cap.triangles.push_back(face);
  }
  return cap;
}

}  // namespace

TEST_CASE("a flat mesh has no noise lengthening, however its vertices lie", "[noise]") {
  Mesh disc = flat_disc(1.0, 30);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);  // a third of an edge
  for (auto& p : disc.positions)
    if (p.norm() < 0.99) p += Eigen::Vector3d(jitter(random), jitter(random), 0);
  // Smoothing moves the jittered vertices in the plane (an edge-length ratio would see it).
  CHECK(noise_lengthening(disc, boundary_vertices(disc)) == Approx(1.0).margin(1e-12));
}

TEST_CASE("noise lengthening measures the rise of depth noise", "[noise]") {
  const Mesh disc = flat_disc(1.0, 30);  // edges about 0.033 long
  for (const double sigma : {0.003, 0.006}) {
    const Mesh noisy = raised(disc, sigma, 11);
    const double truth = summed_edge_length(noisy) / summed_edge_length(disc);
    const double estimate = noise_lengthening(noisy, boundary_vertices(noisy));
    INFO("sigma " << sigma << ": edges lengthened " << truth << ", estimated " << estimate);
    CHECK(truth > 1.004);  // the noise is not negligible
    CHECK(estimate - 1 == Approx(truth - 1).epsilon(0.2));
  }
}

TEST_CASE("a smooth curved scan barely lengthens, a noisy one does", "[noise]") {
  const Mesh cap = hemisphere(4);  // edges about 0.08 long on the unit sphere
  const double clean = noise_lengthening(cap, boundary_vertices(cap));
  CHECK(clean >= 1.0);
  CHECK(clean < 1.002);
  Mesh noisy = cap;
  std::mt19937 random(3);
  std::normal_distribution<double> depth(0.0, 0.01);
  for (auto& p : noisy.positions) p *= 1 + depth(random);  // noise along the normal
  const double truth = summed_edge_length(noisy) / summed_edge_length(cap);
  INFO("edges lengthened " << truth << ", estimated "
                           << noise_lengthening(noisy, boundary_vertices(noisy)));
  CHECK(noise_lengthening(noisy, boundary_vertices(noisy)) - 1 == Approx(truth - 1).epsilon(0.3));
}

TEST_CASE("a noisy scan's descriptor keeps the distances of the flat surface", "[noise]") {
  const Mesh disc = flat_disc(1.0, 30);
  const Mesh noisy = raised(disc, 0.006, 5);
  const ShapeDescriptor shape = describe_shape(noisy, DescriptorParams{});
  REQUIRE(shape.noise_lengthening > 1.01);
  // Truth: straight lines in the plane between the samples' positions.
  double raw_error = 0, corrected_error = 0;
  int pairs = 0;
  const auto& g = shape.samples.geodesics;
  for (int i = 0; i < shape.samples.size(); ++i)
    for (int j = i + 1; j < shape.samples.size(); ++j) {
      const Eigen::Vector3d a = shape.sample_positions[i], b = shape.sample_positions[j];
      const double line = std::hypot(a.x() - b.x(), a.y() - b.y());
      if (line < 0.3) continue;
      raw_error += std::abs(g(i, j) * shape.noise_lengthening / line - 1);
      corrected_error += std::abs(g(i, j) / line - 1);
      ++pairs;
    }
  REQUIRE(pairs > 100);
  INFO("mean relative error: mesh " << raw_error / pairs << ", corrected "
                                    << corrected_error / pairs);
  CHECK(corrected_error < 0.5 * raw_error);
}

TEST_CASE("a closed mesh's descriptor is taken as it is", "[noise]") {
  const ShapeDescriptor sphere = describe_shape(icosphere(3), DescriptorParams{});
  CHECK(sphere.noise_lengthening == 1.0);
}

TEST_CASE("rescaling a descriptor is describing the scaled mesh", "[noise]") {
  const Mesh sphere = icosphere(3);
  Mesh doubled = sphere;
  for (auto& p : doubled.positions) p *= 2;
  ShapeDescriptor rescaled = describe_shape(sphere, DescriptorParams{});
  rescale_intrinsic(rescaled, 2);
  const ShapeDescriptor truth = describe_shape(doubled, DescriptorParams{});
  REQUIRE(rescaled.samples.vertices == truth.samples.vertices);
  CHECK(rescaled.area == Approx(truth.area).epsilon(1e-12));
  CHECK(rescaled.samples.max_geodesic == Approx(truth.samples.max_geodesic).epsilon(1e-9));
  CHECK((rescaled.samples.geodesics - truth.samples.geodesics).cwiseAbs().maxCoeff() <
        1e-9 * truth.samples.max_geodesic);
  for (int i = 0; i < truth.samples.size(); ++i)
    CHECK(rescaled.samples.insertion_radii[i] ==
          Approx(truth.samples.insertion_radii[i]).epsilon(1e-9));
}
