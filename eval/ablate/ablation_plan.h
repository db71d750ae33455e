#pragma once

// An ablation: tracker variants scored on the same cached plays, one table of
// module scores per variant ("legotracker.ablation/1"). The shipped plan
// (scenes/profiles/ablation.json, compiled in) holds the paper profile, the
// default profile, and the default with each of its deviations from the
// paper turned back to the paper's behaviour, one at a time.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/regress/regression_gate.h"

namespace lego {

struct AblationVariant {
  std::string name;
  std::string profile = "default";                    // tracker/pipeline/tracker_profiles.h
  nlohmann::json options = nlohmann::json::object();  // over the profile
  std::string paper, ours;  // what the paper does, what we do (for the docs' table)
};

struct AblationPlan {
  std::vector<AblationVariant> variants;
};

// Throws InputError naming `file` and the JSON path: a wrong format, an
// empty or duplicate name, an unknown profile, options that do not parse.
AblationPlan AblationPlanFromJson(const nlohmann::json& doc, const std::string& file);
// The shipped plan.
AblationPlan DefaultAblationPlan();

// The metrics an ablation table shows, in column order, with their headers.
struct AblationColumn {
  std::string metric;  // a GateMetric name
  std::string header;
};
std::vector<AblationColumn> AblationColumns();

// One variant's scores: GateMetricsFromSummary of its run.
struct AblationResult {
  std::string variant;
  std::vector<GateMetric> metrics;
};

// A markdown table per block (rows: variants, columns: AblationColumns, the
// multi-block speed error last), blocks in order of first appearance; a
// metric a variant could not measure is "–".
std::string FormatAblationTables(const std::vector<AblationResult>& results);

// results as "legotracker.ablation_result/1": per variant, per block, every
// metric of AblationColumns (null when not measured).
nlohmann::json AblationResultsToJson(const std::vector<AblationResult>& results);

}  // namespace lego
