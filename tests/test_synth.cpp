// isopart synth: class meshes (closed, exactly mirror symmetric), poses (shared
// connectivity, near-isometric), cuts (requested area fraction), partial scans (valid
// ground truth), collections (byte-identical from a seed), and the TOSCA-style reader.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numeric>
#include <set>

#include "class_model.hpp"
#include "collection_reader.hpp"
#include "creature_catalog.hpp"
#include "creature_field.hpp"
#include "evaluation.hpp"
#include "geodesics.hpp"
#include "mesh_adjacency.hpp"
#include "mesh_io.hpp"
#include "partial_cut.hpp"
#include "partial_recipe.hpp"
#include "partial_remesh.hpp"
#include "primitive_meshes.hpp"
#include "surface_mesh_conversion.hpp"
#include "synth_collection.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using namespace isopart::synth;
namespace fs = std::filesystem;

namespace {

constexpr int test_vertices = 2500;

// Meshing is the slow part: each class is built once per test run.
const ClassModel& model_of(const std::string& name) {
  static std::map<std::string, ClassModel> models;
  auto it = models.find(name);
  if (it == models.end()) {
    SymmetricMeshingParams params;
    params.target_vertices = test_vertices;
    it = models.emplace(name, build_class_model(creature_class(name), params)).first;
  }
  return it->second;
}

SynthOptions small_collection_options() {
  SynthOptions options;
  options.classes = {"cat"};
  options.poses = 2;
  options.partials = 4;
  options.seed = 5;
  options.vertices = test_vertices;
  return options;
}

// One small collection shared by the tests that only read it.
const fs::path& shared_collection() {
  static isopart_test::TempDir dir;
  static const bool written = [] {
    generate_collection(small_collection_options(), dir.path());
    return true;
  }();
  (void)written;
  return dir.path();
}

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::map<std::string, std::string> all_files(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& item : fs::recursive_directory_iterator(root))
    if (item.is_regular_file())
      files[fs::relative(item.path(), root).string()] = file_bytes(item.path());
  return files;
}

double box_diagonal(const Mesh& mesh) {
  const auto box = bounding_box(mesh);
  return (box[1] - box[0]).norm();
}

int connected_pieces(const Mesh& mesh) {
  const MeshAdjacency adjacency = mesh_adjacency(mesh);
  std::vector<int> piece(mesh.face_count(), -1);
  int pieces = 0;
  for (int start = 0; start < mesh.face_count(); ++start) {
    if (piece[start] >= 0) continue;
    std::vector<int> stack{start};
    piece[start] = pieces;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (const int g : adjacency.across[f])
        if (g >= 0 && piece[g] < 0) {
          piece[g] = pieces;
          stack.push_back(g);
        }
    }
    ++pieces;
  }
  return pieces;
}

// An oriented 2-manifold, closed (Euler characteristic 2 from V - E + F with E = 3F/2),
// genus 0, in one piece and not touching itself.
void check_closed_genus_zero(const Mesh& mesh) {
  REQUIRE_NOTHROW(to_surface_mesh(mesh));
  CHECK(mesh.vertex_count() - 3 * mesh.face_count() / 2 + mesh.face_count() == 2);
  CHECK(connected_pieces(mesh) == 1);
  CHECK_FALSE(self_intersects(mesh));
}

// Ground truth of a partial against the unscaled source pose: exact for cut vertices,
// within about an edge for remeshed ones.
void check_ground_truth(const PartialScan& scan, const Mesh& source) {
  REQUIRE(scan.ground_truth.size() == scan.mesh.positions.size());
  const double tolerance = scan.remeshed ? 1.5 * mean_edge_length(source) : 1e-9;
  double worst = 0;
  for (int v = 0; v < scan.mesh.vertex_count(); ++v) {
    const int truth = scan.ground_truth[v];
    REQUIRE(truth >= 0);
    REQUIRE(truth < source.vertex_count());
    worst = std::max(worst, (scan.mesh.positions[v] / scan.scale - source.positions[truth]).norm());
  }
  CHECK(worst <= tolerance);
}

}  // namespace

