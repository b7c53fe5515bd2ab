#include "mesh_argument.hpp"

#include <pybind11/numpy.h>

#include <cmath>
#include <stdexcept>

namespace py = pybind11;

namespace isopart_python {

namespace {

constexpr const char* arrays_name = "(V, F) arrays";

isopart::PolygonSoup soup_from_arrays(const py::handle& vertices_object,
                                      const py::handle& faces_object) {
  const auto vertices =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(vertices_object);
  const auto faces =
      py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(faces_object);
  if (!vertices || vertices.ndim() != 2 || vertices.shape(1) != 3)
    throw isopart::MeshError(std::string(arrays_name) + ": V must be an (n, 3) array of numbers");
  if (!faces || faces.ndim() != 2 || faces.shape(1) != 3)
    throw isopart::MeshError(std::string(arrays_name) + ": F must be an (m, 3) array of integers");
  isopart::PolygonSoup soup;
  const auto v = vertices.unchecked<2>();
  soup.points.reserve(static_cast<std::size_t>(v.shape(0)));
  for (py::ssize_t i = 0; i < v.shape(0); ++i) {
    const std::array<double, 3> point{v(i, 0), v(i, 1), v(i, 2)};
    for (const double x : point)
      if (!std::isfinite(x))
        throw isopart::MeshError(std::string(arrays_name) + ": vertex " + std::to_string(i) +
                                 " has a non-finite coordinate");
    soup.points.push_back(point);
  }
  const auto f = faces.unchecked<2>();
  for (py::ssize_t i = 0; i < f.shape(0); ++i) {
    for (int c = 0; c < 3; ++c) {
      const long long corner = f(i, c);
      if (corner < 0 || corner >= v.shape(0))
        throw isopart::MeshError(std::string(arrays_name) + ": face " + std::to_string(i) +
                                 " refers to vertex " + std::to_string(corner) + " of " +
                                 std::to_string(v.shape(0)));
      soup.corners.push_back(static_cast<int>(corner));
    }
    soup.face_offsets.push_back(static_cast<int>(soup.corners.size()));
  }
  return soup;
}

}  // namespace

std::string path_bytes(const py::handle& path) {
  return py::bytes(py::module_::import("os").attr("fsencode")(path));
}

bool is_path(const py::handle& argument) {
  return py::isinstance<py::str>(argument) ||
         py::isinstance(argument, py::module_::import("os").attr("PathLike"));
}

NamedMesh mesh_argument(const py::handle& argument) {
  if (py::isinstance<isopart::LoadedMesh>(argument))
    return {argument.cast<isopart::LoadedMesh>(), "mesh"};
  if (is_path(argument)) {
    const std::string path = path_bytes(argument);
    NamedMesh named{{}, path};
    py::gil_scoped_release release;
    named.loaded = isopart::load_mesh(path);
    return named;
  }
  if (py::isinstance<py::tuple>(argument) || py::isinstance<py::list>(argument)) {
    const py::sequence pair = py::reinterpret_borrow<py::sequence>(argument);
    if (pair.size() == 2) {
      const isopart::PolygonSoup soup = soup_from_arrays(pair[0], pair[1]);
      NamedMesh named{{}, arrays_name};
      py::gil_scoped_release release;
      named.loaded = isopart::mesh_from_soup(soup, arrays_name);
      return named;
    }
  }
  throw std::invalid_argument("a mesh is a path, a (V, F) pair of arrays or an isopart.Mesh, not " +
                              std::string(py::str(py::type::of(argument).attr("__name__"))));
}

}  // namespace isopart_python
