// The mirror map from landmark pairs against a posed synthetic class, whose connectivity
// carries the exact mirror map. A posed body is only nearly isometric to its mirror image
// (the two sides are posed differently) and heat-method distances are approximate, so the
// landmark descriptor's minimum lies near, not at, the exact image: a brute-force
// minimisation over all vertices lands as far off as the local one (mean 0.024 sqrt(area)
// with 12 pairs on the human).
#include <catch2/catch.hpp>
#include <numeric>

#include "class_model.hpp"
#include "creature_catalog.hpp"
#include "farthest_point_sampling.hpp"
#include "landmark_mirror.hpp"

using namespace isopart;

namespace {

struct MirrorAgreement {
  double mean = 0;      // mean |x(found) - x(exact)| / sqrt(area)
  double within = 0;    // fraction of vertices with that below 0.05
  int exact_count = 0;  // vertices mapped exactly
};

MirrorAgreement agreement(const Mesh& mesh, const std::vector<int>& found,
                          const std::vector<int>& exact) {
  MirrorAgreement a;
  const double unit = std::sqrt(surface_area(mesh));
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const double e = (mesh.positions[found[v]] - mesh.positions[exact[v]]).norm() / unit;
    a.mean += e;
    a.within += e <= 0.05;
    a.exact_count += found[v] == exact[v];
  }
  a.mean /= mesh.vertex_count();
  a.within /= mesh.vertex_count();
  return a;
}

}  // namespace

TEST_CASE("landmark mirror: twelve landmark pairs give a posed class's mirror map to a few percent",
          "[landmark_mirror][synth]") {
  for (const std::string name : {"human", "cat"}) {
    synth::SymmetricMeshingParams meshing;
    meshing.target_vertices = 2500;
    const synth::ClassModel model = synth::build_class_model(synth::creature_class(name), meshing);
    const synth::PosedShape posed = synth::class_pose(model, 3, 1);
    const auto solver = make_geodesic_solver(posed.mesh, GeodesicBackend::heat);
    SamplingParams sampling;
    sampling.max_samples = 12;
    const SampleSequence samples = farthest_point_sequence(posed.mesh, *solver, sampling);
    std::vector<std::pair<int, int>> pairs;
    for (const int v : samples.vertices) pairs.emplace_back(v, model.mirror[v]);

    const std::vector<int> found = mirror_from_landmarks(posed.mesh, *solver, pairs);
    REQUIRE(found.size() == model.mirror.size());
    const MirrorAgreement a = agreement(posed.mesh, found, model.mirror);
    INFO(name << ": mean " << a.mean << ", within 0.05: " << a.within << ", exact " << a.exact_count
              << " of " << posed.mesh.vertex_count());
    CHECK(a.mean < 0.035);
    CHECK(a.within > 0.75);
    // The identity is no mirror: against it the same measure is far off.
    std::vector<int> identity(found.size());
    std::iota(identity.begin(), identity.end(), 0);
    CHECK(agreement(posed.mesh, identity, model.mirror).mean > 5 * a.mean);
  }
}

TEST_CASE("landmark mirror: no pairs or a vertex out of range is refused", "[landmark_mirror]") {
  const synth::ClassModel model = [] {
    synth::SymmetricMeshingParams meshing;
    meshing.target_vertices = 600;
    return synth::build_class_model(synth::creature_class("cat"), meshing);
  }();
  const auto solver = make_geodesic_solver(model.rest, GeodesicBackend::dijkstra);
  CHECK_THROWS_AS(mirror_from_landmarks(model.rest, *solver, {}), std::invalid_argument);
  CHECK_THROWS_AS(mirror_from_landmarks(model.rest, *solver, {{0, model.rest.vertex_count()}}),
                  std::invalid_argument);
}