TEST_CASE("synth: class meshes are closed genus-0 surfaces with an exact mirror map", "[synth]") {
  for (const std::string name : {"human", "cat"}) {
    const ClassModel& model = model_of(name);
    const Mesh& mesh = model.rest;
    INFO(name << ": " << mesh.vertex_count() << " vertices");
    CHECK(mesh.vertex_count() > test_vertices * 3 / 5);
    CHECK(mesh.vertex_count() < test_vertices * 3 / 2);
    check_closed_genus_zero(mesh);
    const MeshAdjacency adjacency = mesh_adjacency(mesh);
    int border_edges = 0;
    for (const auto& across : adjacency.across)
      for (const int g : across) border_edges += g < 0;
    CHECK(border_edges == 0);

    REQUIRE(model.mirror.size() == mesh.positions.size());
    int midplane = 0;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      const int m = model.mirror[v];
      REQUIRE(m >= 0);
      REQUIRE(m < mesh.vertex_count());
      REQUIRE(model.mirror[m] == v);
      const Eigen::Vector3d reflected(-mesh.positions[v].x(), mesh.positions[v].y(),
                                      mesh.positions[v].z());
      REQUIRE(mesh.positions[m] == reflected);
      midplane += m == v;
    }
    CHECK(midplane > 0);
    // The mirror map is a symmetry of the connectivity too: triangles map to triangles.
    std::set<std::array<int, 3>> faces;
    auto canonical = [](std::array<int, 3> t) {
      std::sort(t.begin(), t.end());
      return t;
    };
    for (const auto& t : mesh.triangles) faces.insert(canonical(t));
    for (const auto& t : mesh.triangles)
      REQUIRE(faces.count(canonical({model.mirror[t[0]], model.mirror[t[1]], model.mirror[t[2]]})));
  }
}

TEST_CASE("synth: poses share connectivity and nearly keep geodesic distances", "[synth]") {
  const ClassModel& model = model_of("cat");
  std::vector<int> probes;
  for (int e = 0; e < static_cast<int>(model.creature.extremities.size()); ++e)
    probes.push_back(extremity_tip_vertex(model, e));
  const auto rest_solver = make_geodesic_solver(model.rest, GeodesicBackend::heat);
  std::vector<std::vector<double>> rest_fields;
  for (const int p : probes) rest_fields.push_back(rest_solver->distances_from(p));
  for (int k = 0; k < 2; ++k) {
    const PosedShape posed = class_pose(model, 11, k);
    REQUIRE(posed.mesh.triangles == model.rest.triangles);
    CHECK(posed.mesh.positions != model.rest.positions);
    const auto solver = make_geodesic_solver(posed.mesh, GeodesicBackend::heat);
    double worst = 0;
    for (std::size_t i = 0; i < probes.size(); ++i) {
      const std::vector<double> field = solver->distances_from(probes[i]);
      for (std::size_t j = i + 1; j < probes.size(); ++j)
        worst = std::max(worst, std::abs(field[probes[j]] / rest_fields[i][probes[j]] - 1));
    }
    INFO("pose " << k << ": largest relative change of a tip-to-tip geodesic " << worst);
    CHECK(worst < 0.1);
  }
}

