// The `isopart` Python module: load_mesh, describe, match, and Store (index, query, list).
// Names, labels and paths come back as str in the escaped form of engine/text_escape.hpp
// (bytes that are not UTF-8 as \xHH, a backslash as \\), as the CLI prints them.
// Meshes are paths, (V, F) arrays or isopart.Mesh; correspondences come back as (k, 2)
// int32 arrays of file vertex ids (row numbers of V for arrays). Errors keep the engine's
// one-line messages; the GIL is released while meshes load and shapes are described,
// matched, indexed or queried.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "distortion.hpp"
#include "hit_order.hpp"
#include "index_run.hpp"
#include "input_changes.hpp"
#include "match.hpp"
#include "mesh_argument.hpp"
#include "pair_matching.hpp"
#include "query_run.hpp"
#include "scan_preparation.hpp"
#include "store.hpp"
#include "text_escape.hpp"
#include "worker_threads.hpp"

namespace py = pybind11;
using namespace isopart;
using isopart_python::mesh_argument;
using isopart_python::NamedMesh;

namespace {

// Arguments checked as the CLI checks its options, before any work: ValueError naming them.
void require_at_least(const char* name, long long value, long long least) {
  if (value < least)
    throw py::value_error(std::string(name) + " must be at least " + std::to_string(least) +
                          ", not " + std::to_string(value));
}

// None: every core; otherwise at least 1, clamped to max_worker_threads().
int thread_count(const std::optional<int>& threads) {
  if (!threads) return worker_count(static_cast<int>(std::thread::hardware_concurrency()));
  require_at_least("threads", *threads, 1);
  return worker_count(*threads);
}

py::array_t<int> pairs_array(const FileVertexCorrespondence& pairs) {
  py::array_t<int> out({static_cast<py::ssize_t>(pairs.size()), py::ssize_t{2}});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    o(i, 0) = pairs[i].first;
    o(i, 1) = pairs[i].second;
  }
  return out;
}

py::array_t<int> int_array(const std::vector<int>& values) {
  return py::array_t<int>(static_cast<py::ssize_t>(values.size()), values.data());
}

py::array_t<double> points_array(const std::vector<Eigen::Vector3d>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 3; ++c) o(i, c) = points[i][c];
  return out;
}

py::array_t<int> triangles_array(const std::vector<std::array<int, 3>>& triangles) {
  py::array_t<int> out({static_cast<py::ssize_t>(triangles.size()), py::ssize_t{3}});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (int c = 0; c < 3; ++c) o(i, c) = triangles[i][c];
  return out;
}

std::vector<int> file_ids(const Mesh& mesh) {
  std::vector<int> ids(static_cast<std::size_t>(mesh.vertex_count()));
  for (int v = 0; v < mesh.vertex_count(); ++v) ids[v] = mesh.file_vertex_id(v);
  return ids;
}

py::dict match(const py::handle& source_argument, const py::handle& target_argument, bool paper,
               bool verify, const std::optional<int>& candidates) {
  if (candidates && (*candidates < 1 || *candidates > max_candidates))
    throw py::value_error("candidates must be within 1.." + std::to_string(max_candidates) +
                          ", not " + std::to_string(*candidates));
  const NamedMesh source = mesh_argument(source_argument);
  const NamedMesh target = mesh_argument(target_argument);
  PairMatchOptions options;  // described as `isopart match` describes a pair
  options.match.paper = paper;
  options.match.verify = verify;
  options.match.candidates = candidates.value_or(0);  // 0: the default K
  PairMatch pair;
  {
    py::gil_scoped_release release;
    pair = match_meshes(source.loaded.mesh, source.name, target.loaded.mesh, target.name, options);
  }
  const MatchResult& result = pair.result;
  const SampleCorrespondence sparse = sample_pairs(result.sparse());
  const int m = pair.params.source_samples;
  const int extent = reached_target_samples(sparse, pair.params.target_extremities);
  py::dict out;
  out["kappa"] = result.kappa();
  out["d_iso"] = scale_invariant_distortion(
      pair.source_shape.samples.geodesics.topLeftCorner(m, m),
      pair.target_shape.samples.geodesics.topLeftCorner(extent, extent), sparse);
  out["dhat_iso"] = result.dense().dhat_iso;
  out["verification_score"] = result.score();
  out["orientation"] = result.best().orientation;
  out["mirror_composed"] = result.best().mirror_composed;
  out["sparse"] = pairs_array(to_file_vertices(sparse, pair.source_shape, pair.target_shape));
  out["dense"] =
      pairs_array(to_file_vertices(result.dense().pairs, pair.source_shape, pair.target_shape));
  out["candidates"] = result.candidates.size();
  out["chosen"] = result.chosen;
  out["vertex_map"] = int_array(file_vertex_map(
      pair.vertex_image, source.loaded.mesh, vertex_map_length(source.loaded), target.loaded.mesh));
  return out;
}

