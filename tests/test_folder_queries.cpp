// Queries cut from a folder of meshes (`isopart synth --from-folder`): plane crops keep
// the asked share of the area and map back exactly to their source's vertices; the
// hold-out, classes files, the vertex-id sharing that decides where a truth holds, the
// correspondence pairs it allows, bad folders refused with nothing written; the instance
// and class retrieval rows of the bench.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>

#include "bench_run.hpp"
#include "correspondence_evaluation.hpp"
#include "evaluation.hpp"
#include "folder_queries.hpp"
#include "mesh_io.hpp"
#include "plane_crop.hpp"
#include "primitive_meshes.hpp"

using namespace isopart;
using namespace isopart::synth;

namespace {

Mesh ellipsoid(double a, double b, double c) {
  Mesh mesh = icosphere(3);
  for (auto& p : mesh.positions) p = Eigen::Vector3d(a * p.x(), b * p.y(), c * p.z());
  return mesh;
}

// Positions of the crop against its source's through the truth, after undoing the scale.
double largest_truth_offset(const Mesh& crop, const std::vector<int>& truth, const Mesh& source,
                            double scale) {
  double largest = 0;
  for (int v = 0; v < crop.vertex_count(); ++v)
    largest = std::max(largest, (crop.positions[v] / scale - source.positions[truth[v]]).norm());
  return largest;
}

struct TempFolder {
  std::filesystem::path path;
  explicit TempFolder(const std::string& name)
      : path(std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempFolder() { std::filesystem::remove_all(path); }
};

// blob0, blob1: one triangulation in two shapes; blob2: the same vertices renumbered (so
// not the same vertex ids); blob3: blob0's numbering with a tenth of its faces missing;
// egg0, egg1: another class.
void write_folder(const std::filesystem::path& folder) {
  write_off(ellipsoid(2, 1, 1), (folder / "blob0.off").string());
  write_off(ellipsoid(2, 1.2, 0.8), (folder / "blob1.off").string());
  std::vector<int> order(642);
  for (int i = 0; i < 642; ++i) order[i] = (i * 7) % 642;  // 7 and 642 are coprime
  write_off(permuted_vertices(ellipsoid(2, 1, 1), order), (folder / "blob2.off").string());
  Mesh holed = ellipsoid(2.2, 1, 1);  // the same numbering, a tenth of the faces missing
  std::vector<std::array<int, 3>> kept;
  for (std::size_t f = 0; f < holed.triangles.size(); ++f)
    if (f % 10 != 3) kept.push_back(holed.triangles[f]);
  holed.triangles = kept;
  write_off(holed, (folder / "blob3.off").string());
  write_off(ellipsoid(1, 1, 3), (folder / "egg0.off").string());
  write_off(ellipsoid(1, 1.5, 3), (folder / "egg1.off").string());
}

const ManifestEntry& entry_named(const Manifest& manifest, const std::string& name) {
  for (const ManifestEntry& e : manifest.shapes)
    if (e.name == name) return e;
  FAIL("no shape " << name);
  throw std::logic_error("unreachable");
}

}  // namespace

TEST_CASE("folder queries: a plane crop keeps the asked share and maps back exactly",
          "[folder_queries]") {
  const Mesh mesh = ellipsoid(2, 1, 1);
  PartialOptions options;
  options.min_fraction = 0.45;
  options.max_fraction = 0.75;
  options.hole_probability = 0;
  options.remesh_probability = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    DeterministicRandom random(seed);
    const PartialScan crop = make_plane_crop(mesh, random, options);
    CHECK(crop.area_fraction >= 0.43);
    CHECK(crop.area_fraction <= 0.77);
    CHECK(crop.scale >= options.min_scale);
    CHECK(crop.scale <= options.max_scale);
    REQUIRE(crop.ground_truth.size() == static_cast<std::size_t>(crop.mesh.vertex_count()));
    CHECK(largest_truth_offset(crop.mesh, crop.ground_truth, mesh, crop.scale) < 1e-9);
    CHECK(surface_area(crop.mesh) ==
          Approx(crop.area_fraction * surface_area(mesh) * crop.scale * crop.scale));
  }
  // Two equal balls: the one piece a plane keeps is at most half of the area.
  Mesh two_balls = icosphere(2);
  const Mesh other = icosphere(2);
  const int offset = two_balls.vertex_count();
  for (const auto& p : other.positions) two_balls.positions.push_back(p + Eigen::Vector3d(5, 0, 0));
  for (const auto& t : other.triangles)
    two_balls.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  PartialOptions impossible = options;
  impossible.min_fraction = impossible.max_fraction = 0.8;
  DeterministicRandom random(1);
  CHECK_THROWS_WITH(make_plane_crop(two_balls, random, impossible),
                    Catch::Contains("no plane keeps 80-80 % of the area in one piece"));
}

