// The report folder of `isopart bench`: report.md (tables in the form the field
// publishes: retrieval measures, the paper's Table 1, the dense error curve, stage
// timings next to the paper's), report.json (every figure and every query and pair), and
// the SVG plots the Markdown shows.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "bench_run.hpp"

namespace isopart::bench {

// A figure with `digits` decimals, "n/a" for NaN (not measured).
std::string figure_text(double value, int digits = 3);

nlohmann::json report_json(const BenchResults& results);
std::string report_markdown(const BenchResults& results);
std::string precision_recall_svg(const BenchResults& results);
std::string error_curve_svg(const BenchResults& results);
// The per-vertex error curve (fraction of the source's vertices within each error, mean
// over the pairs with truth) per kind of pair, isopart solid beside the paper's pipeline
// dashed in the kind's colour.
std::string vertex_error_curve_svg(const BenchResults& results);
// isopart beside the paper's pipeline per kind of query and pair (file name, SVG): P@1,
// chosen map right, κ error median as grouped bars, and the per-vertex error curve. Empty
// when the paper's was not run.
std::vector<std::pair<std::string, std::string>> pipeline_svgs(const BenchResults& results);

// Writes report.md, report.json, precision_recall.svg, error_curve.svg and the
// pipeline_svgs into the folder (created if needed) and returns their paths. Throws
// std::runtime_error naming a file that cannot be written.
std::vector<std::filesystem::path> write_report(const BenchResults& results,
                                                const std::filesystem::path& folder);

}  // namespace isopart::bench
