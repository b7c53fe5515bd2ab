// `isopart info DB`, `isopart list DB`, `isopart check DB`, `isopart check --shards DIR`,
// `isopart remove DB NAME...`, `isopart recover SRC DST`: looking into, checking, pruning
// and rescuing a shape database. Tables by default, JSON with --json.
#include <fmt/core.h>

#include <map>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "parameter_sets.hpp"
#include "report_format.hpp"
#include "shard_checks.hpp"
#include "shard_manifest.hpp"
#include "store.hpp"
#include "store_recovery.hpp"

namespace {

struct StoreCommandOptions {
  std::string database;
  std::string shards;       // check: a sharded collection's folder instead of DB
  std::string destination;  // recover
  std::vector<std::string> names;
  std::string label;
  bool json = false;
};

isopart::Store open_existing(const std::string& path, bool read_only) {
  isopart::StoreOptions options;
  options.create_if_missing = false;
  options.read_only = read_only;
  return isopart::Store::open(path, options);
}

// For check: read-only, and read as far as it goes when damaged.
isopart::Store open_to_check(const std::string& path) {
  return isopart::Store::open(path,
                              {.create_if_missing = false, .read_only = true, .salvage = true});
}

std::string format_bytes(double bytes) {
  if (bytes < 1024) return fmt::format("{:.0f} B", bytes);
  if (bytes < 1024 * 1024) return fmt::format("{:.1f} KiB", bytes / 1024);
  if (bytes < 1024.0 * 1024 * 1024) return fmt::format("{:.1f} MiB", bytes / (1024 * 1024));
  return fmt::format("{:.2f} GiB", bytes / (1024.0 * 1024 * 1024));
}

nlohmann::json stats_json(const isopart::StoreStats& stats) {
  nlohmann::json labels = nlohmann::json::object(), sets = nlohmann::json::array();
  int unlabelled = 0;
  for (const auto& [label, shapes] : stats.labels) {
    if (label.empty())
      unlabelled = shapes;
    else
      labels[label] = shapes;
  }
  for (const auto& set : stats.parameter_sets)
    sets.push_back({{"geodesics", isopart::to_string(set.params.backend)},
                    {"base_vertices", set.params.base_vertices},
                    {"max_samples", set.params.max_samples},
                    {"radius_factor", set.params.dense_radius_factor},
                    {"sampling_margin", set.params.sampling_margin},
                    {"algorithm_version", set.algorithm_version},
                    {"shapes", set.shapes}});
  nlohmann::json out = {
      {"database", stats.path},
      {"schema_version", stats.schema_version},
      {"supported_schema_version", isopart::latest_schema_version()},
      {"journal_mode", stats.journal_mode},
      {"shapes", stats.shapes},
      {"labels", labels},
      {"unlabelled", unlabelled},
      {"vertices", stats.vertices},
      {"faces", stats.faces},
      {"samples", stats.samples},
      {"parameter_sets", sets},
      {"bytes",
       {{"file", stats.file_bytes},
        {"free", stats.free_bytes},
        {"geodesic_matrices", stats.geodesic_bytes},
        {"extremity_blocks", stats.extremity_bytes},
        {"sample_arrays", stats.sample_bytes},
        {"surface_points", stats.surface_bytes},
        {"per_shape", stats.shapes > 0 ? double(stats.file_bytes) / stats.shapes : 0.0}}}};
  if (stats.last_run) {
    const auto& r = *stats.last_run;
    out["last_run"] = {{"finished_at", r.finished_at}, {"indexed", r.indexed},
                       {"skipped", r.skipped},         {"failed", r.failed},
                       {"interrupted", r.interrupted}, {"seconds", r.seconds},
                       {"threads", r.threads}};
  }
  return out;
}

void print_stats(const isopart::StoreStats& stats) {
  const int shapes = stats.shapes;
  const auto mean = [shapes](double total) { return shapes > 0 ? total / shapes : 0.0; };
  int classes = 0, labelled = 0;
  for (const auto& [label, count] : stats.labels)
    if (!label.empty()) ++classes, labelled += count;
  fmt::print("database        {}\n", isopart_cli::printable(stats.path));
  fmt::print("schema version  {} (this isopart writes {}), journal {}\n", stats.schema_version,
             isopart::latest_schema_version(), stats.journal_mode);
  fmt::print("shapes          {} ({} labelled, {} classes)\n", shapes, labelled, classes);
  if (classes > 0) {
    std::string list;
    for (const auto& [label, count] : stats.labels)
      list +=
          fmt::format("{}{} {}", list.empty() ? "" : ", ", label.empty() ? "(none)" : label, count);
    fmt::print("labels          {}\n", isopart_cli::printable(list));
  }
  fmt::print("vertices        {} ({:.0f} per shape), faces {}\n", stats.vertices,
             mean(double(stats.vertices)), stats.faces);
  fmt::print("samples         {} ({:.1f} per shape)\n", stats.samples, mean(double(stats.samples)));
  for (const auto& set : stats.parameter_sets)
    fmt::print("parameters      {}: {} shapes\n",
               isopart::describe_parameters(set.params, set.algorithm_version), set.shapes);
  fmt::print(
      "size            {} on disk, {:.0f} bytes per shape in use ({:.0f} of BLOBs), {} free\n",
      format_bytes(stats.file_bytes), mean(double(stats.file_bytes - stats.free_bytes)),
      mean(double(stats.geodesic_bytes + stats.extremity_bytes + stats.sample_bytes +
                  stats.surface_bytes)),
      format_bytes(stats.free_bytes));
  fmt::print(
      "                geodesic matrices {}, extremity blocks {}, other sample data {}, surface "
      "points {}\n",
      format_bytes(stats.geodesic_bytes), format_bytes(stats.extremity_bytes),
      format_bytes(stats.sample_bytes), format_bytes(stats.surface_bytes));
  if (stats.last_run) {
    const auto& r = *stats.last_run;
    fmt::print("last index run  {}: indexed {}, skipped {}, failed {}{} in {:.1f} s (-j{})\n",
               r.finished_at, r.indexed, r.skipped, r.failed, r.interrupted ? ", interrupted" : "",
               r.seconds, r.threads);
  }
}

void run_info(const StoreCommandOptions& options) {
  isopart::Store store = open_existing(options.database, true);
  const isopart::StoreStats stats = store.stats();
  if (options.json)
    isopart_cli::print_json(stats_json(stats));
  else
    print_stats(stats);
}

void run_list(const StoreCommandOptions& options) {
  isopart::Store store = open_existing(options.database, true);
  std::vector<isopart::ShapeSummary> shapes = store.list();
  if (!options.label.empty())
    std::erase_if(shapes, [&](const auto& shape) { return shape.label != options.label; });
  if (options.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& s : shapes)
      out.push_back({{"name", s.name},
                     {"label", s.label},
                     {"vertices", s.vertex_count},
                     {"faces", s.face_count},
                     {"samples", s.sample_count},
                     {"area", s.area},
                     {"source", s.source_path},
                     {"indexed_at", s.indexed_at}});
    isopart_cli::print_json(out);
    return;
  }
  isopart_cli::Table table({"name", "label", "vertices", "faces", "samples", "source"});
  for (const auto& s : shapes)
    table.add({s.name, s.label, std::to_string(s.vertex_count), std::to_string(s.face_count),
               std::to_string(s.sample_count), s.source_path});
  table.print();
}

