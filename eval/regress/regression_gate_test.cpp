#include "eval/regress/regression_gate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <pugixml.hpp>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One block with 45 of 50 true ball frames found among 48 detections, one
// event with 3 of 4 plays within tolerance, a pooled share and a value.
ScoreSummary HandMadeSummary() {
  ScoreSummary s;
  BlockSummary b;
  b.name = "home";
  b.plays = 4;
  b.counts.push_back({"ball_true_positives_per_positive", 45, 50, 4});
  b.counts.push_back({"ball_true_positives_per_detection", 45, 48, 4});
  b.counts.push_back({"pitcher_wrong_person", 2, 100, 4});
  EventSummary e;
  e.name = "release_frame";
  e.tolerance_frames = 1;
  e.plays_with_truth = 4;
  e.estimated = 4;
  e.within = 3;
  e.mean_abs_error_frames = 1.5;
  b.events.push_back(e);
  ValueSummary v;
  v.name = "plane_release_speed_error_mph";
  v.plays = 4;
  v.mean = -0.5;
  v.mean_abs = 1.25;
  v.rms = 1.5;
  b.values.push_back(v);
  s.blocks.push_back(b);
  s.multi_release_speed_error_mph = {"multi", 4, 0.1, 0.2, 0.3};
  s.multi_start_speed_error_mph = {"multi_start", 0, kNaN, kNaN, kNaN};
  return s;
}

const GateMetric& Find(const std::vector<GateMetric>& m, const std::string& name) {
  for (const GateMetric& g : m) {
    if (g.metric == name) return g;
  }
  throw std::runtime_error("no metric " + name);
}

TEST(GateMetrics, HandWorkedFromASummary) {
  const std::vector<GateMetric> m = GateMetricsFromSummary(HandMadeSummary());
  const double p = 45.0 / 48, r = 45.0 / 50;
  EXPECT_DOUBLE_EQ(Find(m, "ball_precision").value, p);
  EXPECT_DOUBLE_EQ(Find(m, "ball_recall").value, r);
  EXPECT_DOUBLE_EQ(Find(m, "ball_f1").value, 2 * p * r / (p + r));
  EXPECT_DOUBLE_EQ(Find(m, "release_frame_within_share").value, 0.75);
  EXPECT_DOUBLE_EQ(Find(m, "release_frame_mean_abs_error_frames").value, 1.5);
  EXPECT_FALSE(Find(m, "release_frame_mean_abs_error_frames").higher_is_better);
  EXPECT_DOUBLE_EQ(Find(m, "pitcher_wrong_person").value, 0.02);
  EXPECT_FALSE(Find(m, "pitcher_wrong_person").higher_is_better);
  EXPECT_DOUBLE_EQ(Find(m, "plane_release_speed_error_mph_mean_abs").value, 1.25);
  EXPECT_EQ(Find(m, "multi_release_speed_error_mph_mean_abs").block, "multi_block");
  EXPECT_TRUE(std::isnan(Find(m, "multi_start_speed_error_mph_mean_abs").value));
}

TEST(GateMetrics, NoDetectionAtAllIsAnF1OfZero) {
  ScoreSummary s = HandMadeSummary();
  s.blocks[0].counts[0] = {"ball_true_positives_per_positive", 0, 50, 4};
  s.blocks[0].counts[1] = {"ball_true_positives_per_detection", 0, 0, 4};
  EXPECT_DOUBLE_EQ(Find(GateMetricsFromSummary(s), "ball_f1").value, 0.0);
}

GateBaseline OneMetricBaseline(double value, double tolerance, bool higher_is_better) {
  GateBaseline b;
  b.entries.push_back({{"ball_f1", "home", value, higher_is_better}, tolerance});
  return b;
}

GateVerdict VerdictFor(const GateBaseline& b, double now) {
  const GateResult r = CompareWithBaseline(b, {{"ball_f1", "home", now, true}});
  EXPECT_EQ(r.rows.size(), 1u);
  return r.rows[0].verdict;
}