TEST_CASE("synth: a cut keeps the requested area fraction as one manifold piece", "[synth]") {
  const ClassModel& model = model_of("human");
  const PosedShape posed = class_pose(model, 3, 0);
  const Mesh& mesh = posed.mesh;
  const MeshAdjacency adjacency = mesh_adjacency(mesh);
  auto extreme_vertex = [&](const Eigen::Vector3d& direction) {
    int best = 0;
    for (int v = 0; v < mesh.vertex_count(); ++v)
      if (mesh.positions[v].dot(direction) > mesh.positions[best].dot(direction)) best = v;
    return best;
  };
  // Planes sweeping from back to front: every slice of the body is attached to the rest,
  // so the kept area grows continuously.
  const Eigen::Vector3d forward = Eigen::Vector3d::UnitZ();
  const int back = extreme_vertex(-forward), front = extreme_vertex(forward);
  const CutFamily planes{[&](double t) {
                           return KeepCut{CutPlane{t * forward, forward}};
                         },
                         mesh.positions[back].z(), mesh.positions[front].z()};
  // Balls around the top of the head: the arms may fall off at once when the ball
  // reaches the shoulders, so the fraction can only come within such a jump.
  const int top = extreme_vertex(Eigen::Vector3d::UnitY());
  const int bottom = extreme_vertex(-Eigen::Vector3d::UnitY());
  const Eigen::Vector3d head = mesh.positions[top];
  const CutFamily balls{[&](double t) {
                          return KeepCut{CutBall{head, -t, false}};
                        },
                        -box_diagonal(mesh), 0};
  for (const double target : {0.5, 0.7, 0.9}) {
    for (const auto* family : {&planes, &balls}) {
      const int anchor = family == &planes ? back : bottom;
      const FractionCut cut = cut_to_area_fraction(mesh, adjacency, {}, *family, anchor, target);
      const double tolerance = family == &planes ? 0.005 : 0.03;
      INFO((family == &planes ? "plane" : "ball")
           << ", target " << target << ", kept " << cut.area_fraction);
      CHECK(std::abs(cut.area_fraction - target) < tolerance);
      const Submesh piece = extract_submesh(mesh, cut.selected);
      CHECK_NOTHROW(to_surface_mesh(piece.mesh));
      CHECK(connected_pieces(piece.mesh) == 1);
    }
  }
}

TEST_CASE("synth: partial scans map every vertex onto the source pose", "[synth]") {
  const ClassModel& model = model_of("human");
  PartialOptions options;
  for (const double remesh : {0.0, 1.0}) {
    options.remesh_probability = remesh;
    options.hole_probability = 1.0 - remesh;
    for (int q = 0; q < 3; ++q) {
      const PosedShape posed = class_pose(model, 9, 100 + q);  // a pose no collection stores
      DeterministicRandom random(derive_seed(9, "test partial", q));
      const PartialScan scan = make_partial_scan(model, posed, random, options);
      INFO("partial " << q << ": " << scan.cut << ", kept " << scan.area_fraction << ", scale "
                      << scan.scale << ", remeshed " << scan.remeshed);
      CHECK(scan.remeshed == (remesh == 1.0));
      CHECK(scan.area_fraction > 0.45);
      CHECK(scan.area_fraction < 0.92);
      CHECK(scan.scale >= 0.3);
      CHECK(scan.scale <= 3.0);
      CHECK(connected_pieces(scan.mesh) == 1);
      CHECK_NOTHROW(to_surface_mesh(scan.mesh));
      check_ground_truth(scan, posed.mesh);
    }
  }
}

TEST_CASE("synth: the same seed writes a byte-identical collection", "[synth]") {
  const fs::path& first = shared_collection();
  isopart_test::TempDir second;
  generate_collection(small_collection_options(), second.path());
  const auto a = all_files(first), b = all_files(second.path());
  REQUIRE(a.size() == 2 + 2 * 4 + 1 + 1);  // poses, partials + ground truth, mirror, manifest
  std::vector<std::string> names_a, names_b;
  for (const auto& [name, bytes] : a) names_a.push_back(name);
  for (const auto& [name, bytes] : b) names_b.push_back(name);
  REQUIRE(names_a == names_b);
  for (const auto& [name, bytes] : a) {
    INFO(name);
    CHECK(bytes == b.at(name));
  }
}

