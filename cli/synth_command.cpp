// `isopart synth OUTDIR`: writes a synthetic collection (posed creature classes, partial
// scans, ground truth, mirror maps, manifest.json) deterministically from a seed; or,
// with --from-folder, the manifest of a folder of real meshes, and with --partials,
// --range-scans or --hold-out also queries with ground truth cut from its meshes.
#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "collection_reader.hpp"
#include "commands.hpp"
#include "creature_catalog.hpp"
#include "folder_queries.hpp"
#include "report_format.hpp"
#include "synth_collection.hpp"

namespace {

struct SynthCommandOptions {
  std::string outdir;
  std::string from_folder;
  std::string partial_source = "stored";
  std::string classes_from;
  std::string symmetry_from;
  int hold_out = 0;
  bool folder_queries = false;  // --from-folder with --partials, --range-scans or --hold-out
  bool json = false;
  isopart::synth::SynthOptions synth;
};

void print_table(const isopart::Manifest& manifest) {
  isopart_cli::Table table({"name", "label", "kind", "vertices", "scale", "area", "source", "cut"});
  for (const auto& e : manifest.shapes) {
    const bool partial = e.kind == "partial";  // else complete or held out
    table.add({e.name, e.label, e.kind, std::to_string(e.vertex_count),
               fmt::format("{:.3f}", e.scale),
               partial ? fmt::format("{:.3f}", e.area_fraction) : "1",
               partial ? e.source + (e.source_stored ? "" : " (not stored)") : "",
               partial ? e.cut + (e.holes ? fmt::format(", {} hole(s)", e.holes) : "") +
                             (e.remeshed ? ", remeshed" : "")
                       : ""});
  }
  table.print();
}

void run_synth(SynthCommandOptions& options) {
  using namespace isopart::synth;
  const std::filesystem::path outdir(options.outdir);
  isopart::Manifest manifest;
  // Range scans are scaled like the plane cuts.
  options.synth.range_scan.min_scale = options.synth.partial.min_scale;
  options.synth.range_scan.max_scale = options.synth.partial.max_scale;
  const bool show_progress = !options.json && isatty(fileno(stderr)) != 0;
  const Progress progress = [&](const std::string& message) {
    if (show_progress) fmt::print(stderr, "synth: {}\n", message);
  };
  if (options.folder_queries) {
    FolderQueryOptions folder;
    folder.partials = options.synth.partials;
    folder.range_scans = options.synth.range_scans;
    folder.hold_out = options.hold_out;
    folder.seed = options.synth.seed;
    if (!options.classes_from.empty()) folder.classes = read_classes_file(options.classes_from);
    if (!options.symmetry_from.empty()) folder.symmetry = read_symmetry_file(options.symmetry_from);
    folder.partial = options.synth.partial;
    folder.range_scan = options.synth.range_scan;
    manifest =
        generate_folder_queries(read_collection(options.from_folder), folder, outdir, progress);
  } else if (!options.from_folder.empty()) {
    const Collection collection = read_collection(options.from_folder);
    std::filesystem::create_directories(outdir);
    manifest = rebased(collection.manifest, collection.root, outdir);
    write_manifest(manifest, outdir);
  } else {
    options.synth.partials_from_unstored_poses = options.partial_source == "unstored";
    manifest = generate_collection(options.synth, outdir, progress);
  }
  if (options.json) {
    nlohmann::json out = to_json(manifest);
    out["outdir"] = outdir.string();
    isopart_cli::print_json(out);
  } else {
    print_table(manifest);
    fmt::print("{} shapes, manifest {}\n", manifest.shapes.size(),
               (outdir / "manifest.json").string());
  }
}

}  // namespace

