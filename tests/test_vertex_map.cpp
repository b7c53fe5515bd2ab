// The map for every vertex against exact answers: the bunny matched into a rescaled copy
// of itself (the identity), a remeshed and rescaled crop of the bunny (its truth from the
// crop), where geodesic trilateration must beat the nearest matched sample's image; and
// the outputs that carry the map (match and query JSON, the --export text) agree.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "evaluation.hpp"
#include "mesh_io.hpp"
#include "pair_matching.hpp"
#include "plane_crop.hpp"
#include "test_indexer_support.hpp"
#include "vertex_map.hpp"

using namespace isopart;
using namespace isopart_test;

namespace {

const std::string bunny_path = std::string(ISOPART_TEST_DATA) + "/bunny.off";

struct Extensions {
  VertexMapScore trilateration, nearest_sample;
};

// `source` matched into `target` as `isopart match` matches them, its dense map extended
// by both methods; truth[f] = target file vertex of source file vertex f.
Extensions extensions(const Mesh& source, const Mesh& target, const std::vector<int>& truth) {
  const PairMatch pair = match_meshes(source, "source", target, "target", PairMatchOptions{});
  const auto score = [&](VertexMapMethod method) {
    VertexMapParams params;
    params.method = method;
    const std::vector<int> image =
        vertex_map(source, pair.source_shape, target, pair.target_shape, pair.result.dense().pairs,
                   pair.result.kappa(), params);
    const int length = static_cast<int>(truth.size());
    return vertex_map_score(
        vertex_map_errors(file_vertex_map(image, source, length, target), truth, target));
  };
  return {score(VertexMapMethod::trilateration), score(VertexMapMethod::nearest_sample)};
}

std::vector<int> file_identity(const Mesh& mesh) {
  std::vector<int> truth(internal_vertex_of_file_vertex(mesh).size(), -1);
  for (int v = 0; v < mesh.vertex_count(); ++v)
    truth[mesh.file_vertex_id(v)] = mesh.file_vertex_id(v);
  return truth;
}

// A remeshed crop of half to two thirds of the bunny at scale 0.5-2, with its truth in
// the bunny's file vertex ids.
synth::PartialScan bunny_crop(const Mesh& bunny, std::uint64_t seed) {
  synth::PartialOptions options;
  options.min_fraction = 0.5;
  options.max_fraction = 0.7;
  options.hole_probability = 0;
  options.remesh_probability = 1;
  options.min_scale = 0.5;
  options.max_scale = 2;
  synth::DeterministicRandom random(seed);
  synth::PartialScan crop = synth::make_plane_crop(bunny, random, options);
  for (int& t : crop.ground_truth) t = t >= 0 ? bunny.file_vertex_id(t) : -1;
  return crop;
}

std::vector<int> read_integers(const std::string& text) {
  std::istringstream in(text);
  std::vector<int> values;
  for (int v = 0; in >> v;) values.push_back(v);
  return values;
}

}  // namespace

TEST_CASE("vertex map: the bunny into a rescaled copy of itself is the identity at every vertex",
          "[vertex_map][pipeline]") {
  const Mesh bunny = load_mesh(bunny_path).mesh;
  const Extensions e = extensions(scaled(bunny, 0.37), bunny, file_identity(bunny));
  INFO("trilateration " << e.trilateration.mean_error_x100 << " within 0.05 "
                        << e.trilateration.within_005 << "; nearest sample "
                        << e.nearest_sample.mean_error_x100);
  CHECK(e.trilateration.mapped_fraction > 0.99);
  CHECK(e.trilateration.mean_error_x100 < 0.5);
  CHECK(e.trilateration.within_005 > 0.99);
  CHECK(e.nearest_sample.mean_error_x100 > 5 * e.trilateration.mean_error_x100);
}

TEST_CASE("vertex map: on remeshed crops trilateration beats the nearest matched sample",
          "[vertex_map][pipeline]") {
  const Mesh bunny = load_mesh(bunny_path).mesh;
  for (const std::uint64_t seed : {1, 2}) {
    const synth::PartialScan crop = bunny_crop(bunny, seed);
    const Extensions e = extensions(crop.mesh, bunny, crop.ground_truth);
    INFO("seed " << seed << ": trilateration " << e.trilateration.mean_error_x100 << " within 0.1 "
                 << e.trilateration.within_01 << "; nearest sample "
                 << e.nearest_sample.mean_error_x100 << " within 0.1 "
                 << e.nearest_sample.within_01);
    CHECK(e.trilateration.mapped_fraction > 0.95);
    CHECK(e.trilateration.mean_error_x100 < 0.75 * e.nearest_sample.mean_error_x100);
    CHECK(e.trilateration.within_005 > e.nearest_sample.within_005);
  }
}

