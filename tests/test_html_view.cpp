// The HTML view's pieces: display decimation against the sphere it approximates, colours
// carried through a known map, every scan vertex coloured by a known per-vertex map and
// turned by the rotation that fits it, the legend and scale bars, and a page that is
// self-contained.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "correspondence_colors.hpp"
#include "display_mesh.hpp"
#include "hit_page.hpp"
#include "html_page.hpp"
#include "markdown_page.hpp"
#include "mesh_io.hpp"
#include "primitive_meshes.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using namespace isopart_test;

TEST_CASE("display decimation keeps a closed mesh on the sphere, with valid source vertices",
          "[view]") {
  const Mesh sphere = icosphere(4);  // 5120 faces
  const DisplayMesh shown = display_mesh(sphere, 1000);
  CHECK(shown.triangles.size() <= 1010);
  CHECK(shown.triangles.size() >= 900);
  // Closed genus 0: V - E + F = 2 with E = 3F / 2.
  const int v = static_cast<int>(shown.positions.size()), f = int(shown.triangles.size());
  CHECK(v - 3 * f / 2 + f == 2);
  std::set<int> sources(shown.source_vertex.begin(), shown.source_vertex.end());
  CHECK(sources.size() == shown.source_vertex.size());  // distinct full-mesh vertices
  for (std::size_t i = 0; i < shown.positions.size(); ++i) {
    CHECK(shown.positions[i].norm() == Approx(1).margin(0.03));  // still on the sphere
    // Near the vertex it stands for (a few edge lengths of the coarse mesh at most).
    CHECK((shown.positions[i] - sphere.positions[shown.source_vertex[i]]).norm() < 0.3);
  }
  for (const auto& t : shown.triangles)
    for (const int corner : t) CHECK((corner >= 0 && corner < v));
  // Small meshes are shown as they are.
  const DisplayMesh same = display_mesh(sphere, 100000);
  CHECK(same.triangles == sphere.triangles);
}

TEST_CASE("colours are carried through the map: a point at a sample takes its colour", "[view]") {
  const Mesh sphere = icosphere(2);
  const ColorField field = color_field(sphere);
  CHECK(field.at({-1, -1, -1}) == Rgb{30, 30, 30});
  CHECK(field.at({1, 1, 1}) == Rgb{235, 235, 235});
  CHECK(field.at({1, -1, 0})[0] == 235);
  const std::vector<Eigen::Vector3d> samples = {{0, 0, 0}, {10, 0, 0}};
  const std::vector<Rgb> colors = {Rgb{255, 0, 0}, Rgb{0, 0, 255}};
  const auto carried = carried_colors({{0.1, 0, 0}, {9.9, 0, 0}, {5, 0, 0}}, samples, colors, 1.0);
  CHECK(carried[0] == Rgb{255, 0, 0});
  CHECK(carried[1] == Rgb{0, 0, 255});
  CHECK(carried[2] == Rgb{128, 0, 128});  // halfway: an even blend
}

TEST_CASE("a page embeds three.js and its data and fetches nothing", "[view]") {
  const Mesh sphere = icosphere(2);
  Page page;
  page.title = "a <test> & page";
  page.scan_name = "scan";
  page.scan = page_mesh(sphere);
  PageHit hit;
  hit.title = "hit </script>";
  hit.facts = {{"name", "sphere"}};
  hit.mesh = page_mesh(sphere);
  hit.colors.assign(hit.mesh.mesh.positions.size(), Rgb{1, 2, 3});
  hit.scan_colors = hit.colors;
  page.hits.push_back(hit);
  const std::string html = html_page(page);
  CHECK(html.find("<title>a &lt;test&gt; &amp; page</title>") != std::string::npos);
  CHECK(html.find("REVISION") != std::string::npos);       // three.js inlined
  CHECK(html.find("OrbitControls") != std::string::npos);  // and its controls
  // The hit's title cannot end the data element.
  CHECK(html.find("hit \\u003c/script\\u003e") != std::string::npos);
  CHECK(html.find("<script src") == std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
  CHECK(html.find("isopart-data") != std::string::npos);
}

TEST_CASE("the bench report's Markdown becomes HTML: headings, tables, images, inline marks",
          "[view]") {
  const std::string html = markdown_to_html(
      "# Report\n\nLine one  \nline `two` with **bold**, *it* & [a link](x.html)\n\n"
      "| a | b |\n| --- | --- |\n| 1 <2 | **3** |\n\n![Plot](plot.svg)\n\n"
      "<details><summary>More</summary>\n\n| x |\n| --- |\n| y |\n\n</details>\n");
  CHECK(html.find("<h1>Report</h1>") != std::string::npos);
  CHECK(html.find("<p>Line one<br>\nline <code>two</code> with <strong>bold</strong>, "
                  "<em>it</em> &amp; <a href=\"x.html\">a link</a></p>") != std::string::npos);
  CHECK(html.find("<thead><tr><th>a</th><th>b</th></tr></thead>") != std::string::npos);
  CHECK(html.find("<tr><td>1 &lt;2</td><td><strong>3</strong></td></tr>") != std::string::npos);
  CHECK(html.find("<img src=\"plot.svg\" alt=\"Plot\">") != std::string::npos);
  CHECK(html.find("<details><summary>More</summary>") != std::string::npos);
  CHECK(html.find("<tr><td>y</td></tr>") != std::string::npos);
  const std::string page =
      markdown_page("t", "# Report\n\nfirst\n\nsecond\n", "Views", {{"best", "views/b.html"}});
  // The links come after the title's first paragraph, before the rest.
  const auto links = page.find("<a href=\"views/b.html\">best</a>");
  CHECK(page.find("<p>first</p>") < links);
  CHECK(links < page.find("<p>second</p>"));
}

// The page's data: the text of its JSON script element.
std::string page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"isopart-data\">";
  const std::size_t start = html.find(open);
  REQUIRE(start != std::string::npos);
  const std::size_t end = html.find("</script>", start);
  REQUIRE(end != std::string::npos);
  return html.substr(start + open.size(), end - start - open.size());
}

