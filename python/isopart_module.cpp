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
#include "index_run.hpp"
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
  out["verification"] = result.score();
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

py::dict hit_dict(const QueryHit& hit, const QueryResult& result, int rank) {
  py::dict d;
  d["rank"] = rank;
  d["name"] = escaped_text(hit.name);
  d["label"] = escaped_text(hit.label);
  d["d_iso"] = hit.search_distortion;
  d["kappa"] = hit.kappa;
  d["refined"] = hit.refined;
  if (hit.refined) {
    const ShapeDescriptor& stored = hit.shape.descriptor;
    d["dhat_iso"] = hit.match.dense().dhat_iso;
    d["stage2_score"] = hit.stage2_score;
    d["verification"] = hit.match.score();
    d["orientation"] = hit.match.best().orientation;
    d["mirror_composed"] = hit.match.best().mirror_composed;
    d["sparse"] =
        pairs_array(to_file_vertices(sample_pairs(hit.match.sparse()), result.scan_shape, stored));
    d["dense"] = pairs_array(to_file_vertices(hit.match.dense().pairs, result.scan_shape, stored));
  }
  return d;
}

class PyStore {
 public:
  explicit PyStore(const std::string& path, bool read_only)
      : store_(Store::open(path, {.create_if_missing = !read_only, .read_only = read_only})) {}

  py::dict index(const std::vector<std::string>& paths, const std::optional<std::string>& label,
                 const std::optional<int>& threads, bool force) {
    IndexOptions options;
    options.threads = thread_count(threads);
    options.force = force;
    IndexSummary summary;
    {
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      summary = index_paths(store_, paths, label, options);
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

  py::list query(const py::handle& scan, int top, int refine,
                 const std::optional<std::string>& label, const std::optional<int>& threads) {
    require_at_least("top", top, 1);
    require_at_least("refine", refine, 0);
    QueryParams params;
    params.top = top;
    params.refine = refine;
    params.label = label;
    params.threads = thread_count(threads);
    QueryResult result;
    if (isopart_python::is_path(scan)) {
      const std::string path = isopart_python::path_bytes(scan);
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      result = run_query(store_, path, params);
    } else {
      // Arrays (cleaned here, so that errors name them) keep their rows as vertex ids.
      NamedMesh mesh = mesh_argument(scan);
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      require_stored_shapes(store_);
      PreparedScan prepared = prepare_scan(std::move(mesh.loaded), mesh.name,
                                           indexing_params(store_), params.match.source_samples);
      result = run_query(store_, std::move(prepared), params);
    }
    py::list hits;
    for (std::size_t r = 0; r < result.hits.size(); ++r)
      hits.append(hit_dict(result.hits[r], result, static_cast<int>(r) + 1));
    return hits;
  }

  py::list list() {
    std::vector<ShapeSummary> shapes;
    {
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      shapes = store_.list();
    }
    py::list out;
    for (const ShapeSummary& s : shapes) out.append(summary_dict(s));
    return out;
  }

  std::string path() const { return store_.path(); }

 private:
  Store store_;
  // The GIL is released while the store works: one Python thread at a time uses it.
  std::mutex mutex_;
};

}  // namespace

PYBIND11_MODULE(isopart, m) {
  m.doc() = "isopart: part retrieval of 3D shapes by scale-invariant isometric distortion";
  py::register_exception<MeshError>(m, "MeshError", PyExc_ValueError);
  py::register_exception<StoreError>(m, "StoreError", PyExc_RuntimeError);

  py::class_<LoadedMesh>(m, "Mesh", "A cleaned triangle mesh (isopart.load_mesh)")
      .def_property_readonly("vertices",
                             [](const LoadedMesh& l) { return points_array(l.mesh.positions); })
      .def_property_readonly("faces",
                             [](const LoadedMesh& l) { return triangles_array(l.mesh.triangles); })
      .def_property_readonly(
          "file_vertex_ids", [](const LoadedMesh& l) { return int_array(file_ids(l.mesh)); },
          "file (or V row) number of each vertex")
      .def_property_readonly("components", [](const LoadedMesh& l) { return l.report.components; })
      .def_property_readonly("dropped_vertices",
                             [](const LoadedMesh& l) { return l.report.dropped_vertices; })
      .def("__repr__", [](const LoadedMesh& l) {
        return "<isopart.Mesh " + std::to_string(l.mesh.vertex_count()) + " vertices, " +
               std::to_string(l.mesh.face_count()) + " faces>";
      });

  py::class_<ShapeDescriptor>(m, "Descriptor", "A shape's samples and geodesics (isopart.describe)")
      .def_readonly("vertex_count", &ShapeDescriptor::vertex_count)
      .def_readonly("area", &ShapeDescriptor::area)
      .def_property_readonly("dense_radius", &ShapeDescriptor::dense_radius)
      .def_property_readonly("sample_count",
                             [](const ShapeDescriptor& d) { return d.samples.size(); })
      .def_property_readonly(
          "sample_vertex_ids",
          [](const ShapeDescriptor& d) { return int_array(d.sample_file_vertex_ids); },
          "file vertex id of each farthest-point sample; the first N are the "
          "extremities")
      .def_property_readonly(
          "sample_positions",
          [](const ShapeDescriptor& d) { return points_array(d.sample_positions); })
      .def_property_readonly(
          "radii",
          [](const ShapeDescriptor& d) {
            return py::array_t<double>(static_cast<py::ssize_t>(d.samples.insertion_radii.size()),
                                       d.samples.insertion_radii.data());
          },
          "insertion radius of each sample")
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
          "U x U geodesic distances between the samples")
      .def_property_readonly("max_geodesic",
                             [](const ShapeDescriptor& d) { return d.samples.max_geodesic; })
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
        "Match a (partial) source into a target: kappa, d_iso, dhat_iso, verification, "
        "orientation, and the sparse and dense maps as (k, 2) arrays of file vertex ids; "
        "vertex_map: the target file vertex of every source file vertex (-1: none); "
        "candidates: K within 1..1000 (None: the default)");
  m.def("max_worker_threads", &max_worker_threads,
        "The most workers index and query start (four per core, at most 256): larger "
        "`threads` are clamped to it");

  py::class_<PyStore>(m, "Store", "A shape database (created if missing unless read_only)")
      .def(py::init<const std::string&, bool>(), py::arg("path"), py::kw_only(),
           py::arg("read_only") = false)
      .def("index", &PyStore::index, py::arg("paths"), py::kw_only(),
           py::arg("label") = std::nullopt, py::arg("threads") = std::nullopt,
           py::arg("force") = false,
           "Index mesh files and folders; returns the counts and the failures' messages "
           "(threads: at least 1, None for every core, clamped to max_worker_threads())")
      .def("query", &PyStore::query, py::arg("scan"), py::kw_only(), py::arg("top") = 10,
           py::arg("refine") = 20, py::arg("label") = std::nullopt,
           py::arg("threads") = std::nullopt,
           "Rank the stored shapes against a scan (path or (V, F) arrays), refine the top "
           "(top >= 1, refine >= 0; threads: at least 1, None for every core, clamped to "
           "max_worker_threads())")
      .def("list", &PyStore::list, "The stored shapes")
      .def_property_readonly("path", &PyStore::path);
}