TEST_CASE("folder queries: hold-out, truth through shared vertex ids, pairs", "[folder_queries]") {
  TempFolder data("isopart-folder-data"), out("isopart-folder-out");
  write_folder(data.path);
  FolderQueryOptions options;
  options.partials = 3;
  options.range_scans = 1;
  options.hold_out = 1;
  options.seed = 4;
  options.partial.min_fraction = 0.45;
  options.partial.max_fraction = 0.75;
  options.partial.remesh_probability = 0;  // remeshed truth is the nearest old vertex
  options.range_scan.remesh_probability = 0;
  options.range_scan.depth_noise = 0;
  const Manifest manifest = generate_folder_queries(read_collection(data.path), options, out.path);

  int held_out = 0, queries = 0;
  for (const ManifestEntry& e : manifest.shapes) {
    held_out += e.kind == "held_out";
    queries += e.kind == "partial";
  }
  CHECK(held_out == 2);               // one per class
  CHECK(queries == 2 * 2 * (3 + 1));  // per class, from stored and held out: 3 crops, 1 scan
  CHECK(entry_named(manifest, "blob0").truth_targets ==
        std::vector<std::string>{"blob0", "blob1", "blob3"});
  CHECK(entry_named(manifest, "blob2").truth_targets == std::vector<std::string>{"blob2"});
  CHECK(entry_named(manifest, "egg0").truth_targets == std::vector<std::string>{"egg0", "egg1"});

  // Every query maps back onto its source file's positions; held-out sources come first.
  for (const ManifestEntry& e : manifest.shapes) {
    if (e.kind != "partial") continue;
    const ManifestEntry& source = entry_named(manifest, e.source);
    CHECK(e.source_stored == (source.kind == "complete"));
    // Through file vertex ids: loading may renumber the vertices.
    const Mesh query = load_mesh((out.path / e.file).string()).mesh;
    const Mesh source_mesh = load_mesh((out.path / source.file).string()).mesh;
    const std::vector<int> file_truth = read_ground_truth((out.path / e.ground_truth).string());
    REQUIRE(file_truth.size() == static_cast<std::size_t>(query.vertex_count()));
    const std::vector<int> internal = internal_vertex_of_file_vertex(source_mesh);
    std::vector<int> truth;
    for (int v = 0; v < query.vertex_count(); ++v)
      truth.push_back(internal.at(file_truth.at(query.file_vertex_id(v))));
    CHECK(largest_truth_offset(query, truth, source_mesh, e.scale) < 1e-5);  // OFF's digits
    REQUIRE(e.truth_targets);  // a list, perhaps empty: where the truth holds is known
    for (const std::string& target : *e.truth_targets)
      CHECK(entry_named(manifest, target).kind == "complete");
  }
  for (const char* name : {"blob_part0", "blob_part1", "blob_part2", "blob_scan0"})
    CHECK_FALSE(entry_named(manifest, name).source_stored);
  for (const char* name : {"blob_part3", "blob_part4", "blob_part5", "blob_scan1"})
    CHECK(entry_named(manifest, name).source_stored);
  CHECK(entry_named(manifest, "blob_part3").source != entry_named(manifest, "blob_part4").source);

  // The manifest round-trips, and the pairs go only where a truth holds.
  const Manifest read = read_manifest(out.path / "manifest.json");
  REQUIRE(read.shapes.size() == manifest.shapes.size());
  std::set<std::string> paired;
  for (const bench::CorrespondencePair& p : bench::plan_correspondence_pairs(read, {})) {
    REQUIRE(p.target->kind == "complete");
    paired.insert(p.source->name);
    if (p.type == bench::PairType::partial) {
      const auto& targets = p.source->truth_targets.value();
      CHECK(std::find(targets.begin(), targets.end(), p.target->name) != targets.end());
    } else {
      CHECK(p.source->truth_targets == p.target->truth_targets);
    }
  }
  // A query whose truth holds for no stored model (cut from a held-out model that shares its
  // vertex ids with none) has no pair; every other query has one.
  for (const ManifestEntry& e : read.shapes)
    if (e.kind == "partial") CHECK(paired.count(e.name) == (e.truth_targets->empty() ? 0u : 1u));
}

