// `isopart bench --html`: report.html (report.md as a page) linking the 3D views of the
// best and the worst query (by average precision, then κ error), run again from the
// bench's own database with its parameters.
#pragma once

#include <filesystem>

#include "bench_run.hpp"

namespace isopart_cli {

// Writes OUT/report.html and OUT/views/QUERY.html; returns the report page's path. Throws
// std::runtime_error naming a file that cannot be read or written.
std::filesystem::path write_bench_pages(const isopart::bench::BenchResults& results,
                                        const std::filesystem::path& out);

}  // namespace isopart_cli
