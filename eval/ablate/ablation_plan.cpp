#include "eval/ablate/ablation_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "eval/embedded_ablation.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/pipeline/tracker_options.h"
#include "tracker/pipeline/tracker_profiles.h"

namespace lego {

AblationPlan AblationPlanFromJson(const nlohmann::json& doc, const std::string& file) {
  const JsonView root(doc, file);
  if (!doc.is_object()) root.Fail("", "expected a JSON object (legotracker.ablation/1)");
  root.RequireFormat("legotracker.ablation/1");
  const JsonView list = root.Array("variants");
  if (list.Size() == 0) root.Fail("variants", "expected at least one variant");
  AblationPlan plan;
  std::set<std::string> names;
  for (size_t i = 0; i < list.Size(); ++i) {
    const JsonView v = list.Element(i);
    v.RequireOnlyKeys({"name", "profile", "options", "paper", "ours"});
    if (!v.value().is_object()) v.Fail("", "expected an object {name, profile, options}");
    AblationVariant out;
    out.name = v.String("name");
    if (out.name.empty()) v.Fail("name", "expected a non-empty name");
    if (!names.insert(out.name).second) v.Fail("name", "\"" + out.name + "\" is used twice");
    if (v.Has("profile")) out.profile = v.String("profile");
    if (v.Has("options")) out.options = v.Object("options").value();
    if (v.Has("paper")) out.paper = v.String("paper");
    if (v.Has("ours")) out.ours = v.String("ours");
    // Unknown profiles and bad options fail now, naming the variant.
    const TrackerOptions start = TrackerProfileOptions(out.profile, v.Where("profile"));
    TrackerOptionsFromJson(out.options, v.Where("options"), start);
    plan.variants.push_back(out);
  }
  return plan;
}

AblationPlan DefaultAblationPlan() {
  const std::string name = "scenes/profiles/ablation.json (compiled in)";
  return AblationPlanFromJson(ParseJsonText(kEmbeddedAblationPlan, name), name);
}

std::vector<AblationColumn> AblationColumns() {
  return {{"ball_precision", "ball P"},
          {"ball_recall", "ball R"},
          {"ball_f1", "ball F1"},
          {"release_frame_within_share", "release ±1"},
          {"plane_release_speed_error_mph_mean_abs", "plane mph err"},
          {"pitcher_right_person", "pitcher right"},
          {"batter_right_person", "batter right"},
          {"first_movement_within_share", "first mvmt"},
          {"batter_leg_lift_within_share", "leg lift"},
          {"batter_foot_down_within_share", "foot down"},
          {"batter_first_step_within_share", "first step"},
          {"bat_tip_and_base_within_10px", "bat"}};
}

namespace {

const GateMetric* Find(const std::vector<GateMetric>& metrics, const std::string& metric,
                       const std::string& block) {
  for (const GateMetric& m : metrics) {
    if (m.metric == metric && m.block == block) return &m;
  }
  return nullptr;
}

std::string Cell(const GateMetric* m) {
  if (!m || !std::isfinite(m->value)) return "–";
  return fmt::format("{:.3f}", m->value);
}

std::vector<std::string> BlocksInOrder(const std::vector<AblationResult>& results) {
  std::vector<std::string> blocks;
  for (const AblationResult& r : results) {
    for (const GateMetric& m : r.metrics) {
      if (m.block == "multi_block") continue;
      if (std::find(blocks.begin(), blocks.end(), m.block) == blocks.end()) {
        blocks.push_back(m.block);
      }
    }
  }
  return blocks;
}

}  // namespace

std::string FormatAblationTables(const std::vector<AblationResult>& results) {
  const std::vector<AblationColumn> columns = AblationColumns();
  std::string out;
  for (const std::string& block : BlocksInOrder(results)) {
    out += fmt::format("block {}\n\n| variant |", block);
    for (const AblationColumn& c : columns) out += " " + c.header + " |";
    out += " 3D mph err |\n|---|";
    for (size_t i = 0; i <= columns.size(); ++i) out += "---|";
    out += "\n";
    for (const AblationResult& r : results) {
      out += "| " + r.variant + " |";
      for (const AblationColumn& c : columns)
        out += " " + Cell(Find(r.metrics, c.metric, block)) + " |";
      out += " " + Cell(Find(r.metrics, "multi_release_speed_error_mph_mean_abs", "multi_block")) +
             " |\n";
    }
    out += "\n";
  }
  return out;
}

nlohmann::json AblationResultsToJson(const std::vector<AblationResult>& results) {
  const std::vector<AblationColumn> columns = AblationColumns();
  nlohmann::json variants = nlohmann::json::array();
  for (const AblationResult& r : results) {
    nlohmann::json blocks = nlohmann::json::object();
    for (const std::string& block : BlocksInOrder({r})) {
      nlohmann::json b = nlohmann::json::object();
      for (const AblationColumn& c : columns) {
        const GateMetric* m = Find(r.metrics, c.metric, block);
        b[c.metric] = m && std::isfinite(m->value) ? nlohmann::json(m->value) : nullptr;
      }
      blocks[block] = b;
    }
    const GateMetric* multi =
        Find(r.metrics, "multi_release_speed_error_mph_mean_abs", "multi_block");
    variants.push_back(
        {{"variant", r.variant},
         {"blocks", blocks},
         {"multi_release_speed_error_mph_mean_abs",
          multi && std::isfinite(multi->value) ? nlohmann::json(multi->value) : nullptr}});
  }
  return {{"format", "legotracker.ablation_result/1"}, {"variants", variants}};
}

}  // namespace lego
