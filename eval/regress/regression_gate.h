#pragma once

// The regression gate: the metrics of a scored scene set, compared one by one
// with a committed baseline ("legotracker.regress_baseline/1"), each within
// its own tolerance. What `legotracker regress` prints, exits with, and
// writes as JUnit XML.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/scoring/score_summary.h"

namespace lego {

// One number of a set's summary. `block` is a camera block's name, or
// "multi_block" for the 3D fit.
struct GateMetric {
  std::string metric;
  std::string block;
  double value = 0;  // NaN when the set has nothing to measure it on
  bool higher_is_better = true;
};

// The gate's metrics, from the summary `evaluate` also prints, per block:
// ball_precision, ball_recall, ball_f1 (pooled over frames); per event
// <event>_within_share (plays within its frame tolerance) and
// <event>_mean_abs_error_frames; every pooled share of the summary
// (<role>_right_person, bat_tip_and_base_within, glove_within_10px, ...;
// lower is better for wrong_person, missing and found_while_out_of_view);
// the mean |error| of every continuous value (plane_release_speed_error_mph,
// swaps, joint errors); and for the 3D fit multi_release_speed_error_mph and
// multi_start_speed_error_mph. In a fixed order (block, then metric).
std::vector<GateMetric> GateMetricsFromSummary(const ScoreSummary& summary);

// The tolerance a new baseline gives a metric: 0.01 for ball precision,
// recall and F1 (pooled over hundreds of frames), 0.1 for an event's share
// within tolerance (one play of a 12-play set moves it by 0.083), 0.02 for
// other shares, 1 frame for frame errors, 0.3 mph for speed errors, 0.5 for
// other values.
double DefaultGateTolerance(const std::string& metric);

struct BaselineEntry {
  GateMetric metric;
  double tolerance = 0;
};

struct GateBaseline {
  std::string set;  // the set file it was made from (informative)
  std::vector<BaselineEntry> entries;
  nlohmann::json ToJson() const;
};

// Throws InputError naming the file and JSON path.
GateBaseline GateBaselineFromJson(const nlohmann::json& doc, const std::string& file);
GateBaseline ReadGateBaseline(const std::string& path);

// A baseline of `now`, keeping the tolerance of every metric that `previous`
// (may be null) already has, else DefaultGateTolerance.
GateBaseline MakeGateBaseline(const std::vector<GateMetric>& now, const std::string& set,
                              const GateBaseline* previous);

enum class GateVerdict {
  kOk,       // within tolerance (or both NaN)
  kBetter,   // better than the baseline by more than the tolerance
  kWorse,    // worse by more than the tolerance: fails
  kMissing,  // in the baseline, NaN or absent now: fails
  kNew,      // not in the baseline: informative
};
const char* GateVerdictName(GateVerdict verdict);

struct GateRow {
  std::string metric, block;
  double baseline = 0, now = 0, tolerance = 0;  // NaN where absent
  GateVerdict verdict = GateVerdict::kOk;
};

struct GateResult {
  std::vector<GateRow> rows;  // the baseline's order, then new metrics
  bool Failed() const;
  std::vector<const GateRow*> Failures() const;
};

GateResult CompareWithBaseline(const GateBaseline& baseline, const std::vector<GateMetric>& now);

// Table for the terminal: metric, block, baseline, now, tolerance, verdict;
// with `all` false only the rows that are not ok.
std::string FormatGateResult(const GateResult& result, bool all);

// JUnit XML: one testsuite `suite`, one testcase per metric (classname the
// block), a <failure> for worse and missing metrics.
std::string GateResultToJunit(const GateResult& result, const std::string& suite);

}  // namespace lego