TEST_CASE("no name can open, end or comment out the page's data element", "[view]") {
  const Mesh sphere = icosphere(1);
  const std::string hostile = "<!--<script>&</script><!-- -->\xe2\x80\xa8\xe2\x80\xa9";
  Page page;
  page.title = hostile;
  page.notes = {hostile};
  page.scan_name = hostile;
  page.scan = page_mesh(sphere);
  PageHit hit;
  hit.title = hostile;
  hit.facts = {{hostile, hostile}};
  hit.mesh = page_mesh(sphere);
  hit.colors.assign(hit.mesh.mesh.positions.size(), Rgb{1, 2, 3});
  hit.scan_colors = hit.colors;
  page.hits.push_back(hit);
  const std::string html = html_page(page);
  const std::string data = page_data(html);
  for (const char* banned : {"<", ">", "&", "\xe2\x80\xa8", "\xe2\x80\xa9"}) {
    INFO(banned);
    CHECK(data.find(banned) == std::string::npos);
  }
  CHECK(data.find("\\u003c!--\\u003cscript\\u003e\\u0026") != std::string::npos);
  CHECK(data.find("\\u2028\\u2029") != std::string::npos);
  // The same JSON: every name reads back as it was given.
  const nlohmann::json parsed = nlohmann::json::parse(data);
  CHECK(parsed["title"] == hostile);
  CHECK(parsed["scan_name"] == hostile);
  CHECK(parsed["hits"][0]["title"] == hostile);
  CHECK(parsed["hits"][0]["facts"][0][1] == hostile);
  // After the data element come the viewer's script and the page's end, as written.
  CHECK(html.find("</script>\n<script>\n", html.find("isopart-data")) != std::string::npos);
  CHECK(html.find("<title>&lt;!--&lt;script&gt;&amp;") != std::string::npos);
}

TEST_CASE("isopart match --html writes the page, and says so when it cannot, report printed",
          "[view][cli]") {
  const std::string bunny = std::string(ISOPART_TEST_DATA) + "/bunny.off";
  TempDir scratch;
  const std::string page = scratch / "view.html";
  const ProcessResult written = run_isopart({"match", bunny, bunny, "--html", page});
  CHECK(written.exit_code == 0);
  CHECK(written.out.find("view: " + page) != std::string::npos);
  const std::string html = read_text(page);
  // The bunny's 1839 vertices and 3674 faces, shown as they are (no decimation needed).
  CHECK(html.find("\"vertices\":1839") != std::string::npos);
  CHECK(html.find("\"shown_faces\":3674") != std::string::npos);

  const std::string unwritable = scratch / "missing/view.html";
  const ProcessResult refused = run_isopart({"match", bunny, bunny, "--html", unwritable});
  CHECK(refused.exit_code == 1);
  CHECK(refused.out.find("kappa (source scale / target scale) = 1.0000") != std::string::npos);
  CHECK(refused.err == "isopart match: view not written: " + unwritable +
                           ": cannot open for writing (folder " + scratch / "missing" +
                           " does not exist)\n");
}

