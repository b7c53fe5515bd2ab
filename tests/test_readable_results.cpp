// What a user reads: hits listed by one order score shown with its parts, what became of
// each input mesh, and the CLI's answers at its edges (version, unknown command, ranges,
// labels, manifests, replacing a shape).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hit_confidence.hpp"
#include "input_changes.hpp"
#include "match.hpp"
#include "mesh_io.hpp"
#include "primitive_meshes.hpp"
#include "rigid_fit.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using namespace isopart_test;
namespace fs = std::filesystem;

namespace {

// An OFF file of `pieces` (each a mesh, its vertices offset along x), and `extra` lines of
// vertices appended after them (for duplicates).
std::string off_of(const std::vector<Mesh>& pieces, const std::vector<Eigen::Vector3d>& extra = {},
                   const std::vector<std::array<int, 3>>& extra_faces = {}) {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<int, 3>> faces;
  double shift = 0;
  for (const Mesh& piece : pieces) {
    const int base = static_cast<int>(positions.size());
    for (const Eigen::Vector3d& p : piece.positions)
      positions.push_back(p + Eigen::Vector3d(shift, 0, 0));
    for (const auto& t : piece.triangles) faces.push_back({t[0] + base, t[1] + base, t[2] + base});
    shift += 3;
  }
  for (const Eigen::Vector3d& p : extra) positions.push_back(p);
  for (const auto& f : extra_faces) faces.push_back(f);
  std::ostringstream out;
  out.precision(17);
  out << "OFF\n" << positions.size() << ' ' << faces.size() << " 0\n";
  for (const Eigen::Vector3d& p : positions) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const auto& f : faces) out << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  return out.str();
}

Mesh tetrahedron(double size) {
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {size, 0, 0}, {0, size, 0}, {0, 0, size}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return mesh;
}

// The ball with its vertex 0 written twice: the first face through vertex 0 uses the copy.
std::string ball_with_duplicated_vertex() {
  Mesh ball = icosphere(2);
  const int copy = ball.vertex_count();
  std::vector<std::array<int, 3>> faces = ball.triangles;
  for (auto& f : faces) {
    const auto corner = std::find(f.begin(), f.end(), 0);
    if (corner != f.end()) {
      *corner = copy;
      break;
    }
  }
  ball.triangles.clear();
  return off_of({ball}, {icosphere(2).positions[0]}, faces);
}