TEST_CASE("folder queries: a bad folder is refused and nothing is written", "[folder_queries]") {
  TempFolder data("isopart-bad-folder"), out("isopart-bad-out");
  write_folder(data.path);
  FolderQueryOptions options;
  options.partials = 1;
  options.hold_out = 2;  // egg has two models: none would be stored
  CHECK_THROWS_WITH(generate_folder_queries(read_collection(data.path), options, out.path),
                    Catch::Contains("class 'egg' has 2 models"));
  CHECK_FALSE(std::filesystem::exists(out.path / "manifest.json"));
  CHECK_FALSE(std::filesystem::exists(out.path / "partial"));

  options.hold_out = 0;
  { std::ofstream(data.path / "broken3.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n"; }
  CHECK_THROWS_WITH(generate_folder_queries(read_collection(data.path), options, out.path),
                    Catch::Contains("broken3.off"));
  CHECK_FALSE(std::filesystem::exists(out.path / "manifest.json"));

  std::filesystem::remove(data.path / "broken3.off");
  options.classes = {{"blob0", "b"}, {"blob1", "b"}};
  CHECK_THROWS_WITH(generate_folder_queries(read_collection(data.path), options, out.path),
                    Catch::Contains("no class given for shape 'blob2'"));
  CHECK_FALSE(std::filesystem::exists(out.path / "manifest.json"));
}

TEST_CASE("folder queries: classes files", "[folder_queries]") {
  TempFolder data("isopart-classes");
  const auto file = data.path / "classes.txt";
  { std::ofstream(file) << "# SHREC-style\n1 human\n\n2 human  # trailing comment\n21 cup\n"; }
  const auto classes = read_classes_file(file);
  CHECK(classes.size() == 3);
  CHECK(classes.at("2") == "human");
  CHECK(classes.at("21") == "cup");
  { std::ofstream(file) << "1 human\n2\n"; }
  CHECK_THROWS_WITH(read_classes_file(file), Catch::Contains("classes.txt:2"));
  { std::ofstream(file) << "1 human\n1 cup\n"; }
  CHECK_THROWS_WITH(read_classes_file(file), Catch::Contains("given a class twice"));
  CHECK_THROWS_WITH(read_classes_file(data.path / "absent.txt"),
                    Catch::Contains("absent.txt: cannot read the classes file"));
}

TEST_CASE("bench: instance and class retrieval rows", "[folder_queries][bench]") {
  using bench::QueryOutcome;
  const auto outcome = [](std::string scan, std::string label, std::string source, bool stored,
                          std::vector<std::string> names, std::vector<std::string> labels,
                          int stage1_rank, int stage1_source_rank) {
    QueryOutcome q;
    q.scan = std::move(scan);
    q.label = std::move(label);
    q.source = std::move(source);
    q.source_stored = stored;
    q.ranked_names = std::move(names);
    q.ranked_labels = std::move(labels);
    q.stage1_rank = stage1_rank;
    q.stage1_source_rank = stage1_source_rank;
    return q;
  };
  const std::vector<QueryOutcome> queries = {
      // Instance: its source first; second; absent from the list.
      outcome("plane_cut", "hand", "h1", true, {"h1", "h2"}, {"hand", "hand"}, 0, 0),
      outcome("plane_cut", "hand", "h1", true, {"h2", "h1"}, {"hand", "hand"}, 0, 25),
      outcome("range_scan", "cup", "c1", true, {"h2"}, {"hand"}, 3, -1),
      // Class: the class first; not first.
      outcome("plane_cut", "cup", "c9", false, {"c2", "h1"}, {"cup", "hand"}, 0, -1),
      outcome("range_scan", "hand", "h9", false, {"c2", "h1"}, {"cup", "hand"}, 30, -1)};
  const auto rows = bench::instance_class_rows(queries, 20);
  REQUIRE(rows.size() == 5);  // plane cuts, range scans, all, cup, hand
  CHECK(rows[0].group == "plane cuts");
  CHECK(rows[0].instance_queries == 2);
  CHECK(rows[0].instance_first == 1);
  CHECK(rows[0].instance_top10 == 2);
  CHECK(rows[0].instance_survivor == 1);  // stage-1 rank 25 is beyond R = 20
  CHECK(rows[0].class_queries == 1);
  CHECK(rows[0].class_first == 1);
  CHECK(rows[2].group == "all partials");
  CHECK(rows[2].instance_queries == 3);
  CHECK(rows[2].instance_top10 == 2);
  CHECK(rows[2].class_queries == 2);
  CHECK(rows[2].class_first == 1);
  CHECK(rows[2].class_survivor == 1);
  CHECK(rows[4].group == "hand");
  CHECK(rows[4].class_first == 0);
}

namespace {

// The vertex at each vertex's reflection x -> -x (an ellipsoid from an icosphere has one).
std::vector<int> reflection_map(const Mesh& mesh) {
  std::vector<int> image(mesh.vertex_count(), -1);
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const Eigen::Vector3d reflected(-mesh.positions[v].x(), mesh.positions[v].y(),
                                    mesh.positions[v].z());
    for (int u = 0; u < mesh.vertex_count(); ++u)
      if ((mesh.positions[u] - reflected).norm() < 1e-6) image[v] = u;
  }
  return image;
}

}  // namespace

