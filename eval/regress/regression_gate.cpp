#include "eval/regress/regression_gate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <pugixml.hpp>
#include <sstream>

#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"

namespace lego {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool LowerShareIsBetter(const std::string& name) {
  return EndsWith(name, "wrong_person") || EndsWith(name, "missing") ||
         EndsWith(name, "found_while_out_of_view");
}

const CountSummary* FindCount(const BlockSummary& b, const std::string& name) {
  for (const CountSummary& c : b.counts) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

}  // namespace

std::vector<GateMetric> GateMetricsFromSummary(const ScoreSummary& summary) {
  std::vector<GateMetric> out;
  for (const BlockSummary& b : summary.blocks) {
    const CountSummary* recall = FindCount(b, "ball_true_positives_per_positive");
    const CountSummary* precision = FindCount(b, "ball_true_positives_per_detection");
    const double r = recall ? recall->Share() : kNaN;
    const double p = precision ? precision->Share() : kNaN;
    // No detection at all: precision is undefined, but F1 is 0 when there
    // was a ball to find.
    const double f1 = (recall && recall->total > 0 && precision && precision->count == 0)
                          ? 0.0
                          : 2 * p * r / (p + r);
    out.push_back({"ball_precision", b.name, p, true});
    out.push_back({"ball_recall", b.name, r, true});
    out.push_back({"ball_f1", b.name, f1, true});
    for (const EventSummary& e : b.events) {
      out.push_back({e.name + "_within_share", b.name, e.ShareWithin(), true});
      out.push_back({e.name + "_mean_abs_error_frames", b.name,
                     e.estimated > 0 ? e.mean_abs_error_frames : kNaN, false});
    }
    for (const CountSummary& c : b.counts) {
      if (&c == recall || &c == precision) continue;
      out.push_back({c.name, b.name, c.Share(), !LowerShareIsBetter(c.name)});
    }
    for (const ValueSummary& v : b.values) {
      out.push_back({v.name + "_mean_abs", b.name, v.mean_abs, false});
    }
  }
  out.push_back({"multi_release_speed_error_mph_mean_abs", "multi_block",
                 summary.multi_release_speed_error_mph.mean_abs, false});
  out.push_back({"multi_start_speed_error_mph_mean_abs", "multi_block",
                 summary.multi_start_speed_error_mph.mean_abs, false});
  // Clocks, plate location, extension and spin: RMS, lower is better; only
  // those the set has (a set without unsynchronised blocks has no clocks).
  for (const ValueSummary& v : summary.multi_values) {
    if (v.plays > 0) out.push_back({"multi_" + v.name + "_rms", "multi_block", v.rms, false});
  }
  return out;
}

double DefaultGateTolerance(const std::string& metric) {
  if (metric.rfind("ball_", 0) == 0 &&
      (metric == "ball_precision" || metric == "ball_recall" || metric == "ball_f1")) {
    return 0.01;
  }
  if (EndsWith(metric, "_within_share")) return 0.1;
  // The multi-block pitch values (RMS): a fiftieth of a frame, a quarter
  // inch, half a foot of extension, 5 % of spin, 3 degrees of axis.
  if (metric == "multi_clock_offset_error_frames_rms") return 0.02;
  if (EndsWith(metric, "_in_rms")) return 0.25;
  if (EndsWith(metric, "_ft_rms")) return 0.5;
  if (EndsWith(metric, "_pct_rms")) return 5.0;
  if (EndsWith(metric, "_deg_rms")) return 3.0;
  if (EndsWith(metric, "_frames")) return 1.0;
  if (metric.find("speed_error_mph") != std::string::npos) return 0.3;
  if (EndsWith(metric, "_mean_abs")) return 0.5;
  return 0.02;  // pooled shares
}

nlohmann::json GateBaseline::ToJson() const {
  nlohmann::json metrics = nlohmann::json::array();
  for (const BaselineEntry& e : entries) {
    metrics.push_back({{"metric", e.metric.metric},
                       {"block", e.metric.block},
                       {"value", NumberOrNull(e.metric.value)},
                       {"tolerance", e.tolerance},
                       {"better", e.metric.higher_is_better ? "higher" : "lower"}});
  }
  return {{"format", "legotracker.regress_baseline/1"}, {"set", set}, {"metrics", metrics}};
}

GateBaseline GateBaselineFromJson(const nlohmann::json& doc, const std::string& file) {
  const JsonView root(doc, file);
  if (!doc.is_object()) root.Fail("", "expected a JSON object (legotracker.regress_baseline/1)");
  root.RequireFormat("legotracker.regress_baseline/1");
  root.RequireOnlyKeys({"format", "set", "metrics"});
  GateBaseline baseline;
  baseline.set = root.String("set", "");
  const JsonView metrics = root.Array("metrics");
  std::map<std::pair<std::string, std::string>, size_t> seen;
  for (size_t i = 0; i < metrics.Size(); ++i) {
    const JsonView m = metrics.Element(i);
    m.RequireOnlyKeys({"metric", "block", "value", "tolerance", "better"});
    BaselineEntry e;
    e.metric.metric = m.String("metric");
    e.metric.block = m.String("block");
    const nlohmann::json& value = m.value().contains("value") ? m.value()["value"] : nullptr;
    if (value.is_null()) {
      e.metric.value = kNaN;
    } else {
      e.metric.value = m.Double("value");
    }
    e.tolerance = m.NonNegativeDouble("tolerance");
    const std::string better = m.String("better");
    if (better != "higher" && better != "lower") {
      m.Fail("better", "expected \"higher\" or \"lower\", got \"" + better + "\"");
    }
    e.metric.higher_is_better = better == "higher";
    const auto key = std::make_pair(e.metric.metric, e.metric.block);
    if (!seen.emplace(key, i).second) {
      m.Fail("metric", fmt::format("metric \"{}\" of block \"{}\" is listed twice (also at "
                                   "/metrics/{})",
                                   key.first, key.second, seen[key]));
    }
    baseline.entries.push_back(e);
  }
  return baseline;
}

GateBaseline ReadGateBaseline(const std::string& path) {
  return GateBaselineFromJson(ReadJsonFile(path), path);
}

GateBaseline MakeGateBaseline(const std::vector<GateMetric>& now, const std::string& set,
                              const GateBaseline* previous) {
  GateBaseline out;
  out.set = set;
  for (const GateMetric& m : now) {
    double tolerance = DefaultGateTolerance(m.metric);
    if (previous) {
      for (const BaselineEntry& e : previous->entries) {
        if (e.metric.metric == m.metric && e.metric.block == m.block) tolerance = e.tolerance;
      }
    }
    out.entries.push_back({m, tolerance});
  }
  return out;
}

const char* GateVerdictName(GateVerdict verdict) {
  switch (verdict) {
    case GateVerdict::kOk:
      return "ok";
    case GateVerdict::kBetter:
      return "better";
    case GateVerdict::kWorse:
      return "WORSE";
    case GateVerdict::kMissing:
      return "MISSING";
    case GateVerdict::kNew:
      return "new";
  }
  return "?";
}

bool GateResult::Failed() const { return !Failures().empty(); }

std::vector<const GateRow*> GateResult::Failures() const {
  std::vector<const GateRow*> out;
  for (const GateRow& r : rows) {
    if (r.verdict == GateVerdict::kWorse || r.verdict == GateVerdict::kMissing) out.push_back(&r);
  }
  return out;
}

GateResult CompareWithBaseline(const GateBaseline& baseline, const std::vector<GateMetric>& now) {
  std::map<std::pair<std::string, std::string>, const GateMetric*> current;
  for (const GateMetric& m : now) current[{m.metric, m.block}] = &m;
  GateResult result;
  std::map<std::pair<std::string, std::string>, bool> in_baseline;
  for (const BaselineEntry& e : baseline.entries) {
    GateRow row;
    row.metric = e.metric.metric;
    row.block = e.metric.block;
    row.baseline = e.metric.value;
    row.tolerance = e.tolerance;
    in_baseline[{row.metric, row.block}] = true;
    const auto it = current.find({row.metric, row.block});
    row.now = it == current.end() ? kNaN : it->second->value;
    const bool had = std::isfinite(row.baseline), has = std::isfinite(row.now);
    if (!had && !has) {
      row.verdict = GateVerdict::kOk;
    } else if (had && !has) {
      row.verdict = GateVerdict::kMissing;
    } else if (!had) {
      row.verdict = GateVerdict::kNew;
    } else {
      // Positive: better than the baseline.
      const double gain =
          e.metric.higher_is_better ? row.now - row.baseline : row.baseline - row.now;
      row.verdict = gain < -e.tolerance  ? GateVerdict::kWorse
                    : gain > e.tolerance ? GateVerdict::kBetter
                                         : GateVerdict::kOk;
    }
    result.rows.push_back(row);
  }
  for (const GateMetric& m : now) {
    if (in_baseline.count({m.metric, m.block})) continue;
    result.rows.push_back({m.metric, m.block, kNaN, m.value, kNaN, GateVerdict::kNew});
  }
  return result;
}

namespace {

std::string Cell(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "-"; }

}  // namespace

std::string FormatGateResult(const GateResult& result, bool all) {
  // Columns as wide as their longest entry, so long metric names line up.
  size_t metric_w = 6, block_w = 5;
  for (const GateRow& r : result.rows) {
    metric_w = std::max(metric_w, r.metric.size());
    block_w = std::max(block_w, r.block.size());
  }
  std::string out = fmt::format("{:<{}} {:<{}} {:>10} {:>10} {:>9}  {}\n", "metric", metric_w,
                                "block", block_w, "baseline", "now", "tolerance", "verdict");
  int shown = 0;
  for (const GateRow& r : result.rows) {
    if (!all && r.verdict == GateVerdict::kOk) continue;
    out +=
        fmt::format("{:<{}} {:<{}} {:>10} {:>10} {:>9}  {}\n", r.metric, metric_w, r.block, block_w,
                    Cell(r.baseline), Cell(r.now), Cell(r.tolerance), GateVerdictName(r.verdict));
    ++shown;
  }
  const size_t failures = result.Failures().size();
  out += fmt::format("{} metrics, {} shown, {} failed: {}\n", result.rows.size(), shown, failures,
                     failures ? "REGRESSION" : "pass");
  return out;
}

std::string GateResultToJunit(const GateResult& result, const std::string& suite) {
  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  pugi::xml_node suites = doc.append_child("testsuites");
  pugi::xml_node ts = suites.append_child("testsuite");
  ts.append_attribute("name") = suite.c_str();
  ts.append_attribute("tests") = static_cast<unsigned>(result.rows.size());
  ts.append_attribute("failures") = static_cast<unsigned>(result.Failures().size());
  ts.append_attribute("errors") = 0;
  for (const GateRow& r : result.rows) {
    pugi::xml_node tc = ts.append_child("testcase");
    tc.append_attribute("classname") = r.block.c_str();
    tc.append_attribute("name") = r.metric.c_str();
    const std::string detail =
        fmt::format("baseline {}, now {}, tolerance {}: {}", Cell(r.baseline), Cell(r.now),
                    Cell(r.tolerance), GateVerdictName(r.verdict));
    if (r.verdict == GateVerdict::kWorse || r.verdict == GateVerdict::kMissing) {
      pugi::xml_node f = tc.append_child("failure");
      f.append_attribute("message") = detail.c_str();
      f.append_attribute("type") = GateVerdictName(r.verdict);
    } else {
      tc.append_child("system-out").text() = detail.c_str();
    }
  }
  std::ostringstream out;
  doc.save(out, "  ");
  return out.str();
}

}  // namespace lego