py::dict summary_dict(const ShapeSummary& s) {
  py::dict d;
  d["name"] = escaped_text(s.name);
  d["label"] = escaped_text(s.label);
  d["source_path"] = escaped_text(s.source_path);
  d["indexed_at"] = s.indexed_at;
  d["vertices"] = s.vertex_count;
  d["faces"] = s.face_count;
  d["samples"] = s.sample_count;
  d["area"] = s.area;
  return d;
}

// The keys of a query hit (the Store.query docstring lists them): the same for every hit;
// those of stage 2 are None, and the maps (0, 2) arrays, for a hit stage 2 did not match.
py::dict hit_dict(const QueryHit& hit, const QueryResult& result, int rank) {
  py::dict d;
  d["rank"] = rank;
  d["name"] = escaped_text(hit.name);
  d["label"] = escaped_text(hit.label);
  d["d_iso"] = hit.search_distortion;
  d["kappa"] = hit.kappa;
  d["matched"] = hit.matched;
  d["order_score"] = order_score(hit.ordering);
  py::dict order;
  order["tier"] = to_string(hit.ordering.tier);
  for (const auto& [part, value] : order_parts(hit.ordering)) order[part.c_str()] = value;
  d["order"] = order;
  const py::none none;
  d["confidence"] = hit.confidence ? py::object(py::float_(*hit.confidence)) : py::object(none);
  d["dhat_iso"] = none;
  d["stage2_score"] = none;
  d["verification_score"] = none;
  d["orientation"] = none;
  d["mirror_composed"] = none;
  d["sparse"] = pairs_array({});
  d["dense"] = pairs_array({});
  if (hit.matched) {
    const ShapeDescriptor& stored = hit.shape.descriptor;
    d["dhat_iso"] = hit.match.dense().dhat_iso;
    d["stage2_score"] = hit.stage2_score;
    d["verification_score"] = hit.match.score();
    d["orientation"] = hit.match.best().orientation;
    d["mirror_composed"] = hit.match.best().mirror_composed;
    d["sparse"] =
        pairs_array(to_file_vertices(sample_pairs(hit.match.sparse()), result.scan_shape, stored));
    d["dense"] = pairs_array(to_file_vertices(hit.match.dense().pairs, result.scan_shape, stored));
  }
  return d;
}

py::dict stats_dict(const StoreStats& stats) {
  py::dict labels;
  for (const auto& [label, shapes] : stats.labels) labels[escaped_text(label).c_str()] = shapes;
  py::dict d;
  d["path"] = escaped_text(stats.path);
  d["schema_version"] = stats.schema_version;
  d["shapes"] = stats.shapes;
  d["labels"] = labels;
  d["vertices"] = stats.vertices;
  d["faces"] = stats.faces;
  d["samples"] = stats.samples;
  d["file_bytes"] = stats.file_bytes;
  d["free_bytes"] = stats.free_bytes;
  return d;
}