TEST_CASE("folder queries: symmetric landmarks give each named shape its mirror map",
          "[folder_queries][landmark_mirror]") {
  TempFolder data("isopart-symmetry-data"), out("isopart-symmetry-out");
  write_folder(data.path);
  // "blob*" for the blobs numbered alike, an exact name for the renumbered one (it wins).
  std::ofstream symmetry(data.path / "symmetry.txt");
  for (const char* name : {"blob0", "blob2"}) {
    const Mesh mesh = load_mesh((data.path / (std::string(name) + ".off")).string()).mesh;
    const std::vector<int> image = reflection_map(mesh);
    for (int v = 0; v < mesh.vertex_count(); v += 80) {
      REQUIRE(image[v] >= 0);
      symmetry << (name == std::string("blob0") ? "blob*" : name) << ' ' << mesh.file_vertex_id(v)
               << ' ' << mesh.file_vertex_id(image[v]) << '\n';
    }
  }
  symmetry.close();
  FolderQueryOptions options;
  options.partials = 1;
  options.symmetry = read_symmetry_file(data.path / "symmetry.txt");
  const Manifest manifest = generate_folder_queries(read_collection(data.path), options, out.path);

  CHECK(entry_named(manifest, "egg0").mirror.empty());
  for (const char* name : {"blob0", "blob1", "blob2", "blob3"}) {
    INFO(name);
    const ManifestEntry& e = entry_named(manifest, name);
    REQUIRE(e.mirror == "mirror/" + std::string(name) + ".mirror.txt");
    const std::vector<int> mirror = read_ground_truth((out.path / e.mirror).string());
    const Mesh mesh = load_mesh((out.path / e.file).string()).mesh;
    REQUIRE(static_cast<int>(mirror.size()) == e.vertex_count);
    const std::vector<int> exact = reflection_map(mesh);
    const std::vector<int> internal = internal_vertex_of_file_vertex(mesh);
    int close = 0;
    for (int f = 0; f < static_cast<int>(mirror.size()); ++f) {
      const int v = internal[f];
      if (v < 0 || exact[v] < 0) continue;
      const int found = internal.at(mirror[f]);
      close += (mesh.positions[found] - mesh.positions[exact[v]]).norm() < 0.15;
    }
    // blob3's missing faces lengthen the geodesics that pass near them.
    CHECK(close > (e.name == "blob3" ? 0.75 : 0.9) * mesh.vertex_count());
  }
  // The manifest carries the maps through a round trip, and the bench finds them.
  const Manifest read = read_manifest(out.path / "manifest.json");
  CHECK(entry_named(read, "blob1").mirror == "mirror/blob1.mirror.txt");
}

TEST_CASE("folder queries: symmetry files", "[folder_queries]") {
  TempFolder data("isopart-symmetry-file");
  const auto file = data.path / "symmetry.txt";
  { std::ofstream(file) << "# pairs\nmichael* 10 20\nmichael* 5 5  # on the plane\ncat3 1 2\n"; }
  const auto symmetry = read_symmetry_file(file);
  CHECK(symmetry.at("michael*") == std::vector<std::pair<int, int>>{{10, 20}, {5, 5}});
  CHECK(symmetry.at("cat3").size() == 1);
  { std::ofstream(file) << "cat3 1 2\ncat3 1\n"; }
  CHECK_THROWS_WITH(read_symmetry_file(file), Catch::Contains("symmetry.txt:2"));
  { std::ofstream(file) << "cat3 1 -2\n"; }
  CHECK_THROWS_WITH(read_symmetry_file(file), Catch::Contains("symmetry.txt:1"));
  { std::ofstream(file) << "# nothing\n"; }
  CHECK_THROWS_WITH(read_symmetry_file(file), Catch::Contains("no \"NAME A B\" lines"));
  CHECK_THROWS_WITH(read_symmetry_file(data.path / "absent.txt"),
                    Catch::Contains("absent.txt: cannot read the symmetry file"));
}