// The rows of a printed table: the lines after the dashes up to the first empty line,
// split on runs of two or more spaces.
std::vector<std::vector<std::string>> table_rows(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  bool body = false;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    if (!body) {
      body = !line.empty() && line.find_first_not_of('-') == std::string::npos;
      continue;
    }
    if (line.empty() || line.starts_with("...")) break;
    std::vector<std::string> cells;
    std::size_t start = 0;
    while (start < line.size()) {
      std::size_t gap = line.find("  ", start);
      if (gap == std::string::npos) gap = line.size();
      cells.push_back(line.substr(start, gap - start));
      start = line.find_first_not_of(' ', gap);
      if (start == std::string::npos) break;
    }
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST_CASE("loading reports the pieces dropped and the vertices merged", "[mesh_io][input]") {
  TempDir dir;
  write_text(dir / "pieces.off", off_of({icosphere(2), tetrahedron(0.5), icosphere(0)}));
  const LoadedMesh pieces = load_mesh(dir / "pieces.off");
  CHECK(pieces.report.components == 3);
  CHECK(pieces.report.dropped_piece_vertices == std::vector<int>{12, 4});
  CHECK(pieces.report.merged_vertices == 0);
  const std::string text = input_changes_text(input_changes(pieces, 0));
  CHECK_THAT(text, Catch::Contains("3 pieces, kept the largest (162 of 178 vertices") &&
                       Catch::Contains("dropped 2 pieces of 12, 4 vertices"));
  CHECK(pieces.report.dropped_piece_faces == 24);  // 20 + 4, not removed one by one
  CHECK_THAT(text, !Catch::Contains("faces removed"));

  write_text(dir / "twice.off", ball_with_duplicated_vertex());
  const LoadedMesh twice = load_mesh(dir / "twice.off");
  CHECK(twice.report.components == 1);
  CHECK(twice.report.merged_vertices == 1);
  CHECK(twice.report.dropped_piece_vertices.empty());
  CHECK(twice.mesh.vertex_count() == 162);
  CHECK_THAT(input_changes_text(input_changes(twice, 0)), Catch::Contains("1 vertex merged"));

  write_off(icosphere(2), dir / "ball.off");
  const LoadedMesh ball = load_mesh(dir / "ball.off");
  CHECK_FALSE(input_changes(ball, 162).changed());
  CHECK(input_changes(ball, 162, 3).changed());
  CHECK_THAT(input_changes_text(input_changes(ball, 162, 3)),
             Catch::Contains("paths measured with 3 faces closing boundary notches"));
  CHECK(input_changes_text(input_changes(ball, 162)) == "kept as given (162 vertices, 320 faces)");
  // A descriptor measured on fewer vertices than the mesh has: a decimated copy.
  CHECK_THAT(input_changes_text(input_changes(ball, 100)),
             Catch::Contains("geodesics on a copy decimated to 100 vertices"));
}

TEST_CASE("index, query and match say what became of their input", "[cli][input]") {
  TempDir dir;
  write_test_collection(dir.path() / "shapes", 3);
  write_text(dir / "pieces.off", off_of({icosphere(2), tetrahedron(0.5), icosphere(0)}));
  write_text(dir / "twice.off", ball_with_duplicated_vertex());

  const ProcessResult index =
      run_isopart({"index", dir / "db.sqlite", dir / "shapes", dir / "pieces.off", "--json"});
  INFO(index.err);
  REQUIRE(index.exit_code == 0);
  const auto indexed = nlohmann::json::parse(index.out);
  bool seen = false;
  for (const auto& file : indexed["files"]) {
    if (file["name"] != "pieces") continue;
    seen = true;
    CHECK(file["input"]["dropped_pieces"] == nlohmann::json::array({12, 4}));
    CHECK(file["input"]["components"] == 3);
    CHECK(file["input"]["vertices"] == 162);
  }
  CHECK(seen);
  const ProcessResult noted = run_isopart({"index", dir / "other.sqlite", dir / "pieces.off"});
  CHECK_THAT(noted.err, Catch::Contains("pieces.off: 3 pieces, kept the largest"));

  const ProcessResult query = run_isopart({"query", dir / "db.sqlite", dir / "twice.off"});
  INFO(query.err);
  REQUIRE(query.exit_code == 0);
  CHECK_THAT(query.out, Catch::Contains("input: 1 vertex merged"));
  const ProcessResult query_json =
      run_isopart({"query", dir / "db.sqlite", dir / "pieces.off", "--json"});
  REQUIRE(query_json.exit_code == 0);
  const auto input = nlohmann::json::parse(query_json.out)["input"];
  CHECK(input["dropped_pieces"] == nlohmann::json::array({12, 4}));
  CHECK(input["merged_vertices"] == 0);
  CHECK(input["decimated_to"].is_null());

  const ProcessResult match =
      run_isopart({"match", dir / "twice.off", dir / "pieces.off", "--json"});
  INFO(match.err);
  REQUIRE(match.exit_code == 0);
  const auto pair = nlohmann::json::parse(match.out);
  CHECK(pair["source"]["input"]["merged_vertices"] == 1);
  CHECK(pair["target"]["input"]["dropped_pieces"] == nlohmann::json::array({12, 4}));
  const ProcessResult match_table = run_isopart({"match", dir / "twice.off", dir / "pieces.off"});
  CHECK_THAT(match_table.out, Catch::Contains("input: 1 vertex merged") &&
                                  Catch::Contains("input: 3 pieces, kept the largest"));
}

TEST_CASE("isopart query lists its hits by one order score, shown with its parts",
          "[query][cli][order]") {
  TempDir dir;
  write_test_collection(dir.path() / "shapes", 10);
  REQUIRE(run_isopart({"index", dir / "db.sqlite", dir / "shapes", "--label", "ball", "--json"})
              .exit_code == 0);
  write_off(stretched(icosphere(2), {0.6, 0.65, 0.5}), dir / "scan.off");
  // --survivors 6 of --top 8: five re-ranked with their refined maps, one by stage 2 alone,
  // two by stage 1 alone (the rigid fit off: these ellipsoids fit one another within it).
  const std::vector<std::string> query = {
      "query", dir / "db.sqlite", dir / "scan.off", "--top", "8", "--survivors",
      "6",     "--no-rigid-fit"};
  std::vector<std::string> json_query = query;
  json_query.push_back("--json");
  const ProcessResult as_json = run_isopart(json_query);
  INFO(as_json.err);
  REQUIRE(as_json.exit_code == 0);
  const auto hits = nlohmann::json::parse(as_json.out)["hits"];
  REQUIRE(hits.size() == 8);
  std::vector<std::string> tiers;
  for (std::size_t r = 0; r < hits.size(); ++r) {
    const auto& hit = hits[r];
    tiers.push_back(hit["order"]["tier"].get<std::string>());
    const double x = hit["order"]["tier_score"].get<double>();
    const int tier = tiers.back() == "rigid fit" ? 0
                     : tiers.back() == "re-rank" ? 1
                     : tiers.back() == "stage 2" ? 2
                                                 : 3;
    CHECK(hit["order_score"].get<double>() == Approx(tier + x / (1 + x)));
    if (r > 0) CHECK(hit["order_score"].get<double>() >= hits[r - 1]["order_score"].get<double>());
    if (tiers.back() == "stage 1") {
      // Its place in stage 1's order (the signature and D_iso taken in turn), with both.
      CHECK(x == hit["order"]["stage1_rank"].get<double>());
      CHECK(hit["order"]["stage1_distortion"].get<double>() ==
            hit["search_distortion"].get<double>());
      CHECK(hit["order"]["signature_distance"].is_number());
    } else {
      CHECK(hit["order"]["dhat_iso"].is_number());
      CHECK(hit["order"]["chord_imbalance"].is_number());
    }
    if (tiers.back() == "re-rank") CHECK(x == hit["stage2_score"].get<double>());
    if (tiers.back() == "re-rank") CHECK(hit["order"]["refined_dhat_iso"].is_number());
  }
  CHECK(tiers == std::vector<std::string>{"re-rank", "re-rank", "re-rank", "re-rank", "re-rank",
                                          "stage 2", "stage 1", "stage 1"});

  const ProcessResult table = run_isopart(query);
  REQUIRE(table.exit_code == 0);
  CHECK_THAT(table.out, Catch::Contains("order score") &&
                            Catch::Contains("order = the tier that placed the hit"));
  const auto rows = table_rows(table.out);
  REQUIRE(rows.size() == 8);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    REQUIRE(rows[r].size() >= 5);
    CHECK(rows[r][1] == hits[r]["name"].get<std::string>());
    if (r > 0) CHECK(std::stod(rows[r][3]) >= std::stod(rows[r - 1][3]));
    CHECK_THAT(rows[r][4], Catch::StartsWith(tiers[r]));
  }

  // With the rigid fit: the survivors the scan fits within the threshold first, by their
  // residual over it; the order score still non-decreasing.
  std::vector<std::string> fitted_query = query;
  fitted_query.back() = "--json";
  const ProcessResult fitted = run_isopart(fitted_query);
  REQUIRE(fitted.exit_code == 0);
  const auto fitted_hits = nlohmann::json::parse(fitted.out)["hits"];
  REQUIRE(fitted_hits.size() == 8);
  bool fits_ended = false;
  int fits = 0;
  for (std::size_t r = 0; r < fitted_hits.size(); ++r) {
    const auto& order = fitted_hits[r]["order"];
    if (r > 0)
      CHECK(fitted_hits[r]["order_score"].get<double>() >=
            fitted_hits[r - 1]["order_score"].get<double>());
    if (order["tier"] == "rigid fit") {
      CHECK_FALSE(fits_ended);
      ++fits;
      CHECK(order["rigid_residual"].get<double>() < isopart::rigid_fit_threshold);
      CHECK(order["tier_score"].get<double>() ==
            Approx(order["rigid_residual"].get<double>() / isopart::rigid_fit_threshold));
      CHECK(fitted_hits[r]["confidence"].get<double>() == isopart::rigid_fit_confidence);
    } else {
      fits_ended = true;
      if (order.contains("rigid_residual"))
        CHECK(order["rigid_residual"].get<double>() >= isopart::rigid_fit_threshold);
    }
  }
  CHECK(fits > 0);
}

