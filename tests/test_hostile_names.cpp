// Names that are any bytes (not UTF-8, markup, backslashes): stored as given, shown in one
// reversible escaped form by every front end (engine/text_escape.hpp), and every JSON text
// and page still valid.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "json_text.hpp"
#include "store.hpp"
#include "test_indexer_support.hpp"
#include "text_escape.hpp"

using namespace isopart;
using isopart_test::run_isopart;
using isopart_test::TempDir;

TEST_CASE("escaped text keeps valid UTF-8 and writes every other byte as \\xHH", "[names]") {
  CHECK(escaped_text("plain-name_1") == "plain-name_1");
  CHECK(escaped_text("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x90\x87") ==
        "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x90\x87");
  CHECK(escaped_text("bad\xffname") == "bad\\xffname");
  CHECK(escaped_text("a\\b") == "a\\\\b");
  CHECK(escaped_text("a\\xffb") == "a\\\\xffb");             // the four characters, not the byte
  CHECK(escaped_text("\xc0\xaf") == "\\xc0\\xaf");           // overlong '/'
  CHECK(escaped_text("\xed\xa0\x80") == "\\xed\\xa0\\x80");  // a UTF-16 surrogate
  CHECK(escaped_text("\xe2\x80") == "\\xe2\\x80");           // cut short
  CHECK(escaped_text("\xf4\x90\x80\x80") == "\\xf4\\x90\\x80\\x80");  // past U+10FFFF
  CHECK(escaped_text("esc\x1b[2J\xc2\x85") == "esc\x1b[2J\xc2\x85");
  CHECK(escaped_text("esc\x1b[2J\xc2\x85", TextTarget::terminal) == "esc\\x1b[2J\\xc2\\x85");
  CHECK(escaped_text("\x7f\t", TextTarget::terminal) == "\\x7f\\x09");
  CHECK(unescaped_text("bad\\xFFname") == std::string("bad\xffname"));
  CHECK_FALSE(unescaped_text("lone \\ backslash"));
  CHECK_FALSE(unescaped_text("\\x4"));

  // Any byte string: valid UTF-8 once escaped (JSON dumps it strictly), and read back whole.
  std::mt19937 random(38);
  for (int k = 0; k < 1000; ++k) {
    std::string bytes(random() % 24, '\0');
    for (char& c : bytes) c = static_cast<char>(random() % 256);
    for (const TextTarget target : {TextTarget::data, TextTarget::terminal}) {
      const std::string shown = escaped_text(bytes, target);
      CHECK_NOTHROW(nlohmann::json(shown).dump());
      CHECK(unescaped_text(shown) == bytes);
    }
  }
  // JSON: every string and key escaped, so dumping never throws.
  const nlohmann::json raw = {{"name", "bad\xffname"}, {"labels", {{"l\xfe", 1}}}};
  CHECK(json_text(raw) == R"({"labels":{"l\\xfe":1},"name":"bad\\xffname"})");
}

namespace {

// The text of a page's JSON data element.
std::string page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"isopart-data\">";
  const std::size_t start = html.find(open);
  if (start == std::string::npos) return {};
  const std::size_t end = html.find("</script>", start);
  return html.substr(start + open.size(), end - start - open.size());
}

}  // namespace

TEST_CASE(
    "a shape named with bytes that are not UTF-8 or with markup can be listed, queried "
    "and matched in every format",
    "[names][cli]") {
  TempDir dir;
  const auto shapes = dir.path() / "shapes";
  std::filesystem::create_directories(shapes);
  const std::string bad = (shapes / "bad\xffname.off").string();
  const std::string markup = (shapes / "<!--<script>.off").string();
  const std::string plain = (shapes / "plain.off").string();
  write_off(isopart_test::stretched(icosphere(2), {1.0, 0.8, 0.6}), bad);
  write_off(isopart_test::stretched(icosphere(2), {1.0, 0.7, 0.5}), markup);
  write_off(isopart_test::stretched(icosphere(2), {1.0, 0.9, 0.4}), plain);
  const std::string db = dir / "shapes.db";
  REQUIRE(run_isopart({"index", db, shapes.string()}).exit_code == 0);

  const auto table = run_isopart({"list", db});
  REQUIRE(table.exit_code == 0);
  CHECK_THAT(table.out, Catch::Contains("bad\\xffname"));
  CHECK(table.out.find('\xff') == std::string::npos);

  const auto listed = run_isopart({"list", db, "--json"});
  REQUIRE(listed.exit_code == 0);
  std::vector<std::string> names;
  for (const nlohmann::json& shape : nlohmann::json::parse(listed.out))
    names.push_back(shape["name"]);
  CHECK(names == std::vector<std::string>{"<!--<script>", "bad\\xffname", "plain"});

  const auto queried = run_isopart({"query", db, bad, "--top", "3", "--survivors", "2", "--json"});
  REQUIRE(queried.exit_code == 0);
  const nlohmann::json result = nlohmann::json::parse(queried.out);
  CHECK(result["query"] == escaped_text(bad));
  CHECK(result["hits"][0]["name"] == "bad\\xffname");

  const std::string page = dir / "page.html";
  const auto viewed =
      run_isopart({"query", db, markup, "--top", "3", "--survivors", "3", "--html", page});
  REQUIRE(viewed.exit_code == 0);
  const std::string data = page_data(isopart_test::read_text(page));
  REQUIRE(!data.empty());
  CHECK(data.find("<!--") == std::string::npos);
  CHECK(data.find("<script") == std::string::npos);
  CHECK_THAT(data, Catch::Contains("bad\\\\xffname"));
  CHECK_NOTHROW(nlohmann::json::parse(data));

  const auto matched = run_isopart({"match", bad, markup, "--json"});
  REQUIRE(matched.exit_code == 0);
  CHECK_NOTHROW(nlohmann::json::parse(matched.out));
  const std::string match_page = dir / "match.html";
  const auto match_viewed = run_isopart({"match", markup, bad, "--html", match_page});
  REQUIRE(match_viewed.exit_code == 0);
  const std::string match_data = page_data(isopart_test::read_text(match_page));
  CHECK(match_data.find("<!--") == std::string::npos);
  CHECK(match_data.find('\xff') == std::string::npos);
  CHECK_NOTHROW(nlohmann::json::parse(match_data));
}