// A path or an iterable of paths (str or os.PathLike), as the file system has their bytes.
std::vector<std::string> path_list(const py::handle& paths) {
  if (isopart_python::is_path(paths)) return {isopart_python::path_bytes(paths)};
  if (!py::isinstance<py::iterable>(paths))
    throw py::value_error("paths must be a path or a list of paths (str or os.PathLike)");
  std::vector<std::string> out;
  for (const py::handle& path : paths) {
    if (!isopart_python::is_path(path))
      throw py::value_error("paths must be str or os.PathLike, not " +
                            std::string(py::str(path.get_type().attr("__name__"))));
    out.push_back(isopart_python::path_bytes(path));
  }
  return out;
}

// A name or an iterable of names (str).
std::vector<std::string> name_list(const py::handle& names) {
  if (py::isinstance<py::str>(names)) return {names.cast<std::string>()};
  if (!py::isinstance<py::iterable>(names))
    throw py::value_error("names must be a str or a list of str");
  std::vector<std::string> out;
  for (const py::handle& name : names) {
    if (!py::isinstance<py::str>(name)) throw py::value_error("names must be str");
    out.push_back(name.cast<std::string>());
  }
  return out;
}

class PyStore {
 public:
  PyStore(const py::handle& path, bool read_only) : read_only_(read_only) {
    if (!isopart_python::is_path(path))
      throw py::value_error("path must be a str or os.PathLike, not " +
                            std::string(py::str(path.get_type().attr("__name__"))));
    const std::string bytes = isopart_python::path_bytes(path);
    py::gil_scoped_release release;
    store_.emplace(Store::open(bytes, {.create_if_missing = !read_only, .read_only = read_only}));
  }

  py::dict index(const py::handle& path_arguments, const std::optional<std::string>& label,
                 const std::optional<int>& threads, bool force) {
    const std::vector<std::string> paths = path_list(path_arguments);
    IndexOptions options;
    options.threads = thread_count(threads);
    options.force = force;
    if (read_only_)
      throw StoreError(store().path() + ": opened read-only (Store(path) to index into it)");
    IndexSummary summary;
    {
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      summary = index_paths(store(), paths, label, options);
    }
    py::dict d;
    d["total"] = summary.total;
    d["indexed"] = summary.indexed;
    d["skipped"] = summary.skipped;
    d["failed"] = summary.failed;
    py::list errors;
    for (const FileOutcome& file : summary.files)
      if (file.status == FileStatus::failed) errors.append(escaped_text(file.error));
    d["errors"] = errors;
    d["seconds"] = summary.seconds;
    return d;
  }

  py::list query(const py::handle& scan, int top, int survivors,
                 const std::optional<std::string>& label, const std::optional<int>& threads) {
    require_at_least("top", top, 1);
    require_at_least("survivors", survivors, 0);
    QueryParams params;
    params.top = top;
    params.survivors = survivors;
    params.label = label;
    params.threads = thread_count(threads);
    Store& shapes = store();
    QueryResult result;
    if (isopart_python::is_path(scan)) {
      const std::string path = isopart_python::path_bytes(scan);
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      result = run_query(shapes, path, params);
    } else {
      // Arrays (cleaned here, so that errors name them) keep their rows as vertex ids.
      NamedMesh mesh = mesh_argument(scan);
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      require_stored_shapes(shapes);
      PreparedScan prepared = prepare_scan(std::move(mesh.loaded), mesh.name,
                                           indexing_params(shapes), params.match.source_samples);
      result = run_query(shapes, std::move(prepared), params);
    }
    py::list hits;
    for (std::size_t r = 0; r < result.hits.size(); ++r)
      hits.append(hit_dict(result.hits[r], result, static_cast<int>(r) + 1));
    return hits;
  }

