#include "bench_pages.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "markdown_page.hpp"
#include "result_pages.hpp"

namespace isopart_cli {

namespace {

using namespace isopart;
using bench::QueryOutcome;

constexpr int hits_per_view = 5;

double kappa_error(const QueryOutcome& q) {
  return q.kappa_true > 0 ? std::abs(q.kappa / q.kappa_true - 1) : INFINITY;
}

// Better: higher average precision, then smaller κ error.
bool better(const QueryOutcome& a, const QueryOutcome& b) {
  const double ap_a = average_precision(a.relevance()), ap_b = average_precision(b.relevance());
  if (ap_a != ap_b) return ap_a > ap_b;
  return kappa_error(a) < kappa_error(b);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::filesystem::path write_bench_pages(const bench::BenchResults& results,
                                        const std::filesystem::path& out) {
  std::vector<std::pair<std::string, std::string>> links;
  const auto& queries = results.retrieval.queries;
  if (!queries.empty()) {
    const auto [worst, best] = std::minmax_element(
        queries.begin(), queries.end(),
        [](const QueryOutcome& a, const QueryOutcome& b) { return better(b, a); });
    std::filesystem::create_directories(out / "views");
    Store store =
        Store::open(results.database.string(), {.create_if_missing = false, .read_only = true});
    QueryParams params;  // as the bench ran its queries (bench_run.cpp)
    params.match = results.match;
    params.top = store.shape_count();
    params.survivors = results.survivors;
    params.threads = results.threads;
    params.survivors_by = results.survivors_by;
    for (const auto& [role, query] : {std::pair{"best", &*best}, std::pair{"worst", &*worst}}) {
      const auto entry =
          std::find_if(results.manifest.shapes.begin(), results.manifest.shapes.end(),
                       [&](const ManifestEntry& e) { return e.name == query->name; });
      if (entry == results.manifest.shapes.end()) continue;
      const std::string scan = (results.collection / entry->file).string();
      const QueryResult result = run_query(store, scan, params);
      const std::string view = "views/" + query->name + ".html";
      write_query_page(result, scan, (out / view).string(), hits_per_view, query->label);
      links.emplace_back(
          fmt::format("{} query: {} ({}), top hit {}, average precision {:.3f}, κ {:.3f} "
                      "(true {:.3f})",
                      role, query->name, query->label,
                      query->ranked_names.empty() ? "-" : query->ranked_names.front(),
                      average_precision(query->relevance()), query->kappa, query->kappa_true),
          view);
      if (best == worst) break;
    }
  }
  const std::filesystem::path page = out / "report.html";
  std::ofstream html(page, std::ios::binary);
  if (!html) throw std::runtime_error(page.string() + ": cannot open for writing");
  html << markdown_page("isopart benchmark report", read_text(out / "report.md"),
                        "3D views (the scan beside its matched hits)", links);
  if (!html) throw std::runtime_error(page.string() + ": write failed");
  return page;
}

}  // namespace isopart_cli