TEST_CASE("vertex map: the kept computation gives the exhaustive reference's map", "[vertex_map]") {
  const Mesh bunny = load_mesh(bunny_path).mesh;
  for (const std::uint64_t seed : {1, 2}) {
    const synth::PartialScan crop = bunny_crop(bunny, seed);
    // The pair at radius 0.12: the 99 % agreement below was set on its maps (at the default
    // 0.08, seed 2 agrees on 1363 of 1377 images, with the same mean error).
    PairMatchOptions options;
    options.radius_factor = 0.12;
    const PairMatch pair = match_meshes(crop.mesh, "crop", bunny, "bunny", options);
    VertexMapParams reference;
    reference.exhaustive = true;
    const auto image = [&](const VertexMapParams& params) {
      return vertex_map(crop.mesh, pair.source_shape, bunny, pair.target_shape,
                        pair.result.dense().pairs, pair.result.kappa(), params);
    };
    const std::vector<int> kept = image({}), exhaustive = image(reference);
    REQUIRE(kept.size() == exhaustive.size());
    int same = 0, mapped = 0;
    for (std::size_t v = 0; v < kept.size(); ++v) {
      same += kept[v] == exhaustive[v];
      mapped += exhaustive[v] >= 0;
      CHECK((kept[v] >= 0) == (exhaustive[v] >= 0));  // the same vertices have an image
    }
    const int length = static_cast<int>(crop.ground_truth.size());
    const auto score = [&](const std::vector<int>& map) {
      return vertex_map_score(vertex_map_errors(file_vertex_map(map, crop.mesh, length, bunny),
                                                crop.ground_truth, bunny));
    };
    INFO("seed " << seed << ": " << same << " of " << kept.size() << " images the same");
    CHECK(mapped > 0.9 * kept.size());
    CHECK(same >= 0.99 * kept.size());
    CHECK(score(kept).mean_error_x100 == Approx(score(exhaustive).mean_error_x100).margin(0.05));
  }
}

TEST_CASE("vertex map: match JSON, its --gt figures, query JSON and the --export text agree",
          "[vertex_map][cli]") {
  TempDir dir;
  const Mesh bunny = load_mesh(bunny_path).mesh;
  const synth::PartialScan crop = bunny_crop(bunny, 1);
  const std::string scan = dir / "crop.off", truth = dir / "crop.gt.txt";
  write_off(crop.mesh, scan);
  std::string lines;
  for (const int t : crop.ground_truth) lines += std::to_string(t) + "\n";
  write_text(truth, lines);

  const ProcessResult matched = run_isopart({"match", scan, bunny_path, "--gt", truth, "--json"});
  INFO(matched.err);
  REQUIRE(matched.exit_code == 0);
  const nlohmann::json out = nlohmann::json::parse(matched.out);
  const std::vector<int> map = out["vertex_map"].get<std::vector<int>>();
  REQUIRE(map.size() == static_cast<std::size_t>(crop.mesh.vertex_count()));
  for (const int t : map) CHECK((t >= -1 && t < bunny.vertex_count()));
  // The figures printed are those of the map printed.
  const VertexMapScore score = vertex_map_score(vertex_map_errors(map, crop.ground_truth, bunny));
  CHECK(out["vertex_map_error"]["mean_x100"].get<double>() == Approx(score.mean_error_x100));
  CHECK(out["vertex_map_error"]["within_0.1"].get<double>() == Approx(score.within_01));
  CHECK(out["vertex_map_error"]["curve"].size() == 26);

  REQUIRE(run_isopart({"index", dir / "db.sqlite", bunny_path, "--json"}).exit_code == 0);
  const ProcessResult queried = run_isopart(
      {"query", dir / "db.sqlite", scan, "--json", "--top", "1", "--export", dir / "out"});
  INFO(queried.err);
  REQUIRE(queried.exit_code == 0);
  const nlohmann::json hit = nlohmann::json::parse(queried.out)["hits"][0];
  REQUIRE(hit["matched"].get<bool>());
  const std::vector<int> query_map = hit["vertex_map"].get<std::vector<int>>();
  const std::vector<int> exported = read_integers(
      read_text(dir / ("out/1_" + hit["name"].get<std::string>() + "_vertex_map.txt")));
  CHECK(query_map.size() == map.size());
  CHECK(exported == query_map);
  // Both maps are right nearly everywhere, from different descriptors.
  const VertexMapScore query_score =
      vertex_map_score(vertex_map_errors(query_map, crop.ground_truth, bunny));
  CHECK(query_score.within_01 > 0.9);
  CHECK(score.within_01 > 0.9);
}