TEST_CASE(
    "every scan vertex takes the colour of its image; none is grey; the scan is turned "
    "by the map's fitted rotation",
    "[view]") {
  const Mesh bunny = load_mesh(std::string(ISOPART_TEST_DATA) + "/bunny.off").mesh;
  // The scan: the bunny turned by a known rotation, rescaled and moved; its vertex v is
  // the bunny's vertex v.
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  Mesh scan = bunny;
  for (Eigen::Vector3d& p : scan.positions) p = 0.4 * (turn * p) + Eigen::Vector3d(3, -1, 2);
  std::vector<int> image(scan.vertex_count());
  for (int v = 0; v < scan.vertex_count(); ++v) image[v] = v % 3 == 0 ? -1 : v;
  const ShapeDescriptor none;  // no sparse pairs: no sample positions are read
  const PageMesh scan_page = page_mesh(scan);
  const PageHit hit = correspondence_hit(none, scan_page, scan, bunny, none, image, {});
  REQUIRE(hit.scan_colors.size() == scan_page.mesh.source_vertex.size());
  const ColorField field = color_field(bunny);
  int grey = 0;
  for (std::size_t i = 0; i < hit.scan_colors.size(); ++i) {
    const int v = scan_page.mesh.source_vertex[i];
    const Rgb expected = v % 3 == 0 ? no_image_color : field.at(bunny.positions[v]);
    CHECK(hit.scan_colors[i] == expected);
    grey += v % 3 == 0;
  }
  CHECK(grey > 500);
  // The scan is shown turned back onto the bunny: the fitted rotation undoes `turn`.
  CHECK((hit.scan_turn - turn.transpose()).norm() < 1e-9);
  CHECK((fitted_rotation(scan, bunny, std::vector<int>(scan.vertex_count(), -1)) -
         Eigen::Matrix3d::Identity())
            .norm() == 0);
}

TEST_CASE("a page carries its legend, a scale bar per view, each hit's turn and kappa", "[view]") {
  const Mesh sphere = icosphere(2);
  Page page;
  page.title = "legend";
  page.scan_name = "scan";
  page.scan = page_mesh(sphere);
  page.legend = correspondence_legend();
  PageHit hit;
  hit.mesh = page_mesh(sphere);
  hit.colors.assign(hit.mesh.mesh.positions.size(), Rgb{1, 2, 3});
  hit.scan_colors = hit.colors;
  hit.scan_turn = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  hit.kappa = 2.5;
  page.hits.push_back(hit);
  const std::string html = html_page(page);
  CHECK(html.find("<ul id=\"legend\"></ul>") != std::string::npos);
  CHECK(html.find("<div class=\"scale-bar\" id=\"scan-scale\">") != std::string::npos);
  CHECK(html.find("<div class=\"scale-bar\" id=\"hit-scale\">") != std::string::npos);
  const nlohmann::json data = nlohmann::json::parse(page_data(html));
  REQUIRE(data["legend"].size() == page.legend.size());
  std::set<std::string> swatches;
  for (const auto& entry : data["legend"]) swatches.insert(entry["swatch"].get<std::string>());
  CHECK(swatches ==
        std::set<std::string>{"position_field", "no_image", "marker", "scale_bar", "none"});
  CHECK(data["legend"][1]["text"].get<std::string>().find("no image") != std::string::npos);
  CHECK(data["hits"][0]["kappa"] == 2.5);
  const auto turn = data["hits"][0]["scan_turn"].get<std::vector<double>>();
  REQUIRE(turn.size() == 9);
  CHECK(turn[0] == Approx(std::cos(0.5)));
  CHECK(turn[1] == Approx(-std::sin(0.5)));  // row by row
  CHECK(turn[3] == Approx(std::sin(0.5)));
  CHECK(turn[8] == Approx(1));
}

TEST_CASE(
    "isopart match --html: the map's colours, the legend, the truth's verdict and the "
    "orientation in words",
    "[view][cli]") {
  TempDir scratch;
  const ScaledBunny pair = write_scaled_bunny(scratch.path(), 0.37);
  const std::string &bunny = pair.bunny, &small = pair.small, &truth = pair.truth;
  const std::string page = scratch / "view.html";
  const ProcessResult run = run_isopart({"match", small, bunny, "--gt", truth, "--html", page});
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json data = nlohmann::json::parse(page_data(read_text(page)));
  CHECK(data["legend"].size() == correspondence_legend().size());
  const nlohmann::json& hit = data["hits"][0];
  CHECK(hit["kappa"].get<double>() == Approx(0.37).epsilon(0.05));
  std::map<std::string, std::string> facts;
  for (const auto& fact : hit["facts"]) facts[fact[0]] = fact[1];
  CHECK(facts["right"].rfind("yes: D_grd ", 0) == 0);
  CHECK(facts["orientation"].rfind("kept: left stays left", 0) == 0);
  CHECK(facts.count("flip") == 0);
  // The map is the identity nearly everywhere: the scan's colours are the target's.
  const std::string scan_colors = hit["scan_colors"], colors = hit["colors"];
  REQUIRE(scan_colors.size() == colors.size());
  int same = 0;
  for (std::size_t i = 0; i < colors.size(); ++i) same += scan_colors[i] == colors[i];
  CHECK(same > 0.9 * colors.size());
}