TEST_CASE("synth: collection files, manifest and ground truth agree", "[synth]") {
  const Collection collection = read_collection(shared_collection());
  const Manifest& manifest = collection.manifest;
  CHECK(manifest.generator == "isopart synth");
  CHECK(manifest.seed == std::optional<std::uint64_t>(5));
  std::map<std::string, Mesh> completes;
  for (const auto& entry : manifest.shapes) {
    INFO(entry.name);
    CHECK(entry.label == "cat");
    CHECK(fs::path(entry.file).stem().string() == entry.name);
    const LoadedMesh loaded = load_mesh(collection.path_of(entry.file).string());
    REQUIRE(loaded.report.dropped_vertices == 0);
    CHECK(loaded.mesh.vertex_count() == entry.vertex_count);
    if (entry.kind == "complete") {
      CHECK(entry.scale == 1);
      const std::vector<int> mirror = read_ground_truth(collection.path_of(entry.mirror).string());
      CHECK(static_cast<int>(mirror.size()) == entry.vertex_count);
      completes[entry.name] = loaded.mesh;
    }
  }
  int partials = 0;
  for (const auto& entry : manifest.shapes) {
    if (entry.kind != "partial") continue;
    ++partials;
    INFO(entry.name << " from " << entry.source << " (" << entry.cut << ")");
    CHECK(entry.source_stored);
    CHECK(entry.area_fraction >= 0.45);
    CHECK(entry.area_fraction <= 0.92);
    REQUIRE(completes.count(entry.source));
    const Mesh& source = completes[entry.source];
    const std::vector<int> source_vertex = internal_vertex_of_file_vertex(source);
    const LoadedMesh partial = load_mesh(collection.path_of(entry.file).string());
    const std::vector<int> truth =
        read_ground_truth(collection.path_of(entry.ground_truth).string());
    REQUIRE(truth.size() == partial.mesh.positions.size());
    const double tolerance = entry.remeshed ? 1.5 * mean_edge_length(source) : 1e-9;
    for (int v = 0; v < partial.mesh.vertex_count(); ++v) {
      const int file_vertex = partial.mesh.file_vertex_id(v);
      REQUIRE(truth[file_vertex] >= 0);
      REQUIRE(truth[file_vertex] < source.vertex_count());
      const Eigen::Vector3d unscaled = partial.mesh.positions[v] / entry.scale;
      REQUIRE((unscaled - source.positions[source_vertex[truth[file_vertex]]]).norm() <= tolerance);
    }
  }
  CHECK(partials == 4);
}

TEST_CASE("synth: partials can come from poses that are not stored", "[synth]") {
  SynthOptions options = small_collection_options();
  options.poses = 1;
  options.partials = 1;
  options.range_scans = 1;
  options.partials_from_unstored_poses = true;
  isopart_test::TempDir dir;
  const Manifest manifest = generate_collection(options, dir.path());
  REQUIRE(manifest.shapes.size() == 3);
  const ManifestEntry& partial = manifest.shapes[1];
  CHECK(partial.kind == "partial");
  CHECK(partial.scan == "plane_cut");
  CHECK_FALSE(partial.source_stored);
  CHECK(partial.source_pose == 1);
  CHECK(partial.source == "cat1");
  CHECK_FALSE(fs::exists(dir.path() / "complete" / "cat1.off"));
  // Range scans come after the plane cuts' poses, from a pose of their own.
  const ManifestEntry& range = manifest.shapes[2];
  CHECK(range.kind == "partial");
  CHECK(range.scan == "range_scan");
  CHECK(range.name == "cat_scan0");
  CHECK(range.source_pose == 2);
  CHECK_FALSE(range.source_stored);
  CHECK(range.cut.rfind("range scan from (", 0) == 0);
  CHECK(fs::exists(dir.path() / range.file));
  CHECK(read_ground_truth((dir.path() / range.ground_truth).string()).size() ==
        static_cast<std::size_t>(range.vertex_count));
  CHECK(read_manifest(dir.path() / "manifest.json").shapes[2].scan == "range_scan");
}