TEST_CASE("the CLI says what is wrong at its edges", "[cli][edges]") {
  TempDir dir;
  const ProcessResult version = run_isopart({"--version"});
  CHECK(version.exit_code == 0);
  CHECK_THAT(version.out, Catch::StartsWith("isopart ") && Catch::Contains("."));

  const ProcessResult unknown = run_isopart({"serach", "db"});
  CHECK(unknown.exit_code != 0);
  CHECK_THAT(unknown.err, Catch::Contains("unknown command 'serach'") && Catch::Contains("query") &&
                              Catch::Contains("index"));

  write_test_collection(dir.path() / "shapes", 3);
  REQUIRE(run_isopart({"index", dir / "db.sqlite", dir / "shapes", "--label", "ball", "--json"})
              .exit_code == 0);
  const std::string scan = dir.path() / "shapes" / "shape_001.off";
  const ProcessResult top = run_isopart({"query", dir / "db.sqlite", scan, "--top", "0"});
  CHECK(top.exit_code != 0);
  CHECK_THAT(top.err, Catch::Contains("--top must be at least 1"));
  CHECK(top.err.size() < 200);
  const ProcessResult label = run_isopart({"query", dir / "db.sqlite", scan, "--label", "nosuch"});
  CHECK(label.exit_code != 0);
  CHECK_THAT(label.err, Catch::Contains("no stored shape has the label 'nosuch'") &&
                            Catch::Contains("labels: ball"));

  // match --top K: K candidate rows (and the chosen one), numbered as in the JSON.
  const std::string other = dir.path() / "shapes" / "shape_002.off";
  const ProcessResult few = run_isopart({"match", scan, other, "--top", "3"});
  INFO(few.err);
  REQUIRE(few.exit_code == 0);
  const ProcessResult all = run_isopart({"match", scan, other, "--json"});
  REQUIRE(all.exit_code == 0);
  const auto pair = nlohmann::json::parse(all.out);
  const int chosen = pair["chosen"].get<int>();
  const auto rows = table_rows(few.out);
  CHECK(rows.size() == (chosen < 3 ? 3u : 4u));
  int chosen_row = -1;
  for (const auto& row : rows)
    if (row.back().find("<- chosen") != std::string::npos) chosen_row = std::stoi(row.front());
  CHECK(chosen_row == chosen);
  CHECK(pair["candidates"][chosen]["candidate"] == chosen);
  // The chosen map is shortlisted; at most MatchParams::shortlist are, besides mirror-composed
  // repairs of them; the table marks the others' verification with "*".
  CHECK(pair["candidates"][chosen]["shortlisted"].get<bool>());
  int shortlisted = 0;
  for (const auto& c : pair["candidates"])
    shortlisted += c["shortlisted"].get<bool>() && !c["mirror_composed"].get<bool>();
  CHECK(shortlisted >= 1);
  CHECK(shortlisted <= isopart::MatchParams{}.shortlist);
  for (const auto& row : rows) {
    REQUIRE(row.size() > 4);
    const bool marked = row[4].find('*') != std::string::npos;
    CHECK(marked != pair["candidates"][std::stoi(row.front())]["shortlisted"].get<bool>());
  }
  CHECK_THAT(few.out, Catch::Contains(std::to_string(pair["candidates"].size() - rows.size()) +
                                      " more candidates"));
  CHECK(table_rows(run_isopart({"match", scan, other}).out).size() ==
        std::min<std::size_t>(pair["candidates"].size(), 10) + (chosen < 10 ? 0 : 1));
}

