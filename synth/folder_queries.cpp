// Classes, hold-out, groups of models sharing vertex ids, then the crops and scans of each class,
// then the files.
#include "folder_queries.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "geodesics.hpp"
#include "integer_map_file.hpp"
#include "landmark_mirror.hpp"
#include "mesh_io.hpp"
#include "plane_crop.hpp"

namespace isopart::synth {

namespace {

// A model of the folder, loaded.
struct Model {
  ManifestEntry entry;
  Mesh mesh;
  int file_points = 0;
  std::vector<std::uint64_t> file_edges;  // sorted, (lower id << 32) | higher id
  int vertex_ids = -1;                    // models of a class with the same number share vertex ids
  std::vector<int> mirror;                // file vertex -> mirroring file vertex; empty: unknown
};

// The edges of the file's faces as listed, in file vertex ids.
std::vector<std::uint64_t> file_edges(const PolygonSoup& soup) {
  std::vector<std::uint64_t> edges;
  for (int f = 0; f < soup.face_count(); ++f)
    for (int c = soup.face_offsets[f]; c < soup.face_offsets[f + 1]; ++c) {
      const int next = c + 1 < soup.face_offsets[f + 1] ? c + 1 : soup.face_offsets[f];
      const auto [low, high] = std::minmax(soup.corners[c], soup.corners[next]);
      edges.push_back((static_cast<std::uint64_t>(low) << 32) | static_cast<std::uint64_t>(high));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

// Two files number one template's vertices alike when they have as many points and most
// of their edges in common: the poses of a TOSCA or SCAPE class share at least 86 % of
// their edges (some faces are triangulated differently), files numbered independently
// (two SHREC'07 models, TOSCA's david and michael) share at most about a fifth.
bool share_vertex_ids(const Model& a, const Model& b) {
  if (a.file_points != b.file_points) return false;
  std::size_t common = 0;
  for (auto x = a.file_edges.begin(), y = b.file_edges.begin();
       x != a.file_edges.end() && y != b.file_edges.end();) {
    if (*x < *y) {
      ++x;
    } else if (*y < *x) {
      ++y;
    } else {
      ++common, ++x, ++y;
    }
  }
  return 2 * common >= std::min(a.file_edges.size(), b.file_edges.size());
}

// Numbers the groups of models sharing vertex ids, within each class: a model joins the
// first group whose first model it shares them with.
void group_vertex_ids(std::vector<Model>& models) {
  std::vector<std::size_t> first_of_group;
  for (std::size_t i = 0; i < models.size(); ++i) {
    for (std::size_t g = 0; g < first_of_group.size() && models[i].vertex_ids < 0; ++g) {
      const Model& first = models[first_of_group[g]];
      if (first.entry.label == models[i].entry.label && share_vertex_ids(first, models[i]))
        models[i].vertex_ids = static_cast<int>(g);
    }
    if (models[i].vertex_ids < 0) {
      models[i].vertex_ids = static_cast<int>(first_of_group.size());
      first_of_group.push_back(i);
    }
  }
  for (Model& m : models) m.file_edges = {};  // no longer needed
}

// The complete shapes of the folder with their classes, loaded in parallel.
std::vector<Model> load_models(const Collection& folder, const FolderQueryOptions& options,
                               const Progress& progress) {
  std::vector<Model> models;
  for (const ManifestEntry& e : folder.manifest.shapes) {
    if (e.kind != "complete") continue;
    Model model;
    model.entry = e;
    if (!options.classes.empty()) {
      const auto it = options.classes.find(e.name);
      if (it == options.classes.end())
        throw std::runtime_error(folder.path_of(e.file).string() + ": no class given for shape '" +
                                 e.name + "' in the classes file");
      model.entry.label = it->second;
    }
    models.push_back(std::move(model));
  }
  if (models.empty()) throw std::runtime_error(folder.root.string() + ": no meshes");
  std::vector<std::string> errors(models.size());
  tbb::parallel_for(std::size_t{0}, models.size(), [&](std::size_t i) {
    const std::string path = folder.path_of(models[i].entry.file).string();
    try {
      const PolygonSoup soup = read_polygon_soup_file(path);
      LoadedMesh loaded = mesh_from_soup(soup, path);
      if (loaded.mesh.vertex_count() < 200)
        throw std::runtime_error(fmt::format("{}: too small to cut ({} vertices, 200 needed)", path,
                                             loaded.mesh.vertex_count()));
      models[i].file_points = static_cast<int>(soup.points.size());
      models[i].file_edges = file_edges(soup);
      models[i].entry.vertex_count = loaded.report.file_vertices;
      models[i].mesh = std::move(loaded.mesh);
    } catch (const std::exception& error) {
      errors[i] = error.what();
    }
  });
  const auto bad = std::find_if(errors.begin(), errors.end(), [](auto& e) { return !e.empty(); });
  if (bad != errors.end()) {
    const auto count =
        std::count_if(errors.begin(), errors.end(), [](auto& e) { return !e.empty(); });
    throw std::runtime_error(
        count == 1 ? *bad : fmt::format("{} (and {} more unusable meshes)", *bad, count - 1));
  }
  group_vertex_ids(models);
  if (progress) progress(fmt::format("{} meshes loaded", models.size()));
  return models;
}

// One query to cut: from which model, which kind, its number within the class.
struct QueryJob {
  int model = 0;
  bool range_scan = false;
  int number = 0;
  std::string name;
  PartialScan scan;
};

// Per class (models by pose, then name, shuffled by the seed): the first `hold_out` are
// held out. The class's P crops (R scans) take their sources in turn from its stored
// models (instance queries) and, with a hold-out, P (R) more from its held-out models
// (class queries), which are numbered first.
std::vector<QueryJob> plan_queries(std::vector<Model>& models, const FolderQueryOptions& options) {
  std::map<std::string, std::vector<int>> classes;
  for (int i = 0; i < static_cast<int>(models.size()); ++i)
    classes[models[i].entry.label].push_back(i);
  std::vector<QueryJob> jobs;
  for (auto& [label, members] : classes) {
    std::stable_sort(members.begin(), members.end(), [&](int a, int b) {
      const ManifestEntry &x = models[a].entry, &y = models[b].entry;
      return std::tie(x.pose, x.name) < std::tie(y.pose, y.name);
    });
    const int count = static_cast<int>(members.size());
    if (options.hold_out > 0 && count <= options.hold_out)
      throw std::runtime_error(
          fmt::format("class '{}' has {} model{}: --hold-out {} would leave none of it stored",
                      label, count, count == 1 ? "" : "s", options.hold_out));
    DeterministicRandom random(derive_seed(options.seed, "hold_out/" + label));
    std::vector<int> order = members;
    for (int i = count - 1; i > 0; --i) std::swap(order[i], order[random.below(i + 1)]);
    const std::vector<int> held_out(order.begin(), order.begin() + options.hold_out);
    const std::vector<int> stored(order.begin() + options.hold_out, order.end());
    for (const int h : held_out) models[h].entry.kind = "held_out";
    for (const bool range_scan : {false, true}) {
      const int per_group = range_scan ? options.range_scans : options.partials;
      int number = 0;
      for (const std::vector<int>* sources : {&held_out, &stored}) {
        if (sources->empty()) continue;
        for (int q = 0; q < per_group; ++q, ++number)
          jobs.push_back({(*sources)[q % sources->size()],
                          range_scan,
                          number,
                          range_scan ? range_scan_name(label, number) : partial_name(label, number),
                          {}});
      }
    }
  }
  return jobs;
}

// Names of the stored models (or all, with `held_out_too`) sharing `model`'s vertex ids.
std::vector<std::string> sharing_vertex_ids(const std::vector<Model>& models, int model,
                                            bool held_out_too) {
  std::vector<std::string> names;
  for (const Model& m : models)
    if (m.entry.label == models[model].entry.label && m.vertex_ids == models[model].vertex_ids &&
        (held_out_too || m.entry.kind == "complete"))
      names.push_back(m.entry.name);
  return names;
}

// The landmark pairs given for a shape: by its name, else by the longest matching prefix.
const std::vector<std::pair<int, int>>* symmetry_of(const FolderQueryOptions& options,
                                                    const std::string& name) {
  if (const auto it = options.symmetry.find(name); it != options.symmetry.end()) return &it->second;
  const std::vector<std::pair<int, int>>* found = nullptr;
  std::size_t longest = 0;
  for (const auto& [pattern, pairs] : options.symmetry)
    if (pattern.size() > longest && pattern.back() == '*' &&
        name.compare(0, pattern.size() - 1, pattern, 0, pattern.size() - 1) == 0)
      found = &pairs, longest = pattern.size();
  return found;
}

// Each shape given landmark pairs gets its mirror map in file vertex ids, in parallel.
void compute_mirror_maps(std::vector<Model>& models, const Collection& folder,
                         const FolderQueryOptions& options) {
  std::vector<std::string> errors(models.size());
  tbb::parallel_for(std::size_t{0}, models.size(), [&](std::size_t i) {
    Model& model = models[i];
    const auto* file_pairs = symmetry_of(options, model.entry.name);
    if (!file_pairs) return;
    const std::vector<int> internal = internal_vertex_of_file_vertex(model.mesh);
    auto to_internal = [&](int f) {
      return f >= 0 && f < static_cast<int>(internal.size()) ? internal[f] : -1;
    };
    try {
      // A pair with a landmark the loaded mesh dropped (an unreferenced or merged file
      // vertex) is left out.
      std::vector<std::pair<int, int>> pairs;
      for (const auto& [a, b] : *file_pairs)
        if (to_internal(a) >= 0 && to_internal(b) >= 0)
          pairs.emplace_back(to_internal(a), to_internal(b));
      if (pairs.empty()) throw std::runtime_error("no landmark pair is a pair of its vertices");
      const auto solver = make_geodesic_solver(model.mesh, GeodesicBackend::heat);
      const std::vector<int> mirror = mirror_from_landmarks(model.mesh, *solver, pairs);
      model.mirror.assign(internal.size(), -1);
      for (int f = 0; f < static_cast<int>(internal.size()); ++f)
        if (internal[f] >= 0) model.mirror[f] = model.mesh.file_vertex_id(mirror[internal[f]]);
    } catch (const std::exception& error) {
      errors[i] = fmt::format("{}: no mirror map: {}", folder.path_of(model.entry.file).string(),
                              error.what());
    }
  });
  for (const std::string& error : errors)
    if (!error.empty()) throw std::runtime_error(error);
}

void cut_queries(std::vector<QueryJob>& jobs, const std::vector<Model>& models,
                 const Collection& folder, const FolderQueryOptions& options) {
  std::vector<std::string> errors(jobs.size());
  tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t i) {
    QueryJob& job = jobs[i];
    const Model& model = models[job.model];
    DeterministicRandom random(derive_seed(
        options.seed, model.entry.label + (job.range_scan ? "/range_scan" : "/crop"), job.number));
    try {
      job.scan = job.range_scan ? make_range_scan(model.mesh, random, options.range_scan).scan
                                : make_plane_crop(model.mesh, random, options.partial);
      for (int& v : job.scan.ground_truth) v = model.mesh.file_vertex_id(v);
    } catch (const std::exception& error) {
      errors[i] = fmt::format("{}: cannot cut {} from it: {}",
                              folder.path_of(model.entry.file).string(), job.name, error.what());
    }
  });
  for (const std::string& error : errors)
    if (!error.empty()) throw std::runtime_error(error);
}

ManifestEntry query_entry(const QueryJob& job, const std::vector<Model>& models) {
  const Model& source = models[job.model];
  ManifestEntry entry;
  entry.name = job.name;
  entry.file = "partial/" + job.name + ".off";
  entry.ground_truth = "partial/" + job.name + ".gt.txt";
  entry.label = source.entry.label;
  entry.kind = "partial";
  entry.scale = job.scan.scale;
  entry.vertex_count = job.scan.mesh.vertex_count();
  entry.source = source.entry.name;
  entry.source_pose = source.entry.pose;
  entry.source_stored = source.entry.kind == "complete";
  entry.area_fraction = job.scan.area_fraction;
  entry.remeshed = job.scan.remeshed;
  entry.holes = job.scan.holes;
  entry.cut = job.scan.cut;
  entry.scan = job.range_scan ? "range_scan" : "plane_cut";
  entry.truth_targets = sharing_vertex_ids(models, job.model, false);
  return entry;
}

nlohmann::json parameters_json(const Collection& folder, const FolderQueryOptions& options) {
  const PartialOptions& p = options.partial;
  const RangeScanOptions& r = options.range_scan;
  return {{"folder", folder.root.string()},
          {"partials", options.partials},
          {"range_scans", options.range_scans},
          {"hold_out", options.hold_out},
          {"classes_given", !options.classes.empty()},
          {"symmetry_given", !options.symmetry.empty()},
          {"area_fraction", {p.min_fraction, p.max_fraction}},
          {"hole_probability", p.hole_probability},
          {"remesh_probability", p.remesh_probability},
          {"scale", {p.min_scale, p.max_scale}},
          {"range_scan",
           {{"distance", {r.min_distance, r.max_distance}},
            {"elevation_degrees", {r.min_elevation_degrees, r.max_elevation_degrees}},
            {"min_area_fraction", r.min_area_fraction},
            {"min_incidence_cosine", r.min_incidence_cosine},
            {"depth_noise", r.depth_noise},
            {"remesh_probability", r.remesh_probability},
            {"scale", {r.min_scale, r.max_scale}}}}};
}

// Writes the queries, then the manifest; on failure removes what it wrote.
void write_queries(const std::vector<QueryJob>& jobs, const std::vector<Model>& models,
                   const Manifest& manifest, const std::filesystem::path& outdir) {
  std::vector<std::filesystem::path> written;
  try {
    std::filesystem::create_directories(outdir / "partial");
    for (const Model& model : models) {
      if (model.mirror.empty()) continue;
      std::filesystem::create_directories(outdir / "mirror");
      written.push_back(outdir / "mirror" / (model.entry.name + ".mirror.txt"));
      write_integer_lines(model.mirror, written.back().string());
    }
    for (const QueryJob& job : jobs) {
      const std::filesystem::path mesh = outdir / "partial" / (job.name + ".off");
      const std::filesystem::path truth = outdir / "partial" / (job.name + ".gt.txt");
      written.push_back(mesh);
      write_off(job.scan.mesh, mesh.string());
      written.push_back(truth);
      write_integer_lines(job.scan.ground_truth, truth.string());
    }
    written.push_back(outdir / "manifest.json");
    write_manifest(manifest, outdir);
  } catch (...) {
    std::error_code ignored;
    for (const auto& file : written) std::filesystem::remove(file, ignored);
    throw;
  }
}

// Calls `parse(name, rest_of_line, number)` for each line of `file` that names something,
// '#' comments and blank lines skipped; throws when the file cannot be read ("cannot read
// the WHAT file").
template <typename Parse>
void for_each_named_line(const std::filesystem::path& file, const std::string& what, Parse parse) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read the " + what + " file");
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::string name;
    if (fields >> name) parse(name, fields, number);
  }
}

}  // namespace

