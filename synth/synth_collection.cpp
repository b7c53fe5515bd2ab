// Per class: mesh, mirror map, poses, partials; then the manifest.
#include "synth_collection.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <mutex>
#include <stdexcept>

#include "creature_catalog.hpp"
#include "integer_map_file.hpp"
#include "mesh_io.hpp"

namespace isopart::synth {

namespace {

struct ClassOutput {
  std::vector<ManifestEntry> entries;
  nlohmann::json summary;
};

// Writes the mesh and ground truth of a partial; returns its manifest entry.
ManifestEntry write_partial(const PartialScan& scan, const std::string& name,
                            const std::string& scan_kind, const ClassModel& model,
                            const SynthOptions& options, int pose,
                            const std::filesystem::path& outdir) {
  ManifestEntry entry;
  entry.name = name;
  entry.file = "partial/" + entry.name + ".off";
  entry.ground_truth = "partial/" + entry.name + ".gt.txt";
  entry.label = model.creature.name;
  entry.family = model.creature.family;
  entry.kind = "partial";
  entry.scale = scan.scale;
  entry.vertex_count = scan.mesh.vertex_count();
  entry.source = complete_name(model.creature.name, pose);
  entry.source_pose = pose;
  entry.source_stored = pose < options.poses;
  entry.area_fraction = scan.area_fraction;
  entry.remeshed = scan.remeshed;
  entry.holes = scan.holes;
  entry.cut = scan.cut;
  entry.scan = scan_kind;
  write_off(scan.mesh, (outdir / entry.file).string());
  write_integer_lines(scan.ground_truth, (outdir / entry.ground_truth).string());
  return entry;
}

ClassOutput generate_class(const SynthOptions& options, const std::string& class_name,
                           const std::filesystem::path& outdir, const Progress& progress) {
  const ClassModel model = build_class_model(
      creature_class(class_name, options.front_back_features), meshing_params(options));
  if (progress)
    progress(fmt::format("{}: meshed, {} vertices", class_name, model.rest.vertex_count()));
  ClassOutput output;
  const std::string mirror_file = "mirror/" + class_name + ".mirror.txt";
  write_integer_lines(model.mirror, (outdir / mirror_file).string());
  int midplane = 0;
  for (int v = 0; v < model.rest.vertex_count(); ++v) midplane += model.mirror[v] == v;
  output.summary = {{"family", model.creature.family},
                    {"vertex_count", model.rest.vertex_count()},
                    {"face_count", model.rest.face_count()},
                    {"midplane_vertices", midplane},
                    {"mirror", mirror_file},
                    {"extremities", model.creature.extremities.size()}};

  for (int k = 0; k < options.poses; ++k) {
    const PosedShape posed = class_pose(model, options.seed, k, options.pose_amplitude);
    ManifestEntry entry;
    entry.name = complete_name(class_name, k);
    entry.file = "complete/" + entry.name + ".off";
    entry.label = class_name;
    entry.family = model.creature.family;
    entry.kind = "complete";
    entry.vertex_count = posed.mesh.vertex_count();
    entry.pose = k;
    entry.mirror = mirror_file;
    write_off(posed.mesh, (outdir / entry.file).string());
    output.entries.push_back(std::move(entry));
  }
  if (progress && options.poses > 0)
    progress(fmt::format("{}: {} poses written", class_name, options.poses));

  // Scans of one kind: each from its source pose, with its own random stream.
  const auto write_scans = [&](int count, const std::string& kind, const std::string& stream,
                               const char* what, auto source_pose_of, auto name_of,
                               auto make_scan) {
    for (int q = 0; q < count; ++q) {
      const int pose = source_pose_of(options, q);
      const PosedShape posed = class_pose(model, options.seed, pose, options.pose_amplitude);
      DeterministicRandom random(derive_seed(options.seed, class_name + "/" + stream, q));
      output.entries.push_back(write_partial(make_scan(posed, random), name_of(class_name, q), kind,
                                             model, options, pose, outdir));
    }
    if (progress && count > 0) progress(fmt::format("{}: {} {} written", class_name, count, what));
  };
  write_scans(options.partials, "plane_cut", "partial", "partial scans", source_pose_of_partial,
              partial_name, [&](const PosedShape& posed, DeterministicRandom& random) {
                return make_partial_scan(model, posed, random, options.partial);
              });
  write_scans(options.range_scans, "range_scan", "range_scan", "range scans",
              source_pose_of_range_scan, range_scan_name,
              [&](const PosedShape& posed, DeterministicRandom& random) {
                return make_range_scan(posed.mesh, random, options.range_scan).scan;
              });
  return output;
}

nlohmann::json parameters_json(const SynthOptions& options,
                               const std::vector<std::string>& classes) {
  const PartialOptions& p = options.partial;
  nlohmann::json json = {
      {"classes", classes},
      {"poses", options.poses},
      {"partials", options.partials},
      {"vertices", options.vertices},
      {"partial_source", options.partials_from_unstored_poses ? "unstored" : "stored"},
      {"area_fraction", {p.min_fraction, p.max_fraction}},
      {"hole_probability", p.hole_probability},
      {"remesh_probability", p.remesh_probability},
      {"scale", {p.min_scale, p.max_scale}}};
  if (options.range_scans > 0) {
    const RangeScanOptions& r = options.range_scan;
    json["range_scans"] = options.range_scans;
    json["range_scan"] = {{"distance", {r.min_distance, r.max_distance}},
                          {"elevation_degrees", {r.min_elevation_degrees, r.max_elevation_degrees}},
                          {"min_area_fraction", r.min_area_fraction},
                          {"min_incidence_cosine", r.min_incidence_cosine},
                          {"depth_noise", r.depth_noise},
                          {"remesh_probability", r.remesh_probability},
                          {"scale", {r.min_scale, r.max_scale}}};
  }
  if (options.pose_amplitude != 1) json["pose_amplitude"] = options.pose_amplitude;
  if (options.front_back_features != 0) json["front_back_features"] = options.front_back_features;
  return json;
}

void check(const SynthOptions& options) {
  const PartialOptions& p = options.partial;
  const RangeScanOptions& r = options.range_scan;
  if (options.poses < 0 || options.partials < 0 || options.range_scans < 0)
    throw std::invalid_argument("poses, partials and range scans must be >= 0");
  if (options.partials + options.range_scans > 0 && options.poses == 0 &&
      !options.partials_from_unstored_poses)
    throw std::invalid_argument("partials cut from stored poses need --poses >= 1");
  if (!(1 < r.min_distance && r.min_distance <= r.max_distance))
    throw std::invalid_argument(
        "range-scan distances (bounding radii) must satisfy 1 < min <= max: the camera is "
        "outside the shape");
  if (!(-90 <= r.min_elevation_degrees && r.min_elevation_degrees <= r.max_elevation_degrees &&
        r.max_elevation_degrees <= 90))
    throw std::invalid_argument("range-scan elevations must satisfy -90 <= min <= max <= 90");
  if (!(0 < r.min_area_fraction && r.min_area_fraction < 0.5))
    throw std::invalid_argument("the least range-scan area fraction must be in (0, 0.5)");
  if (!(0 <= r.depth_noise && 0 <= r.min_incidence_cosine && r.min_incidence_cosine < 1))
    throw std::invalid_argument("depth noise must be >= 0, incidence cosine in [0, 1)");
  if (!(0 < r.min_scale && r.min_scale <= r.max_scale))
    throw std::invalid_argument("range-scan scales must satisfy 0 < min <= max");
  if (!(0 < options.pose_amplitude)) throw std::invalid_argument("pose amplitude must be > 0");
  if (!(0 <= options.front_back_features))
    throw std::invalid_argument("front-back features must be >= 0");
  if (options.vertices < 500) throw std::invalid_argument("vertices must be >= 500");
  if (!(0 < p.min_fraction && p.min_fraction <= p.max_fraction && p.max_fraction < 1))
    throw std::invalid_argument("area fractions must satisfy 0 < min <= max < 1");
  if (!(0 < p.min_scale && p.min_scale <= p.max_scale))
    throw std::invalid_argument("scales must satisfy 0 < min <= max");
}

}  // namespace

SymmetricMeshingParams meshing_params(const SynthOptions& options) {
  SymmetricMeshingParams params;
  params.target_vertices = options.vertices;
  return params;
}

int source_pose_of_partial(const SynthOptions& options, int partial) {
  return options.partials_from_unstored_poses ? options.poses + partial : partial % options.poses;
}

int source_pose_of_range_scan(const SynthOptions& options, int scan) {
  return options.partials_from_unstored_poses ? options.poses + options.partials + scan
                                              : scan % options.poses;
}

std::string complete_name(const std::string& class_name, int pose) {
  return class_name + std::to_string(pose);
}

std::string partial_name(const std::string& class_name, int partial) {
  return class_name + "_part" + std::to_string(partial);
}

std::string range_scan_name(const std::string& class_name, int scan) {
  return class_name + "_scan" + std::to_string(scan);
}

Manifest generate_collection(const SynthOptions& options, const std::filesystem::path& outdir,
                             const Progress& progress) {
  check(options);
  const std::vector<std::string> classes =
      options.classes.empty() ? creature_class_names() : options.classes;
  for (std::size_t c = 0; c < classes.size(); ++c) {
    creature_class(classes[c]);  // throws for an unknown name
    if (std::find(classes.begin(), classes.begin() + c, classes[c]) != classes.begin() + c)
      throw std::invalid_argument("class '" + classes[c] + "' listed twice");
  }
  for (const char* folder : {"complete", "partial", "mirror"})
    std::filesystem::create_directories(outdir / folder);

  std::mutex progress_mutex;
  const Progress serialized = [&](const std::string& message) {
    if (!progress) return;
    const std::lock_guard lock(progress_mutex);
    progress(message);
  };
  std::vector<ClassOutput> outputs(classes.size());
  tbb::parallel_for(std::size_t{0}, classes.size(), [&](std::size_t c) {
    outputs[c] = generate_class(options, classes[c], outdir, serialized);
  });

  Manifest manifest;
  manifest.generator = "isopart synth";
  manifest.seed = options.seed;
  manifest.parameters = parameters_json(options, classes);
  for (std::size_t c = 0; c < classes.size(); ++c) {
    manifest.parameters["class_meshes"][classes[c]] = outputs[c].summary;
    for (auto& entry : outputs[c].entries) manifest.shapes.push_back(std::move(entry));
  }
  write_manifest(manifest, outdir);
  return manifest;
}

}  // namespace isopart::synth
