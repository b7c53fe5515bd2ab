// A hit's confidence: the fitted model on hand-computed cases, its list terms, the match
// decision, `isopart query --min-confidence`, and the bench's AUC and reliability table.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "bench_report.hpp"
#include "bench_run.hpp"
#include "confidence_calibration.hpp"
#include "hit_confidence.hpp"
#include "primitive_meshes.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using namespace isopart_test;

namespace {

ConfidenceEvidence evidence(double label_margin) {
  ConfidenceEvidence e;
  e.label_margin = label_margin;
  e.label_agreement = 0.75;
  e.label_share = 0.05;
  e.dhat_iso = 0.03;
  e.rank = 0;
  return e;
}

}  // namespace

TEST_CASE("the confidence is a probability that rises with the margins", "[confidence]") {
  double last = -1;
  for (double margin = -margin_cap; margin <= margin_cap; margin += 0.25) {
    const double c = hit_confidence(evidence(margin));
    CHECK(c >= 0);
    CHECK(c <= 1);
    CHECK(c > last);
    last = c;
  }
  last = -1;
  for (double agreement : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    ConfidenceEvidence e = evidence(0);
    e.label_agreement = agreement;
    CHECK(hit_confidence(e) > last);
    last = hit_confidence(e);
  }
  // A label most stored shapes have is shared by chance: it counts against the hit.
  ConfidenceEvidence common = evidence(0);
  common.label_share = 0.6;
  CHECK(hit_confidence(common) < hit_confidence(evidence(0)));
  // Far outside the fitted range it stays a probability.
  ConfidenceEvidence extreme = evidence(margin_cap);
  extreme.dhat_iso = 0;
  extreme.label_share = 0;
  CHECK(hit_confidence(extreme) >= 0);
  CHECK(hit_confidence(extreme) <= 1);
  extreme.dhat_iso = 1e300;
  extreme.rank = 1000;
  CHECK(hit_confidence(extreme) >= 0);
  CHECK(hit_confidence(extreme) <= 1);
  extreme.dhat_iso = std::numeric_limits<double>::quiet_NaN();
  CHECK(hit_confidence(extreme) == 0);
}

TEST_CASE("the confidence of a known input is the fitted model's value", "[confidence]") {
  // By hand from the header's constants: -13.5196 + 0.2974 x 1 + 5.7105 x 0.75
  // - 1.2175 ln(0.05 / 0.95) - 2.3203 ln 0.03 - 0.0131 x 0 = 2.78180, and
  // 1 / (1 + e^-2.78180) = 0.941684.
  CHECK(confidence_logit(evidence(1)) == Approx(2.78180).margin(1e-4));
  CHECK(hit_confidence(evidence(1)) == Approx(0.941684).margin(1e-5));
  // The share is taken within the range the fit saw.
  ConfidenceEvidence all_one_label = evidence(1);
  all_one_label.label_share = 1;
  ConfidenceEvidence at_ceiling = evidence(1);
  at_ceiling.label_share = label_share_ceiling;
  CHECK(hit_confidence(all_one_label) == hit_confidence(at_ceiling));
}