void run_remove(const StoreCommandOptions& options) {
  isopart::Store store = open_existing(options.database, false);
  std::vector<std::string> missing;
  try {
    missing = store.remove(options.names);
  } catch (const isopart::StoreError& e) {
    fmt::print(stderr,
               "isopart remove: {}; `isopart recover {} NEW.db` copies every readable shape into "
               "a new database\n",
               isopart_cli::printable(e.what()), isopart_cli::printable(options.database));
    throw ExitStatus{1};
  }
  const std::size_t removed = options.names.size() - missing.size();
  if (options.json) {
    isopart_cli::print_json(nlohmann::json{{"removed", removed}, {"not_found", missing}});
  } else {
    fmt::print("removed {} shape(s)\n", removed);
    for (const std::string& name : missing)
      fmt::print(stderr, "{}: no shape named '{}'\n", isopart_cli::printable(options.database),
                 isopart_cli::printable(name));
  }
  if (!missing.empty()) throw ExitStatus{1};
}

// Problems on stderr, one line each (notes on stdout), then "ok" or the way out.
void print_check(const std::string& checked, const std::vector<std::string>& problems,
                 const std::vector<std::string>& notes, const std::string& ok_line) {
  for (const std::string& note : notes) fmt::print("{}\n", isopart_cli::printable(note));
  for (const std::string& problem : problems)
    fmt::print(stderr, "{}\n", isopart_cli::printable(problem));
  if (problems.empty()) fmt::print("{}: {}\n", isopart_cli::printable(checked), ok_line);
}

