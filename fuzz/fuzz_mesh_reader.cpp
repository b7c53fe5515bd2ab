// libFuzzer target for one mesh reader (ISOPART_FUZZ_FORMAT = off, obj, ply or stl): the
// bytes are parsed, cleaned into a mesh, and small meshes go through both geodesic
// backends. Refusing the input with MeshError, SoupError or std::invalid_argument is
// fine; a crash, a sanitizer report or a hang (libFuzzer's -timeout) is a bug.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "geodesics.hpp"
#include "mesh_io.hpp"
#include "polygon_soup.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace isopart;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const PolygonSoup soup = parse_polygon_soup(bytes, SoupFormat::ISOPART_FUZZ_FORMAT);
    const LoadedMesh loaded = mesh_from_soup(soup, "fuzz input");
    if (loaded.mesh.vertex_count() <= 500) {
      for (const GeodesicBackend backend : {GeodesicBackend::dijkstra, GeodesicBackend::heat}) {
        const auto solver = make_geodesic_solver(loaded.mesh, backend);
        solver->distances_from(0);
      }
    }
  } catch (const MeshError&) {
  } catch (const SoupError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