std::map<std::string, std::string> read_classes_file(const std::filesystem::path& file) {
  std::map<std::string, std::string> classes;
  for_each_named_line(
      file, "classes", [&](const std::string& name, std::istream& fields, int number) {
        std::string label, extra;
        if (!(fields >> label) || (fields >> extra))
          throw std::runtime_error(
              fmt::format("{}:{}: expected \"NAME CLASS\", two words", file.string(), number));
        if (!classes.emplace(name, label).second)
          throw std::runtime_error(
              fmt::format("{}:{}: shape '{}' is given a class twice", file.string(), number, name));
      });
  if (classes.empty()) throw std::runtime_error(file.string() + ": no \"NAME CLASS\" lines");
  return classes;
}

std::map<std::string, std::vector<std::pair<int, int>>> read_symmetry_file(
    const std::filesystem::path& file) {
  std::map<std::string, std::vector<std::pair<int, int>>> symmetry;
  for_each_named_line(
      file, "symmetry", [&](const std::string& name, std::istream& fields, int number) {
        std::string extra;
        long long a = -1, b = -1;
        if (!(fields >> a >> b) || (fields >> extra) || a < 0 || b < 0 || a > INT32_MAX ||
            b > INT32_MAX)
          throw std::runtime_error(fmt::format(
              "{}:{}: expected \"NAME A B\", A and B file vertex numbers", file.string(), number));
        symmetry[name].emplace_back(static_cast<int>(a), static_cast<int>(b));
      });
  if (symmetry.empty()) throw std::runtime_error(file.string() + ": no \"NAME A B\" lines");
  return symmetry;
}