void run_check(const StoreCommandOptions& options) {
  isopart::Store store = open_to_check(options.database);
  isopart::StoreCheckReport report = store.check_report();
  try {
    const std::string mixed =
        isopart::mixed_parameter_sets_problem(store.path(), store.parameter_sets());
    if (!mixed.empty()) report.problems.push_back(mixed);
  } catch (const isopart::StoreError&) {
    // The table cannot be read whole: its damage is reported already.
  }
  const int shapes = report.shapes_read;
  if (options.json) {
    isopart_cli::print_json(nlohmann::json{{"database", options.database},
                                           {"shapes", shapes},
                                           {"ok", report.problems.empty()},
                                           {"problems", report.problems},
                                           {"damaged_shapes", report.damaged_shapes},
                                           {"page_problems", report.page_problems}});
  } else {
    print_check(options.database, report.problems, {},
                fmt::format("ok ({} shapes, every record valid)", shapes));
    if (!report.damaged_shapes.empty() || report.page_problems > 0)
      fmt::print(stderr,
                 "{} damaged shape(s); `isopart recover {} NEW.db` copies every readable shape "
                 "into a new database; `isopart remove {} NAME...` removes shapes where SQLite "
                 "can\n",
                 report.damaged_shapes.size(), isopart_cli::printable(options.database),
                 isopart_cli::printable(options.database));
  }
  if (!report.problems.empty()) throw ExitStatus{1};
}

// `isopart check --shards DIR`: the folder against its manifest, then every shard's own
// check, its parameters against the manifest's, and every name's shard.
void run_check_shards(const StoreCommandOptions& options) {
  namespace fs = std::filesystem;
  const fs::path directory(options.shards);
  const isopart::ShardManifest manifest = isopart::read_shard_manifest(directory);
  std::vector<std::string> notes;
  if (!manifest.recorded_shard_count)
    notes.push_back(fmt::format(
        "{}: the shard count is not recorded (written by an older isopart): the {} shards it "
        "lists are taken as the count",
        (directory / isopart::shard_manifest_file).string(), manifest.shard_count()));
  std::vector<std::string> problems = isopart::collection_layout_problems(directory, manifest);
  std::map<std::string, std::vector<int>> shards_of_name;
  int shapes = 0;
  for (int s = 0; s < manifest.shard_count(); ++s) {
    const fs::path path = directory / manifest.shards[s];
    std::error_code error;
    if (!fs::is_regular_file(path, error)) continue;  // reported as missing
    try {
      isopart::Store store = open_to_check(path.string());
      isopart::StoreCheckReport report = store.check_report();
      problems.insert(problems.end(), report.problems.begin(), report.problems.end());
      shapes += report.shapes_read;
      for (const std::string& problem :
           isopart::shard_parameter_problems(directory, manifest, s, store))
        problems.push_back(problem);
      for (const isopart::ShapeListing& shape : store.readable_shapes().shapes)
        shards_of_name[shape.name].push_back(s);
    } catch (const std::exception& e) {
      problems.push_back(e.what());
    }
  }
  for (const auto& [name, shards] : shards_of_name) {
    if (shards.size() > 1) {
      std::string files;
      for (std::size_t k = 0; k < shards.size(); ++k)
        files += fmt::format("{}{}",
                             k == 0                   ? ""
                             : k + 1 == shards.size() ? " and "
                                                      : ", ",
                             manifest.shards[shards[k]]);
      problems.push_back(fmt::format("{}: shape '{}' is in {} shards: {}", directory.string(), name,
                                     shards.size(), files));
    } else if (isopart::misplaced_in(manifest, shards.front(), name) >= 0) {
      problems.push_back(
          isopart::misplaced_shape_problem(directory, manifest, shards.front(), name, 1));
    }
  }
  if (options.json)
    isopart_cli::print_json(
        nlohmann::json{{"shards_folder", options.shards},
                       {"shards", manifest.shard_count()},
                       {"shard_count_recorded", manifest.recorded_shard_count
                                                    ? nlohmann::json(*manifest.recorded_shard_count)
                                                    : nlohmann::json(nullptr)},
                       {"shapes", shapes},
                       {"ok", problems.empty()},
                       {"problems", problems},
                       {"notes", notes}});
  else
    print_check(options.shards, problems, notes,
                fmt::format("ok ({} shards, {} shapes, every record valid, each in its shard, "
                            "described with the collection's parameters)",
                            manifest.shard_count(), shapes));
  if (!problems.empty()) throw ExitStatus{1};
}

