#include "shape_descriptor.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "boundary_notches.hpp"
#include "decimation.hpp"
#include "noise_lengthening.hpp"
#include "scan_boundary.hpp"

namespace isopart {

double ShapeDescriptor::dense_radius() const {
  return params.dense_radius_factor * std::sqrt(area / std::numbers::pi);
}

double ShapeDescriptor::boundary_distance(int sample) const {
  return sample < static_cast<int>(sample_boundary_distances.size())
             ? sample_boundary_distances[sample]
             : std::numeric_limits<double>::infinity();
}

void rescale_intrinsic(ShapeDescriptor& shape, double factor) {
  shape.area *= factor * factor;
  shape.samples.geodesics *= factor;
  for (double& r : shape.samples.insertion_radii) r *= factor;
  shape.samples.max_geodesic *= factor;
  for (double& d : shape.sample_boundary_distances) d *= factor;
}

ShapeDescriptor describe_shape(const Mesh& mesh, const DescriptorParams& params,
                               int vertex_budget) {
  ShapeDescriptor shape;
  shape.params = params;
  shape.vertex_count = mesh.vertex_count();
  shape.face_count = mesh.face_count();
  const auto box = bounding_box(mesh);
  shape.bounding_box = {box[0].x(), box[0].y(), box[0].z(), box[1].x(), box[1].y(), box[1].z()};

  // The intrinsic quantities (area, geodesics, boundary distances, noise) of a mesh above
  // the budget come from a decimated copy; the samples are then vertices of both.
  const std::optional<DecimatedMesh> coarse =
      mesh.vertex_count() > vertex_budget ? decimated(mesh, vertex_budget) : std::nullopt;
  const Mesh& measured = coarse ? coarse->mesh : mesh;
  shape.area = surface_area(measured);
  shape.measured_vertex_count = measured.vertex_count();
  // The paths (and the boundary) with the notches closed, when asked for and the mesh is
  // open; the area is the mesh's own.
  const std::vector<int> measured_boundary = boundary_vertices(measured);
  const std::optional<ClosedNotches> closed = params.close_notches && !measured_boundary.empty()
                                                  ? std::optional(close_boundary_notches(measured))
                                                  : std::nullopt;
  const Mesh& surface = closed ? closed->mesh : measured;
  shape.measured_notch_faces = closed ? closed->ears_added : 0;

  const auto solver = make_geodesic_solver(surface, params.backend);
  SamplingParams sampling;
  sampling.base_vertices = params.base_vertices;
  sampling.max_samples = params.max_samples;
  sampling.stop_radius = params.sampling_margin * shape.dense_radius();
  shape.samples = farthest_point_sequence(surface, *solver, sampling);

  const std::vector<int> boundary = closed ? boundary_vertices(surface) : measured_boundary;
  shape.sample_boundary_distances = boundary_distances(surface, boundary, shape.samples.vertices);
  if (!boundary.empty()) {
    shape.noise_lengthening = noise_lengthening(surface, boundary);
    rescale_intrinsic(shape, 1 / shape.noise_lengthening);
  }

  if (coarse)
    for (int& v : shape.samples.vertices) v = coarse->fine_vertex[v];
  const std::vector<Eigen::Vector3d> normals = vertex_normals(mesh);
  for (int v : shape.samples.vertices) {
    shape.sample_file_vertex_ids.push_back(mesh.file_vertex_id(v));
    shape.sample_positions.push_back(mesh.positions[v]);
    shape.sample_normals.push_back(normals[v]);
  }
  shape.surface = surface_points(mesh, normals);
  return shape;
}

ShapeDescriptor describe_named_shape(const Mesh& mesh, const std::string& name,
                                     const DescriptorParams& params) {
  try {
    return describe_shape(mesh, params);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(name + ": " + e.what());
  }
}

void require_samples(const ShapeDescriptor& shape, int needed, const std::string& symbol,
                     const std::string& name) {
  if (shape.samples.size() < needed)
    throw std::invalid_argument(name + ": too small, yields " +
                                std::to_string(shape.samples.size()) + " samples where " + symbol +
                                " = " + std::to_string(needed) + " are needed");
}

}  // namespace isopart