Manifest generate_folder_queries(const Collection& folder, const FolderQueryOptions& options,
                                 const std::filesystem::path& outdir, const Progress& progress) {
  if (options.partials < 0 || options.range_scans < 0 || options.hold_out < 0)
    throw std::invalid_argument("partials, range scans and the hold-out must be >= 0");
  std::vector<Model> models = load_models(folder, options, progress);
  compute_mirror_maps(models, folder, options);
  std::vector<QueryJob> jobs = plan_queries(models, options);
  cut_queries(jobs, models, folder, options);
  if (progress) progress(fmt::format("{} queries cut", jobs.size()));

  Manifest manifest;
  manifest.generator = "isopart synth --from-folder";
  manifest.seed = options.seed;
  manifest.parameters = parameters_json(folder, options);
  for (int i = 0; i < static_cast<int>(models.size()); ++i) {
    ManifestEntry entry = models[i].entry;
    entry.truth_targets = sharing_vertex_ids(models, i, true);
    manifest.shapes.push_back(std::move(entry));
  }
  manifest = rebased(manifest, folder.root, outdir);  // the completes stay in the folder
  for (std::size_t i = 0; i < models.size(); ++i)
    if (!models[i].mirror.empty())
      manifest.shapes[i].mirror = "mirror/" + models[i].entry.name + ".mirror.txt";
  for (const QueryJob& job : jobs) manifest.shapes.push_back(query_entry(job, models));
  write_queries(jobs, models, manifest, outdir);
  return manifest;
}

}  // namespace isopart::synth