void run_recover(const StoreCommandOptions& options) {
  const isopart::RecoveryReport report =
      isopart::recover_store(options.database, options.destination);
  if (options.json) {
    nlohmann::json lost = nlohmann::json::array();
    for (const isopart::LostShape& shape : report.lost)
      lost.push_back(
          {{"name", shape.name}, {"source", shape.source_path}, {"reason", shape.reason}});
    isopart_cli::print_json(nlohmann::json{{"source", options.database},
                                           {"destination", options.destination},
                                           {"copied", report.shapes_copied},
                                           {"lost", lost},
                                           {"unreadable", report.unreadable}});
    return;
  }
  fmt::print("{}: {} shape(s) copied from {}; {} lost{}\n",
             isopart_cli::printable(options.destination), report.shapes_copied,
             isopart_cli::printable(options.database), report.lost.size(),
             report.unreadable.empty() ? "" : ", and the names of others (below)");
  for (const isopart::LostShape& shape : report.lost)
    fmt::print("lost {}{}\n", isopart_cli::printable(shape.reason),
               shape.source_path.empty()
                   ? std::string()
                   : fmt::format(" (indexed from {})", isopart_cli::printable(shape.source_path)));
  for (const std::string& line : report.unreadable)
    fmt::print("lost {}\n", isopart_cli::printable(line));
  if (!report.lost.empty() || !report.unreadable.empty())
    fmt::print("`isopart index {} FILE...` describes lost shapes again from their files\n",
               isopart_cli::printable(options.destination));
}

}  // namespace

void add_store_commands(CLI::App& app) {
  auto options = std::make_shared<StoreCommandOptions>();

  CLI::App* info = app.add_subcommand("info", "Counts, parameters, sizes and schema of a database");
  info->add_option("DB", options->database, "database file")->required();
  info->add_flag("--json", options->json, "print one JSON object");
  info->callback([options] { run_info(*options); });

  CLI::App* list = app.add_subcommand("list", "The stored shapes with labels and vertex counts");
  list->add_option("DB", options->database, "database file")->required();
  list->add_option("--label", options->label, "only shapes with this label");
  list->add_flag("--json", options->json,
                 "print an array of {name, label, vertices, faces, samples, area, source}");
  list->callback([options] { run_list(*options); });

  CLI::App* check = app.add_subcommand(
      "check",
      "SQLite's integrity check, then every stored record read and validated; with --shards, "
      "a sharded collection's shards, parameters and shape placement too");
  check->add_option("DB", options->database, "database file");
  check->add_option("--shards", options->shards, "check this sharded collection's folder instead");
  check->add_flag("--json", options->json,
                  "print {database, shapes, ok, problems, damaged_shapes, page_problems} (with "
                  "--shards: {shards_folder, shards, shard_count_recorded, shapes, ok, problems, "
                  "notes})");
  check->callback([options] {
    if (options->shards.empty() == options->database.empty())
      throw CLI::ValidationError("check", "give either DB or --shards DIR");
    if (options->shards.empty())
      run_check(*options);
    else
      run_check_shards(*options);
  });

  CLI::App* recover = app.add_subcommand(
      "recover",
      "Copy every readable, valid record of a damaged database into a new one, and say what was "
      "lost (SRC is only read)");
  recover->add_option("SRC", options->database, "damaged database file")->required();
  recover->add_option("DST", options->destination, "new database file (must not exist)")
      ->required();
  recover->add_flag("--json", options->json,
                    "print {source, destination, copied, lost, unreadable}");
  recover->callback([options] { run_recover(*options); });

  CLI::App* remove = app.add_subcommand("remove", "Remove shapes by name");
  remove->add_option("DB", options->database, "database file")->required();
  remove->add_option("NAME", options->names, "shape names")->required();
  remove->add_flag("--json", options->json, "print {removed, not_found}");
  remove->callback([options] { run_remove(*options); });
}
