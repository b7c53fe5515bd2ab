#include "scan_preparation.hpp"

#include <chrono>

#include "stopwatch.hpp"

namespace isopart {

namespace {

PreparedScan described(LoadedMesh scan, std::string name, const DescriptorParams& descriptor,
                       int source_samples) {
  PreparedScan prepared;
  prepared.shape = describe_named_shape(scan.mesh, name, descriptor);
  require_samples(prepared.shape, source_samples, "M", name);
  prepared.scan = std::move(scan);
  prepared.name = std::move(name);
  return prepared;
}

}  // namespace

PreparedScan prepare_scan(LoadedMesh scan, std::string name, const DescriptorParams& descriptor,
                          int source_samples) {
  const auto start = std::chrono::steady_clock::now();
  PreparedScan prepared = described(std::move(scan), std::move(name), descriptor, source_samples);
  prepared.seconds = seconds_since(start);
  return prepared;
}

PreparedScan prepare_scan(const std::string& path, const DescriptorParams& descriptor,
                          int source_samples) {
  const auto start = std::chrono::steady_clock::now();
  PreparedScan prepared = described(load_mesh(path), path, descriptor, source_samples);
  prepared.seconds = seconds_since(start);
  return prepared;
}

}  // namespace isopart
