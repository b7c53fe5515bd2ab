// `isopart match`: the radius its descriptors are made with (isopart's pipeline denser than
// a store, the paper's with --paper, any other when asked), whether boundary notches are
// closed first, and a right map at each.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "mesh_io.hpp"
#include "shape_descriptor.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using namespace isopart_test;

namespace {

struct MatchRun {
  double radius_factor = 0;
  int source_samples = 0;
  double kappa = 0;
  double d_grd_dense = 1;
  bool close_notches = false;
  int notch_faces = 0;  // of the source
};

MatchRun run_match(const std::vector<std::string>& arguments) {
  const ProcessResult run = run_isopart(arguments);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json out = nlohmann::json::parse(run.out);
  return {out["parameters"]["radius_factor"].get<double>(),
          out["source"]["samples"].get<int>(),
          out["kappa"].get<double>(),
          out["d_grd_dense"].get<double>(),
          out["parameters"]["close_notches"].get<bool>(),
          out["source"]["input"]["notch_faces"].get<int>()};
}

}  // namespace

TEST_CASE("isopart match describes the pair at its own radius, the paper's with --paper",
          "[cli][pipeline]") {
  TempDir scratch;
  // The bunny scaled by 0.37 against itself, with the identity as its truth.
  const ScaledBunny pair = write_scaled_bunny(scratch.path(), 0.37);
  const std::string &bunny = pair.bunny, &small = pair.small, &truth = pair.truth;

  const MatchRun isopart_run = run_match({"match", small, bunny, "--gt", truth, "--json"});
  const MatchRun paper_run = run_match({"match", small, bunny, "--gt", truth, "--json", "--paper"});
  const MatchRun asked = run_match(
      {"match", small, bunny, "--gt", truth, "--json", "--paper", "--radius-factor", "0.2"});
  const MatchRun open =
      run_match({"match", small, bunny, "--gt", truth, "--json", "--open-notches"});

  CHECK(isopart_run.radius_factor == pair_match_radius_factor);
  CHECK(paper_run.radius_factor == DescriptorParams{}.dense_radius_factor);
  CHECK(asked.radius_factor == 0.2);
  // The bunny's holes are measured closed by isopart's pipeline, as a store measures them
  // (open) by the paper's and when asked.
  CHECK(isopart_run.close_notches);
  CHECK_FALSE(paper_run.close_notches);
  CHECK_FALSE(open.close_notches);
  CHECK(open.notch_faces == 0);  // the bunny's holes are round: no ear either way
  CHECK(isopart_run.notch_faces == 0);
  CHECK(paper_run.notch_faces == 0);
  CHECK(open.radius_factor == pair_match_radius_factor);
  // Samples run down to a fixed fraction of the radius, so their count goes as 1 / f^2:
  // (0.17 / 0.08)^2 = 4.5 times the paper's (fewer where the sample cap binds),
  // (0.17 / 0.2)^2 = 0.72 times.
  INFO("samples " << isopart_run.source_samples << ", paper's " << paper_run.source_samples
                  << ", at 0.2 " << asked.source_samples);
  CHECK(isopart_run.source_samples >= 1.6 * paper_run.source_samples);
  CHECK(asked.source_samples < paper_run.source_samples);
  // Each is the right map, at the right scale.
  for (const MatchRun& r : {isopart_run, paper_run, asked, open}) {
    CHECK(r.kappa == Approx(0.37).epsilon(0.01));
    CHECK(r.d_grd_dense < 0.01);
  }
}