void add_synth_command(CLI::App& app) {
  auto options = std::make_shared<SynthCommandOptions>();
  auto& synth = options->synth;
  CLI::App* command = app.add_subcommand(
      "synth",
      "Write a synthetic collection with ground truth: posed articulated classes (shared "
      "vertex ids within a class, exact mirror maps), plane-cut partial scans and "
      "single-view range scans");
  command->add_option("OUTDIR", options->outdir, "Output folder")->required();
  std::string class_help = "Classes to generate, comma separated (";
  for (const auto& name : isopart::synth::creature_class_names()) class_help += name + " ";
  class_help.back() = ')';
  auto* classes = command->add_option("--classes", synth.classes, class_help + "; default all")
                      ->delimiter(',')
                      ->check(CLI::IsMember(isopart::synth::creature_class_names()));
  auto* poses = command->add_option("--poses", synth.poses, "Complete shapes (poses) per class")
                    ->capture_default_str();
  auto* partials =
      command->add_option("--partials", synth.partials, "Plane-cut partial scans per class")
          ->capture_default_str();
  auto* range_scans =
      command
          ->add_option("--range-scans", synth.range_scans,
                       "Single-view range scans per class (a depth camera's view from a random "
                       "viewpoint: front-facing surface, self-occlusion holes)")
          ->capture_default_str();
  auto* amplitude =
      command->add_option("--pose-amplitude", synth.pose_amplitude, "Scale of every joint range")
          ->capture_default_str();
  auto* features =
      command
          ->add_option("--front-back-features", synth.front_back_features,
                       "Bipeds: a nose, buttocks, a chest and calves of this relative size (1: "
                       "bulges of about 2 cm on the 1.75 m human, 3: about 6 cm; 0: none, the "
                       "bipeds nearly symmetric front to back)")
          ->capture_default_str();
  command->add_option("--seed", synth.seed, "Seed; same seed, same bytes")->capture_default_str();
  auto* vertices =
      command->add_option("--vertices", synth.vertices, "Vertices per complete shape, roughly")
          ->capture_default_str();
  auto* source =
      command
          ->add_option("--partial-source", options->partial_source,
                       "Cut partials from stored poses, or from extra poses never written "
                       "(the manifest says source_stored: false)")
          ->check(CLI::IsMember({"stored", "unstored"}))
          ->capture_default_str();
  auto& p = synth.partial;
  std::vector<CLI::Option*> partial_options{
      command->add_option("--min-fraction", p.min_fraction, "Least kept area fraction")
          ->capture_default_str(),
      command->add_option("--max-fraction", p.max_fraction, "Largest kept area fraction")
          ->capture_default_str(),
      command->add_option("--hole-probability", p.hole_probability, "Chance of 1-2 holes")
          ->capture_default_str(),
      command
          ->add_option("--remesh-probability", p.remesh_probability,
                       "Chance a partial is remeshed (new connectivity)")
          ->capture_default_str(),
      command->add_option("--min-scale", p.min_scale, "Least scale factor of a partial")
          ->capture_default_str(),
      command->add_option("--max-scale", p.max_scale, "Largest scale factor of a partial")
          ->capture_default_str()};
  auto& r = synth.range_scan;
  for (CLI::Option* option :
       {command
            ->add_option("--scan-noise", r.depth_noise,
                         "Range scans: depth noise sigma along the view ray, as a fraction of "
                         "the bounding-box diagonal")
            ->capture_default_str(),
        command
            ->add_option("--scan-remesh-probability", r.remesh_probability,
                         "Chance a range scan is remeshed")
            ->capture_default_str(),
        command
            ->add_option("--scan-min-area", r.min_area_fraction,
                         "Range scans: viewpoints showing less of the area are redrawn")
            ->capture_default_str(),
        command
            ->add_option("--scan-min-incidence", r.min_incidence_cosine,
                         "Range scans: faces seen at a grazing angle (cosine below this) "
                         "give no return")
            ->capture_default_str(),
        command
            ->add_option("--scan-min-elevation", r.min_elevation_degrees,
                         "Range scans: least camera elevation above the horizontal, degrees")
            ->capture_default_str(),
        command
            ->add_option("--scan-max-elevation", r.max_elevation_degrees,
                         "Range scans: largest camera elevation above the horizontal, degrees")
            ->capture_default_str(),
        command
            ->add_option("--scan-min-distance", r.min_distance,
                         "Range scans: least camera distance, in bounding radii")
            ->capture_default_str(),
        command
            ->add_option("--scan-max-distance", r.max_distance,
                         "Range scans: largest camera distance, in bounding radii")
            ->capture_default_str()})
    partial_options.push_back(option);
  auto* from_folder = command->add_option(
      "--from-folder", options->from_folder,
      "Instead of generating: write OUTDIR/manifest.json for a folder of real meshes (OFF "
      "files, class = name without trailing digits, or a manifest.json); with --partials, "
      "--range-scans or --hold-out, also queries cut from its meshes with ground truth "
      "(file vertex ids of the source mesh) and true scale, written to OUTDIR/partial");
  from_folder->check(CLI::ExistingDirectory);
  auto* hold_out =
      command
          ->add_option("--hold-out", options->hold_out,
                       "With --from-folder: models per class kept out of the store (chosen by "
                       "the seed); --partials and --range-scans are then cut per class from "
                       "the stored models (instance queries) and as many from the held-out "
                       "ones (class queries)")
          ->check(CLI::NonNegativeNumber)
          ->needs(from_folder);
  command
      ->add_option("--classes-from", options->classes_from,
                   "With --from-folder: a file of \"NAME CLASS\" lines giving each mesh's class")
      ->check(CLI::ExistingFile)
      ->needs(from_folder);
  auto* symmetry =
      command
          ->add_option("--symmetry-from", options->symmetry_from,
                       "With --from-folder: a file of \"NAME A B\" lines, symmetric pairs of "
                       "landmark vertices (file vertex numbers; NAME a shape or a prefix "
                       "ending in '*'); those shapes get a mirror map (OUTDIR/mirror), so "
                       "that bench tells flipped maps from wrong ones")
          ->check(CLI::ExistingFile)
          ->needs(from_folder);
  for (CLI::Option* generation : {classes, poses, amplitude, features, vertices, source})
    from_folder->excludes(generation);
  command->add_flag("--json", options->json, "Print the manifest as JSON instead of a table");
  command->callback([options, from_folder, partials, range_scans, hold_out, symmetry] {
    options->folder_queries =
        from_folder->count() > 0 && (partials->count() > 0 || range_scans->count() > 0 ||
                                     hold_out->count() > 0 || symmetry->count() > 0);
    if (from_folder->count() > 0 && partials->count() == 0) options->synth.partials = 0;
    run_synth(*options);
  });
}