TEST(GateCompare, WorseByMoreThanTheToleranceFailsWithinPasses) {
  const GateBaseline higher = OneMetricBaseline(0.90, 0.02, true);
  EXPECT_EQ(VerdictFor(higher, 0.90), GateVerdict::kOk);
  EXPECT_EQ(VerdictFor(higher, 0.885), GateVerdict::kOk);     // 0.015 worse
  EXPECT_EQ(VerdictFor(higher, 0.87), GateVerdict::kWorse);   // 0.03 worse
  EXPECT_EQ(VerdictFor(higher, 0.93), GateVerdict::kBetter);  // 0.03 better
  EXPECT_EQ(VerdictFor(higher, kNaN), GateVerdict::kMissing);
  const GateBaseline lower = OneMetricBaseline(2.0, 0.5, false);  // an error
  EXPECT_EQ(VerdictFor(lower, 2.4), GateVerdict::kOk);
  EXPECT_EQ(VerdictFor(lower, 2.6), GateVerdict::kWorse);
  EXPECT_EQ(VerdictFor(lower, 1.4), GateVerdict::kBetter);
  EXPECT_EQ(VerdictFor(OneMetricBaseline(kNaN, 0.5, true), kNaN), GateVerdict::kOk);
  EXPECT_EQ(VerdictFor(OneMetricBaseline(kNaN, 0.5, true), 0.5), GateVerdict::kNew);

  const GateResult r = CompareWithBaseline(higher, {{"ball_f1", "home", 0.5, true}});
  EXPECT_TRUE(r.Failed());
  ASSERT_EQ(r.Failures().size(), 1u);
  EXPECT_EQ(r.Failures()[0]->metric, "ball_f1");
  EXPECT_FALSE(CompareWithBaseline(higher, {{"ball_f1", "home", 0.95, true}}).Failed());
  // A metric absent now is missing; a metric absent from the baseline is new.
  const GateResult moved = CompareWithBaseline(higher, {{"ball_f1", "away", 0.9, true}});
  ASSERT_EQ(moved.rows.size(), 2u);
  EXPECT_EQ(moved.rows[0].verdict, GateVerdict::kMissing);
  EXPECT_EQ(moved.rows[1].verdict, GateVerdict::kNew);
}

TEST(GateBaseline, RoundTripsAndKeepsTolerancesOnUpdate) {
  const std::vector<GateMetric> m = GateMetricsFromSummary(HandMadeSummary());
  GateBaseline first = MakeGateBaseline(m, "set.json", nullptr);
  EXPECT_DOUBLE_EQ(first.entries[0].tolerance, DefaultGateTolerance("ball_precision"));
  first.entries[0].tolerance = 0.123;
  const GateBaseline read = GateBaselineFromJson(first.ToJson(), "b.json");
  ASSERT_EQ(read.entries.size(), m.size());
  EXPECT_DOUBLE_EQ(read.entries[0].tolerance, 0.123);
  EXPECT_TRUE(std::isnan(read.entries.back().metric.value));  // null in the file
  const GateBaseline updated = MakeGateBaseline(m, "set.json", &read);
  EXPECT_DOUBLE_EQ(updated.entries[0].tolerance, 0.123);
  EXPECT_FALSE(CompareWithBaseline(read, m).Failed());
}

TEST(GateBaseline, BadFilesNameTheField) {
  nlohmann::json doc =
      MakeGateBaseline(GateMetricsFromSummary(HandMadeSummary()), "s", nullptr).ToJson();
  doc["metrics"][1]["tolerance"] = -1;
  try {
    GateBaselineFromJson(doc, "b.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "b.json:/metrics/1/tolerance");
  }
  doc["metrics"][1]["tolerance"] = 0.1;
  doc["metrics"][2] = doc["metrics"][1];
  EXPECT_THROW(GateBaselineFromJson(doc, "b.json"), InputError);  // listed twice
  doc = nlohmann::json{{"format", "legotracker.scores/1"}};
  EXPECT_THROW(GateBaselineFromJson(doc, "b.json"), InputError);
}

TEST(GateJunit, OneTestcasePerMetricAndAFailureForEachWorse) {
  GateBaseline b;
  b.entries.push_back({{"ball_f1", "home & away", 0.9, true}, 0.01});
  b.entries.push_back({{"ball_recall", "home & away", 0.9, true}, 0.01});
  const GateResult r = CompareWithBaseline(
      b, {{"ball_f1", "home & away", 0.5, true}, {"ball_recall", "home & away", 0.9, true}});
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(GateResultToJunit(r, "ci <set>").c_str()));
  const pugi::xml_node suite = doc.child("testsuites").child("testsuite");
  EXPECT_STREQ(suite.attribute("name").value(), "ci <set>");
  EXPECT_EQ(suite.attribute("tests").as_int(), 2);
  EXPECT_EQ(suite.attribute("failures").as_int(), 1);
  int cases = 0, failures = 0;
  for (const pugi::xml_node tc : suite.children("testcase")) {
    ++cases;
    EXPECT_STREQ(tc.attribute("classname").value(), "home & away");
    if (tc.child("failure")) {
      ++failures;
      EXPECT_STREQ(tc.attribute("name").value(), "ball_f1");
    }
  }
  EXPECT_EQ(cases, 2);
  EXPECT_EQ(failures, 1);
}

}  // namespace
}  // namespace lego