TEST_CASE("the terms of a hit against the compared survivors and the store", "[confidence]") {
  const std::vector<SurvivorScore> survivors = {{"a", 1}, {"b", 2}, {"a", 4}, {"c", 8}};
  const std::vector<std::string> reranked = {"a", "b", "a"};
  const LabelCounts stored = {{"a", 10}, {"b", 10}, {"c", 80}};
  // The best of another label has twice the s2.
  ConfidenceEvidence top = confidence_evidence("a", 1, 0.02, 0, survivors, reranked, stored);
  CHECK(top.label_margin == Approx(std::log(2.0)));
  CHECK(top.label_agreement == Approx(0.5));  // "b", "a" besides itself
  CHECK(top.label_share == Approx(0.1));
  CHECK(top.dhat_iso == 0.02);
  CHECK(top.rank == 0);
  // A hit behind one of another label has a negative margin.
  ConfidenceEvidence third = confidence_evidence("a", 4, 0.02, 2, survivors, reranked, stored);
  CHECK(third.label_margin == Approx(std::log(0.5)));
  CHECK(third.label_agreement == Approx(0.5));  // "a", "b"
  CHECK(confidence_evidence("c", 8, 0.02, 3, survivors, reranked, stored).label_share ==
        label_share_ceiling);
  CHECK(confidence_evidence("d", 8, 0.02, 3, survivors, reranked, stored).label_share ==
        label_share_floor);
  // Every survivor of one label: the margin is the cap; margins are clamped to it.
  CHECK(
      confidence_evidence("a", 1, 0.02, 0, {{"a", 1}, {"a", 3}}, {"a", "a"}, stored).label_margin ==
      margin_cap);
  CHECK(confidence_evidence("a", 1e-9, 0.02, 0, {{"a", 1e-9}, {"b", 1}}, {"a"}, stored)
            .label_margin == margin_cap);
  CHECK(confidence_evidence("a", 1, 0.02, 0, {{"a", 1}, {"b", 1e-9}}, {"a"}, stored).label_margin ==
        -margin_cap);
}

TEST_CASE("a query matches when a hit's confidence reaches the threshold", "[confidence]") {
  CHECK(best_confidence({std::nullopt, 0.3, 0.7, std::nullopt}) == 0.7);
  CHECK_FALSE(best_confidence({std::nullopt}).has_value());
  CHECK(is_match(true, 0.5, 0.5));
  CHECK_FALSE(is_match(true, 0.49, 0.5));
  CHECK(is_match(true, std::nullopt, 0));          // off
  CHECK_FALSE(is_match(true, std::nullopt, 0.1));  // no confidence to reach it
  CHECK_FALSE(is_match(false, std::nullopt, 0));   // no hit
}

TEST_CASE("isopart query --min-confidence says no stored shape matches, exit 0",
          "[confidence][cli]") {
  TempDir dir;
  write_test_collection(dir.path() / "shapes", 8);
  REQUIRE(run_isopart({"index", dir / "db.sqlite", dir / "shapes", "--label", "ball", "--json"})
              .exit_code == 0);
  write_off(stretched(icosphere(2), {0.6, 0.65, 0.5}), dir / "scan.off");
  const std::vector<std::string> query = {
      "query", dir / "db.sqlite", dir / "scan.off", "--top", "6", "--survivors", "4"};

  std::vector<std::string> json_query = query;
  json_query.push_back("--json");
  const ProcessResult plain = run_isopart(json_query);
  INFO(plain.err);
  REQUIRE(plain.exit_code == 0);
  const nlohmann::json result = nlohmann::json::parse(plain.out);
  CHECK(result["match"] == true);
  const auto& hits = result["hits"];
  REQUIRE(hits.size() == 6);
  for (const auto& hit : hits) {
    REQUIRE(hit.contains("confidence"));
    if (hit["matched"].get<bool>()) {
      REQUIRE(hit["confidence"].is_number());
      CHECK(hit["confidence"].get<double>() >= 0);
      CHECK(hit["confidence"].get<double>() <= 1);
      CHECK(hit["confidence_terms"]["label_margin"].is_number());
    } else {
      CHECK(hit["confidence"].is_null());
    }
  }
  // One label stored: every survivor agrees, the margin is the cap.
  CHECK(hits[0]["confidence_terms"]["label_margin"].get<double>() == margin_cap);

  std::vector<std::string> strict = json_query;
  strict.insert(strict.end(), {"--min-confidence", "1.01"});
  const ProcessResult refused = run_isopart(strict);
  REQUIRE(refused.exit_code == 0);
  const nlohmann::json none = nlohmann::json::parse(refused.out);
  CHECK(none["match"] == false);
  double best = 0;
  for (const auto& hit : hits)
    if (hit["confidence"].is_number()) best = std::max(best, hit["confidence"].get<double>());
  CHECK(none["best_confidence"].get<double>() == Approx(best));
  CHECK(none["hits"].size() == hits.size());  // the nearest shapes are still listed

  std::vector<std::string> strict_table = query;
  strict_table.insert(strict_table.end(), {"--min-confidence", "1.01"});
  const ProcessResult table = run_isopart(strict_table);
  REQUIRE(table.exit_code == 0);
  CHECK_THAT(table.out, Catch::Contains("no stored shape matches (best confidence ") &&
                            Catch::Contains(" < 1.01)") && Catch::Contains("confidence = "));
  const ProcessResult table_plain = run_isopart(query);
  REQUIRE(table_plain.exit_code == 0);
  CHECK_THAT(table_plain.out, !Catch::Contains("no stored shape matches"));
}

