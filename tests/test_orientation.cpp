// Orientation consistency tells a map from its mirror image, and the orientation step
// reduces left/right flips against the paper's rule (issue 7), on synthetic symmetric
// classes whose mirror maps are known.
#include <catch2/catch.hpp>
#include <map>

#include "evaluation.hpp"
#include "match.hpp"
#include "mesh_io.hpp"
#include "orientation.hpp"
#include "synth_collection.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
namespace fs = std::filesystem;

namespace {

struct Shape {
  Mesh mesh;
  ShapeDescriptor descriptor;
  std::vector<int> ground_truth;  // file vertex -> class vertex (identity for completes)
  std::vector<int> mirror;        // class vertex -> mirror class vertex
  std::string label;
};

// Dense map made from the truth: each source sample to the target sample nearest (in
// space) to its true image, or to the mirror of its true image.
std::vector<std::pair<int, int>> truth_map(const Shape& source, const Shape& target,
                                           bool mirrored) {
  const std::vector<int> internal = internal_vertex_of_file_vertex(target.mesh);
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < std::min(60, source.descriptor.samples.size()); ++i) {
    int image = source.ground_truth[source.descriptor.sample_file_vertex_ids[i]];
    if (mirrored) image = source.mirror[image];
    const Eigen::Vector3d p = target.mesh.positions[internal[image]];
    int best = 0;
    for (int j = 1; j < target.descriptor.samples.size(); ++j)
      if ((target.descriptor.sample_positions[j] - p).norm() <
          (target.descriptor.sample_positions[best] - p).norm())
        best = j;
    pairs.emplace_back(i, best);
  }
  return pairs;
}

// True when the map is closer to the mirrored truth than to the truth.
bool is_flip(const MatchResult& result, const Shape& source, const Shape& target,
             const GeodesicSolver& solver) {
  const auto pairs = to_file_vertices(result.dense().pairs, source.descriptor, target.descriptor);
  std::vector<int> mirrored(source.ground_truth.size());
  for (std::size_t v = 0; v < mirrored.size(); ++v)
    mirrored[v] = source.mirror[source.ground_truth[v]];
  const double g = target.descriptor.samples.max_geodesic;
  return ground_truth_distortion(pairs, mirrored, target.mesh, solver, g) <
         ground_truth_distortion(pairs, source.ground_truth, target.mesh, solver, g);
}

struct Collection {
  std::map<std::string, Shape> completes;  // by name
  std::vector<Shape> partials;
  std::vector<std::string> complete_names;
};

Collection make_collection(const fs::path& dir) {
  synth::SynthOptions options;
  options.classes = {"human", "wolf", "centaur"};
  options.poses = 3;
  options.partials = 4;
  options.vertices = 2000;
  options.partials_from_unstored_poses = true;
  options.seed = 3;
  const Manifest manifest = synth::generate_collection(options, dir);
  Collection collection;
  std::map<std::string, std::vector<int>> mirror_of_class;
  for (const auto& entry : manifest.shapes)
    if (entry.kind == "complete")
      mirror_of_class[entry.label] = read_ground_truth((dir / entry.mirror).string());
  for (const auto& entry : manifest.shapes) {
    Shape shape;
    shape.mesh = load_mesh((dir / entry.file).string()).mesh;
    shape.descriptor = describe_shape(shape.mesh, DescriptorParams{});
    shape.mirror = mirror_of_class.at(entry.label);
    shape.label = entry.label;
    if (entry.kind == "complete") {
      shape.ground_truth.resize(shape.mirror.size());
      for (std::size_t v = 0; v < shape.ground_truth.size(); ++v) shape.ground_truth[v] = v;
      collection.complete_names.push_back(entry.name);
      collection.completes.emplace(entry.name, std::move(shape));
    } else {
      shape.ground_truth = read_ground_truth((dir / entry.ground_truth).string());
      collection.partials.push_back(std::move(shape));
    }
  }
  return collection;
}

}  // namespace

TEST_CASE("orientation: true maps preserve, mirrored maps reverse, and flips drop",
          "[orientation][slow]") {
  isopart_test::TempDir dir;
  const Collection c = make_collection(dir.path());

  // Complete pairs: every ordered pair of poses within a class.
  std::vector<std::pair<const Shape*, const Shape*>> pairs;
  for (const auto& a : c.complete_names)
    for (const auto& b : c.complete_names)
      if (a != b && c.completes.at(a).label == c.completes.at(b).label)
        pairs.emplace_back(&c.completes.at(a), &c.completes.at(b));
  const std::size_t complete_pairs = pairs.size();
  for (const Shape& partial : c.partials)  // partials into two stored poses of their class
    for (const auto& name : c.complete_names)
      if (c.completes.at(name).label == partial.label && name.back() != '0')
        pairs.emplace_back(&partial, &c.completes.at(name));
  REQUIRE(pairs.size() >= 30);

  int preserving_truth = 0, reversing_mirror = 0;
  int flips_paper[2] = {0, 0}, flips_oriented[2] = {0, 0};  // [complete, partial]
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const Shape& source = *pairs[p].first;
    const Shape& target = *pairs[p].second;
    preserving_truth += orientation_consistency(source.descriptor, target.descriptor,
                                                truth_map(source, target, false)) > 0;
    reversing_mirror += orientation_consistency(source.descriptor, target.descriptor,
                                                truth_map(source, target, true)) < 0;
    const auto solver = make_geodesic_solver(target.mesh, GeodesicBackend::heat);
    MatchParams params;
    params.use_orientation = false;
    const int kind = p < complete_pairs ? 0 : 1;
    flips_paper[kind] += is_flip(match_shapes(source.descriptor, target.descriptor, params), source,
                                 target, *solver);
    params.use_orientation = true;
    flips_oriented[kind] += is_flip(match_shapes(source.descriptor, target.descriptor, params),
                                    source, target, *solver);
  }
  const int n = static_cast<int>(pairs.size());
  WARN("pairs " << n << " (" << complete_pairs << " complete); true map preserving "
                << preserving_truth << ", mirrored map reversing " << reversing_mirror
                << "; flips paper complete " << flips_paper[0] << " partial " << flips_paper[1]
                << ", oriented complete " << flips_oriented[0] << " partial " << flips_oriented[1]);
  CHECK(preserving_truth >= n * 9 / 10);
  CHECK(reversing_mirror >= n * 9 / 10);
  CHECK(flips_oriented[0] + flips_oriented[1] < flips_paper[0] + flips_paper[1]);
}