  py::list list() {
    std::vector<ShapeSummary> shapes;
    {
      Store& open = store();
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      shapes = open.list();
    }
    py::list out;
    for (const ShapeSummary& s : shapes) out.append(summary_dict(s));
    return out;
  }

  std::vector<std::string> remove(const py::handle& name_arguments) {
    const std::vector<std::string> names = name_list(name_arguments);
    if (read_only_)
      throw StoreError(store().path() + ": opened read-only (Store(path) to remove from it)");
    Store& open = store();
    py::gil_scoped_release release;
    const std::lock_guard lock(mutex_);
    std::vector<std::string> missing = open.remove(names);
    for (std::string& name : missing) name = escaped_text(name);
    return missing;
  }

  py::dict info() {
    StoreStats stats;
    {
      Store& open = store();
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      stats = open.stats();
    }
    return stats_dict(stats);
  }

  std::vector<std::string> check() {
    Store& open = store();
    std::vector<std::string> problems;
    {
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      problems = open.check();
    }
    for (std::string& problem : problems) problem = escaped_text(problem);
    return problems;
  }

  void close() {
    const std::lock_guard lock(mutex_);
    if (store_) path_ = store_->path();
    store_.reset();
  }

  std::string path() const { return escaped_text(store_ ? store_->path() : path_); }
  bool closed() const { return !store_; }
  bool read_only() const { return read_only_; }

 private:
  Store& store() {
    if (!store_) throw py::value_error(escaped_text(path_) + ": the store is closed");
    return *store_;
  }

  std::optional<Store> store_;
  std::string path_;  // kept when closed, for messages
  bool read_only_ = false;
  // The GIL is released while the store works: one Python thread at a time uses it.
  std::mutex mutex_;
};

}  // namespace

