// `isopart demo`: the main job end to end on an embedded default. Generates a small
// synthetic collection (five creature classes, posed), indexes the complete shapes,
// and queries every partial scan (cut from poses that are not stored, rescaled,
// reshuffled), printing the top hit, its scale and the correspondence error.
#include <fmt/core.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "creature_catalog.hpp"
#include "evaluation.hpp"
#include "index_run.hpp"
#include "match_options.hpp"
#include "query_run.hpp"
#include "report_format.hpp"
#include "result_pages.hpp"
#include "synth_collection.hpp"

namespace {

struct DemoOptions {
  std::string out = "isopart-demo";
  int threads = 2;
  bool json = false;
};

// D_grd (eq. 8) of a matched hit's dense map, with the partial's ground truth; the
// stored pose shares the class connectivity, so the ground truth holds for it.
double dense_error(const isopart::QueryHit& hit, const isopart::QueryResult& result,
                   const std::filesystem::path& ground_truth) {
  using namespace isopart;
  const Mesh target = load_mesh(hit.source_path).mesh;
  const auto solver = make_geodesic_solver(target, hit.shape.descriptor.params.backend);
  return ground_truth_distortion(
      to_file_vertices(hit.match.dense().pairs, result.scan_shape, hit.shape.descriptor),
      read_ground_truth(ground_truth.string()), target, *solver,
      hit.shape.descriptor.samples.max_geodesic);
}

void run(const DemoOptions& options) {
  using namespace isopart;
  namespace fs = std::filesystem;
  const bool progress = !options.json;
  const fs::path out = options.out;
  synth::SynthOptions synth_options;
  synth_options.classes = synth::original_creature_class_names();  // the five of the demo
  synth_options.poses = 3;
  synth_options.partials = 2;
  synth_options.vertices = 3000;
  synth_options.partials_from_unstored_poses = true;
  if (progress) fmt::print("1/3 generating a synthetic collection in {}\n", out.string());
  const Manifest manifest = synth::generate_collection(synth_options, out);

  const fs::path database = out / "demo.db";
  fs::remove(database);
  Store store = Store::open(database.string());
  std::vector<IndexEntry> entries;
  for (const auto& shape : manifest.shapes)
    if (shape.kind == "complete")
      entries.push_back({(out / shape.file).string(), fs::absolute(out / shape.file).string(),
                         shape.name, shape.label});
  IndexOptions index_options;
  index_options.threads = options.threads;
  if (progress)
    fmt::print("2/3 indexing {} complete shapes into {}\n", entries.size(), database.string());
  const IndexSummary summary = index_entries(store, entries, index_options);
  if (summary.failed > 0) throw std::runtime_error("demo: indexing failed");

  if (progress) fmt::print("3/3 querying every partial scan\n\n");
  QueryParams params;
  params.top = 3;
  params.threads = options.threads;
  isopart_cli::Table table(
      {"query", "class", "top hit", "D_iso(1)", "verification", "kappa", "true", "D_grd dense"});
  nlohmann::json rows = nlohmann::json::array();
  int correct = 0, queries = 0;
  std::string last_partial;
  for (const auto& shape : manifest.shapes)
    if (shape.kind == "partial") last_partial = shape.file;
  const fs::path view = out / "view.html";
  for (const auto& shape : manifest.shapes) {
    if (shape.kind != "partial") continue;
    const QueryResult result = run_query(store, (out / shape.file).string(), params);
    if (shape.file == last_partial)
      isopart_cli::write_query_page(result, (out / shape.file).string(), view.string());
    const QueryHit& top = result.hits.at(0);
    const bool same_class = top.label == shape.label;
    // The partial is `scale` times its source; stored poses are at scale 1.
    const double error = same_class ? dense_error(top, result, out / shape.ground_truth) : NAN;
    correct += same_class;
    ++queries;
    rows.push_back({{"query", shape.name},
                    {"label", shape.label},
                    {"top_hit", top.name},
                    {"top_label", top.label},
                    {"search_distortion", top.search_distortion},
                    {"verification_score", top.match.score()},
                    {"dhat_iso", top.match.dense().dhat_iso},
                    {"kappa", top.kappa},
                    {"true_scale", shape.scale},
                    {"d_grd_dense", error}});
    table.add({shape.name, shape.label, top.name, fmt::format("{:.4f}", top.search_distortion),
               fmt::format("{:.3f}", top.match.score()), fmt::format("{:.3f}", top.kappa),
               fmt::format("{:.3f}", shape.scale),
               same_class ? fmt::format("{:.3f}", error) : "wrong class"});
  }
  if (options.json) {
    isopart_cli::print_json(nlohmann::json{
        {"queries", rows}, {"top_hit_class_correct", correct}, {"query_count", queries}});
    return;
  }
  table.print();
  fmt::print(
      "\ntop hit of the right class for {} of {} partial scans; kappa = query scale "
      "relative to the hit, 'true' = the scale the scan was made at\n",
      correct, queries);
  fmt::print("the last query in 3D: open {} in a browser\n", view.string());
  fmt::print("try: isopart query {} {} --html {}/query.html\n", database.string(),
             (out / last_partial).string(), out.string());
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand("demo", "Generate, index and query a small collection");
  cmd->add_option("--out", options->out, "folder for the collection and database");
  isopart_cli::add_threads_option(*cmd, "-j,--threads", options->threads, "threads");
  cmd->add_flag("--json", options->json, "print one JSON object");
  cmd->callback([options] { run(*options); });
}