TEST_CASE("index: a manifest names files given one by one; another file replaces with --force",
          "[cli][edges][indexer]") {
  TempDir dir;
  const fs::path collection = dir.path() / "collection";
  fs::create_directories(collection / "complete");
  write_off(stretched(icosphere(2), {1, 1.2, 0.8}), (collection / "complete/b0.off").string());
  write_text(collection / "manifest.json", R"({"shapes": [
      {"file": "complete/b0.off", "name": "ball_0", "label": "ball", "kind": "complete"}]})");
  const ProcessResult one =
      run_isopart({"index", dir / "db.sqlite", (collection / "complete/b0.off").string()});
  INFO(one.err);
  REQUIRE(one.exit_code == 0);
  const auto listed = nlohmann::json::parse(run_isopart({"list", dir / "db.sqlite", "--json"}).out);
  INFO(listed.dump());
  REQUIRE(listed.size() == 1);
  CHECK(listed[0]["name"] == "ball_0");
  CHECK(listed[0]["label"] == "ball");

  // Another file with the name of a stored shape: refused, saying how, unless --force.
  fs::create_directories(dir.path() / "elsewhere");
  write_off(stretched(icosphere(2), {1, 1.4, 0.7}), dir / "elsewhere/ball_0.off");
  const ProcessResult refused =
      run_isopart({"index", dir / "db.sqlite", dir / "elsewhere/ball_0.off"});
  CHECK(refused.exit_code != 0);
  CHECK_THAT(refused.err,
             Catch::Contains("'ball_0' is indexed from") && Catch::Contains("--force replaces it"));
  const auto kept = nlohmann::json::parse(run_isopart({"list", dir / "db.sqlite", "--json"}).out);
  CHECK_THAT(kept[0]["source"].get<std::string>(), Catch::Contains("complete"));
  const ProcessResult forced =
      run_isopart({"index", dir / "db.sqlite", dir / "elsewhere/ball_0.off", "--force"});
  CHECK(forced.exit_code == 0);
  const auto replaced =
      nlohmann::json::parse(run_isopart({"list", dir / "db.sqlite", "--json"}).out);
  CHECK_THAT(replaced[0]["source"].get<std::string>(), Catch::Contains("elsewhere"));
}