TEST_CASE("ROC AUC and the reliability table of hand-made outcomes", "[confidence][bench]") {
  using namespace isopart::bench;
  // Right: 0.9, 0.6, 0.4; wrong: 0.5, 0.1. Pairs right > wrong: 0.9 > both, 0.6 > both,
  // 0.4 > 0.1 only: 5 of 6.
  const std::vector<ScoredOutcome> outcomes = {
      {0.9, true}, {0.6, true}, {0.4, true}, {0.5, false}, {0.1, false}};
  CHECK(roc_auc(outcomes) == Approx(5.0 / 6));
  CHECK(roc_auc({{0.5, true}, {0.5, false}}) == Approx(0.5));  // a tie counts half
  CHECK(std::isnan(roc_auc({{0.5, true}})));
  const std::vector<ReliabilityBin> bins = reliability_table(outcomes);
  REQUIRE(bins.size() == 5);
  CHECK(bins[0].count == 1);  // 0.1
  CHECK(bins[0].observed == 0);
  CHECK(bins[2].count == 2);  // 0.4 right, 0.5 wrong
  CHECK(bins[2].mean_confidence == Approx(0.45));
  CHECK(bins[2].observed == Approx(0.5));
  CHECK(bins[1].count == 0);
  CHECK(std::isnan(bins[1].observed));
  CHECK(bins[4].count == 1);                                  // 0.9
  CHECK(reliability_table({{1.0, true}}).back().count == 1);  // 1 falls in the last bin
}

TEST_CASE("the bench report has the top hit's confidence per kind of query",
          "[confidence][bench]") {
  using namespace isopart::bench;
  const auto outcome = [](const std::string& scan, const std::string& top_label,
                          std::optional<double> confidence) {
    QueryOutcome q;
    q.name = scan + top_label;
    q.label = "cat";
    q.scan = scan;
    q.ranked_names = {"x"};
    q.ranked_labels = {top_label};
    q.top_confidence = confidence;
    return q;
  };
  const std::vector<QueryOutcome> queries = {
      outcome("plane_cut", "cat", 0.9), outcome("plane_cut", "dog", 0.2),
      outcome("plane_cut", "cat", 0.3), outcome("range_scan", "cat", 0.7),
      outcome("range_scan", "dog", std::nullopt)};
  const std::vector<ConfidenceRow> rows = confidence_rows(queries);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].group == "plane cuts");
  CHECK(rows[0].queries == 3);
  CHECK(rows[0].right == 2);
  CHECK(rows[0].auc == Approx(1.0));
  CHECK(rows[1].group == "range scans");
  CHECK(rows[1].queries == 1);  // the one without a confidence is left out
  CHECK(std::isnan(rows[1].auc));
  CHECK(rows[2].group == "all partials");
  CHECK(rows[2].queries == 4);

  BenchResults results;
  results.confidence = rows;
  const std::string md = report_markdown(results);
  CHECK_THAT(md, Catch::Contains("## Confidence of the top hit") &&
                     Catch::Contains("| group | queries | right top hits | AUC | 0.0–0.2 |") &&
                     Catch::Contains("| plane cuts | 3 | 2 | 1.000 |"));
  const nlohmann::json json = report_json(results);
  CHECK(json["confidence"][0]["auc"].get<double>() == Approx(1.0));
  CHECK(json["confidence"][0]["reliability"].size() == 5);
  CHECK(json["confidence"][1]["auc"].is_null());
}