PYBIND11_MODULE(isopart, m) {
  m.doc() = "isopart: part retrieval of 3D shapes by scale-invariant isometric distortion";
  m.attr("__version__") = ISOPART_VERSION;
  py::register_exception<MeshError>(m, "MeshError", PyExc_ValueError);
  py::register_exception<StoreError>(m, "StoreError", PyExc_RuntimeError);

  py::class_<LoadedMesh>(m, "Mesh",
                         "A cleaned triangle mesh (isopart.load_mesh). Its arrays are new copies "
                         "at each access: changing one changes neither the mesh nor the next copy.")
      .def_property_readonly(
          "vertices", [](const LoadedMesh& l) { return points_array(l.mesh.positions); },
          "(V, 3) float64 array of vertex positions (a copy)")
      .def_property_readonly(
          "faces", [](const LoadedMesh& l) { return triangles_array(l.mesh.triangles); },
          "(F, 3) int32 array of triangles, rows of `vertices` (a copy)")
      .def_property_readonly(
          "file_vertex_ids", [](const LoadedMesh& l) { return int_array(file_ids(l.mesh)); },
          "(V,) int32 array: the file (or V row) number of each vertex (a copy)")
      .def_property_readonly(
          "components", [](const LoadedMesh& l) { return l.report.components; },
          "connected components of the input; the largest is kept")
      .def_property_readonly(
          "dropped_vertices", [](const LoadedMesh& l) { return l.report.dropped_vertices; },
          "input vertices not in the mesh: in dropped pieces, in no face, or merged")
      .def_property_readonly(
          "dropped_pieces", [](const LoadedMesh& l) { return l.report.dropped_piece_vertices; },
          "vertex count of each dropped component, largest first")
      .def_property_readonly(
          "merged_vertices", [](const LoadedMesh& l) { return l.report.merged_vertices; },
          "input vertices at the position of a lower-numbered one, merged into it")
      .def_property_readonly(
          "split_vertices", [](const LoadedMesh& l) { return l.report.split_vertices; },
          "vertices copied to make non-manifold vertices manifold")
      .def_property_readonly(
          "removed_faces", [](const LoadedMesh& l) { return l.report.dropped_faces; },
          "input faces not in the mesh: degenerate, duplicate or in dropped pieces")
      .def_property_readonly(
          "changes", [](const LoadedMesh& l) { return input_changes_text(input_changes(l, 0)); },
          "what cleaning did, in one line (as `isopart query` prints it)")
      .def("__repr__", [](const LoadedMesh& l) {
        return "<isopart.Mesh " + std::to_string(l.mesh.vertex_count()) + " vertices, " +
               std::to_string(l.mesh.face_count()) + " faces>";
      });

  py::class_<ShapeDescriptor>(m, "Descriptor", "A shape's samples and geodesics (isopart.describe)")
      .def_readonly("vertex_count", &ShapeDescriptor::vertex_count, "vertices of the mesh")
      .def_readonly("area", &ShapeDescriptor::area,
                    "surface area (a scan's with its noise's lengthening divided out)")
      .def_property_readonly("dense_radius", &ShapeDescriptor::dense_radius,
                             "the dense radius r = 0.17 sqrt(area / pi)")
      .def_property_readonly(
          "sample_count", [](const ShapeDescriptor& d) { return d.samples.size(); },
          "U, the length of the farthest-point sequence")
      .def_property_readonly(
          "sample_vertex_ids",
          [](const ShapeDescriptor& d) { return int_array(d.sample_file_vertex_ids); },
          "(U,) array: file vertex id of each farthest-point sample; the first N are the "
          "extremities (a copy)")
      .def_property_readonly(
          "sample_positions",
          [](const ShapeDescriptor& d) { return points_array(d.sample_positions); },
          "(U, 3) array: the position of each sample (a copy)")
      .def_property_readonly(
          "radii",
          [](const ShapeDescriptor& d) {
            return py::array_t<double>(static_cast<py::ssize_t>(d.samples.insertion_radii.size()),
                                       d.samples.insertion_radii.data());
          },
          "(U,) array: insertion radius of each sample (a copy)")
      .def_property_readonly(
          "geodesics",
          [](const ShapeDescriptor& d) {
            const Eigen::MatrixXd& g = d.samples.geodesics;
            py::array_t<double> out({g.rows(), g.cols()});
            auto o = out.mutable_unchecked<2>();
            for (Eigen::Index i = 0; i < g.rows(); ++i)
              for (Eigen::Index j = 0; j < g.cols(); ++j) o(i, j) = g(i, j);
            return out;
          },
          "(U, U) array: geodesic distances between the samples (a copy)")
      .def_property_readonly(
          "max_geodesic", [](const ShapeDescriptor& d) { return d.samples.max_geodesic; },
          "the largest geodesic distance between samples")
      .def("__repr__", [](const ShapeDescriptor& d) {
        return "<isopart.Descriptor " + std::to_string(d.samples.size()) + " samples>";
      });

  m.def(
      "load_mesh", [](const py::handle& mesh) { return mesh_argument(mesh).loaded; },
      py::arg("mesh"),
      "Read and clean a mesh (OFF, OBJ, PLY, STL path, or (V, F) arrays): one oriented, "
      "connected triangle mesh");
  m.def(
      "describe",
      [](const py::handle& mesh) {
        const NamedMesh named = mesh_argument(mesh);
        py::gil_scoped_release release;
        return describe_named_shape(named.loaded.mesh, named.name, DescriptorParams{});
      },
      py::arg("mesh"), "Farthest-point samples and their geodesics (what the store keeps)");
  m.def("match", &match, py::arg("source"), py::arg("target"), py::kw_only(),
        py::arg("paper") = false, py::arg("verify") = true, py::arg("candidates") = std::nullopt,
        "Match a (partial) source into a target (paths, (V, F) arrays or isopart.Mesh); "
        "candidates: K within 1..1000 (None: the default). Returns a dict: kappa (source "
        "scale / target scale, eq. 6), d_iso (D_iso^(1) of the chosen sparse map), dhat_iso "
        "(eq. 7 of the chosen dense map), verification_score (0..1), orientation (-1..1, negative: "
        "a mirror), mirror_composed (repaired through the target's mirror), sparse and dense "
        "((k, 2) int32 arrays of source and target file vertex ids), candidates (how many "
        "sparse maps were weighed), chosen (the index of the chosen one), vertex_map (the "
        "target file vertex of every source file vertex, -1: none; int32, the source's length)");
  m.def("max_worker_threads", &max_worker_threads,
        "The most workers index and query start (four per core, at most 256): larger "
        "`threads` are clamped to it");

  py::class_<PyStore>(m, "Store",
                      "A shape database (created if missing unless read_only); a context "
                      "manager that closes it on exit")
      .def(py::init<const py::handle&, bool>(), py::arg("path"), py::kw_only(),
           py::arg("read_only") = false,
           "Open (or create) the database at `path` (str or os.PathLike); read_only: never "
           "write (index and remove raise isopart.StoreError)")
      .def("index", &PyStore::index, py::arg("paths"), py::kw_only(),
           py::arg("label") = std::nullopt, py::arg("threads") = std::nullopt,
           py::arg("force") = false,
           "Index mesh files and folders (a path or a list of paths, str or os.PathLike); "
           "returns {total, indexed, skipped, failed, errors (the failures' one-line messages), "
           "seconds} (threads: at least 1, None for every core, clamped to "
           "max_worker_threads())")
      .def("query", &PyStore::query, py::arg("scan"), py::kw_only(), py::arg("top") = 10,
           py::arg("survivors") = 20, py::arg("label") = std::nullopt,
           py::arg("threads") = std::nullopt,
           "Rank the stored shapes against a scan (path or (V, F) arrays) and match stage 1's "
           "`survivors` first shapes with dense maps (top >= 1, survivors >= 0; threads: at "
           "least 1, None for every core, clamped to max_worker_threads()). Returns the hits in "
           "list order, each a dict with the same "
           "keys: rank (1-based), name, label, d_iso (stage 1's D_iso), kappa (the scan's "
           "scale relative to the hit), matched (stage 2 matched it), order_score (what the "
           "list is ordered by, lowest first: the tier 0 rigid fit, 1 re-rank, 2 stage 2, 3 "
           "stage 1, plus its score x as x/(1+x)), order (tier and the parts of the score), "
           "confidence (the "
           "probability that the hit is of the scan's class, 0..1; None for hits of stage 1 "
           "only), and, None or "
           "(0, 2) arrays unless matched: dhat_iso (eq. 7 of the reported map), stage2_score, "
           "verification_score (0..1), orientation (-1..1, negative: a mirror), mirror_composed, "
           "sparse and dense ((k, 2) int32 arrays of scan and stored file vertex ids)")
      .def("list", &PyStore::list,
           "The stored shapes: dicts of name, label, source_path, indexed_at, vertices, faces, "
           "samples, area")
      .def("remove", &PyStore::remove, py::arg("names"),
           "Remove the named shapes (a name or a list) in one transaction; returns the names "
           "not found")
      .def("info", &PyStore::info,
           "The database's figures: path, schema_version, shapes, labels ({label: shapes}), "
           "vertices, faces, samples, file_bytes, free_bytes")
      .def("check", &PyStore::check,
           "SQLite's integrity check, then every record validated: one message per problem "
           "(an empty list when sound)")
      .def("close", &PyStore::close, "Close the database; later calls raise ValueError")
      .def(
          "__enter__", [](PyStore& store) -> PyStore& { return store; },
          py::return_value_policy::reference)
      .def("__exit__", [](PyStore& store, const py::args&) { store.close(); })
      .def_property_readonly("path", &PyStore::path, "the database's path")
      .def_property_readonly("closed", &PyStore::closed, "whether close() was called")
      .def_property_readonly("read_only", &PyStore::read_only, "opened with read_only=True");
}