TEST_CASE("collection reader: a TOSCA-style folder becomes a manifest", "[synth]") {
  CHECK(label_of_stem("cat10") == "cat");
  CHECK(label_of_stem("mesh_003") == "mesh");
  CHECK(label_of_stem("david") == "david");
  CHECK(label_of_stem("42") == "42");

  isopart_test::TempDir dir;
  const Mesh small = icosphere(0), large = icosphere(1);
  for (const std::string name : {"cat10", "cat2", "cat0", "wolf1", "david"})
    write_off(name == "david" ? large : small, dir / (name + ".off"));
  std::ofstream(dir / "notes.txt") << "not a mesh\n";
  const Collection collection = read_collection(dir.path());
  const Manifest& manifest = collection.manifest;
  REQUIRE(manifest.shapes.size() == 5);
  std::vector<std::string> order;
  for (const auto& e : manifest.shapes) order.push_back(e.name);
  CHECK(order == std::vector<std::string>{"cat0", "cat2", "cat10", "david", "wolf1"});
  CHECK(manifest.shapes[2].label == "cat");
  CHECK(manifest.shapes[2].pose == 10);
  CHECK(manifest.shapes[3].vertex_count == large.vertex_count());
  for (const auto& e : manifest.shapes) {
    CHECK(e.kind == "complete");
    CHECK(e.scale == 1);
    CHECK(e.mirror.empty());
    CHECK(fs::exists(collection.path_of(e.file)));
  }

  // Written elsewhere (isopart synth OUTDIR --from-folder DIR), paths stay valid.
  const Manifest moved = rebased(manifest, dir.path(), dir.path() / "elsewhere");
  CHECK(moved.shapes[0].file == "../cat0.off");

  // The same structure round-trips through manifest.json, and is then what is read.
  write_manifest(manifest, dir.path());
  const Collection again = read_collection(dir.path());
  CHECK(to_json(again.manifest) == to_json(manifest));
  CHECK(to_json(manifest)["shapes"][0]["mirror"].is_null());
}

TEST_CASE("synth: near duplicates share a family and its extremities and mesh cleanly", "[synth]") {
  const std::vector<std::string> names = creature_class_names();
  REQUIRE(names.size() >= 10);
  std::map<std::string, std::vector<std::string>> families;
  for (const auto& name : names) families[creature_class(name).family].push_back(name);
  CHECK(families["biped"].size() >= 4);  // three humans or more, and the gorilla
  CHECK(families["quadruped"].size() >= 3);
  for (const auto& [family, members] : families) {
    const CreatureClass first = creature_class(members.front());
    for (const auto& name : members) {
      INFO(family << ": " << name << " against " << members.front());
      const CreatureClass creature = creature_class(name);
      REQUIRE(creature.extremities.size() == first.extremities.size());
      for (std::size_t e = 0; e < first.extremities.size(); ++e)
        CHECK(creature.extremities[e].name == first.extremities[e].name);
    }
  }
  // The classes added after the first five: closed genus-0 meshes that do not touch
  // themselves (their rest pose is what a pose falls back to).
  SymmetricMeshingParams params;
  params.target_vertices = 1000;
  for (const std::string name : {"slim_human", "stocky_human", "woman", "dog", "horse"}) {
    INFO(name);
    const ClassModel model = build_class_model(creature_class(name), params);
    check_closed_genus_zero(model.rest);
  }
}

TEST_CASE("synth: front-back features break a biped's front-back symmetry and mesh cleanly",
          "[synth]") {
  CHECK(creature_class("dog", 1).bones.size() == creature_class("dog").bones.size());
  const CreatureClass plain = creature_class("human"), featured = creature_class("human", 1);
  CHECK(featured.bones.size() == plain.bones.size() + 7);  // a nose and two of each other
  SymmetricMeshingParams params;
  params.target_vertices = 2000;
  // How far the torso's surface (pelvis to chest, between the arms) is from its front-back
  // mirror image: the largest |field| at a surface vertex reflected z -> -z. The plain
  // torso's capsules all lie on z = 0.
  const auto torso_asymmetry = [](const CreatureClass& creature, const Mesh& mesh) {
    const CreatureField field(creature);
    double largest = 0;
    for (const Eigen::Vector3d& p : mesh.positions)
      if (std::abs(p.x()) < 0.15 && 0.8 < p.y() && p.y() < 1.45)
        largest = std::max(largest, std::abs(field.value({p.x(), p.y(), -p.z()})));
    return largest;
  };
  const ClassModel plain_model = build_class_model(plain, params);
  const ClassModel featured_model = build_class_model(featured, params);
  CHECK(torso_asymmetry(plain, plain_model.rest) < 0.005);
  CHECK(torso_asymmetry(featured, featured_model.rest) > 0.015);
  check_closed_genus_zero(featured_model.rest);
}