TEST_CASE("info prints labels escaped as list does", "[names][cli]") {
  TempDir dir;
  const std::string mesh = dir / "ball.off";
  write_off(icosphere(2), mesh);
  const std::string db = dir / "shapes.db";
  REQUIRE(run_isopart({"index", db, mesh, "--label", "evil\x1b[2J\xff"}).exit_code == 0);
  const auto info = run_isopart({"info", db});
  REQUIRE(info.exit_code == 0);
  CHECK(info.out.find('\x1b') == std::string::npos);
  CHECK_THAT(info.out, Catch::Contains("evil\\x1b[2J\\xff 1"));
  const auto listed = run_isopart({"list", db});
  CHECK_THAT(listed.out, Catch::Contains("evil\\x1b[2J\\xff"));
  const auto json = run_isopart({"info", db, "--json"});
  REQUIRE(json.exit_code == 0);
  CHECK(nlohmann::json::parse(json.out)["labels"].contains("evil\x1b[2J\\xff"));
}

TEST_CASE(
    "a corpus of 1,000 random byte strings as names and labels: list and query JSON parse, "
    "the page's data has no '<'",
    "[names][cli]") {
  TempDir dir;
  const std::string db = dir / "hostile.db";
  const std::string scan = dir / "ball.off";
  write_off(icosphere(1), scan);
  const ShapeDescriptor descriptor = describe_shape(icosphere(1), DescriptorParams{});
  std::mt19937 random(1000);
  std::set<std::string> names;
  std::vector<StoredShape> shapes;
  for (const std::string fixed : {"<!--<script>", "</script><b>x", "a\xe2\x80\xa8z", "bad\xffname"})
    names.insert(fixed);
  while (names.size() < 1000) {
    std::string bytes(1 + random() % 24, '\0');
    for (char& c : bytes) c = static_cast<char>(random() % 256);
    names.insert(bytes);
  }
  for (const std::string& name : names) {
    StoredShape& shape = shapes.emplace_back();
    shape.name = name;
    std::string label(random() % 12, '\0');
    for (char& c : label) c = static_cast<char>(random() % 256);
    shape.label = label;
    shape.source_path = scan;  // the page loads each hit's mesh
    shape.content_hash = "fnv1a64:0000000000000001";
    shape.descriptor = descriptor;
  }
  Store::open(db).put_batch(shapes);
  std::set<std::string> shown;
  for (const std::string& name : names) shown.insert(escaped_text(name));

  const auto listed = run_isopart({"list", db, "--json"});
  REQUIRE(listed.exit_code == 0);
  const nlohmann::json list = nlohmann::json::parse(listed.out);
  REQUIRE(list.size() == 1000);
  for (const nlohmann::json& shape : list) {
    CHECK(shown.contains(shape["name"].get<std::string>()));
    CHECK(unescaped_text(shape["label"].get<std::string>()));
  }

  const std::string page = dir / "page.html";
  const auto queried = run_isopart(
      {"query", db, scan, "--top", "30", "--survivors", "30", "--json", "--html", page, "-j", "2"});
  INFO(queried.err);
  REQUIRE(queried.exit_code == 0);
  const nlohmann::json result = nlohmann::json::parse(queried.out);
  REQUIRE(result["hits"].size() == 30);
  for (const nlohmann::json& hit : result["hits"])
    CHECK(shown.contains(hit["name"].get<std::string>()));

  const std::string html = isopart_test::read_text(page);
  const std::string data = page_data(html);
  REQUIRE(!data.empty());
  CHECK(data.find('<') == std::string::npos);
  CHECK(data.find('>') == std::string::npos);
  CHECK(data.find("\xe2\x80\xa8") == std::string::npos);
  // The data element ends at its own closing tag: nothing in it opened another element.
  CHECK(html.find("</script>", html.find("id=\"isopart-data\">")) ==
        html.find("id=\"isopart-data\">") + std::string("id=\"isopart-data\">").size() +
            data.size());
  CHECK_NOTHROW(nlohmann::json::parse(data));
  CHECK(nlohmann::json::parse(data).dump().find("\\\\x") != std::string::npos);
}
