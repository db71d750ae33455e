#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>

#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "eval/regress/regression_gate.h"
#include "eval/sets/render_cache.h"
#include "eval/sets/scene_set.h"
#include "eval/sets/set_scoring.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/output_stage.h"

namespace lego::cli {

namespace {

// --out: per play scores.json and timings.json, and the set's summary and
// metrics, all staged and moved into place together.
void WriteRegressOutputs(const std::string& out_dir, const std::vector<ScoredPlay>& plays,
                         const ScoreSummary& summary, const std::vector<GateMetric>& metrics) {
  FileSetStage stage;
  const std::filesystem::path dir(out_dir);
  for (const ScoredPlay& p : plays) {
    WriteJsonFileAtomic(stage.Path((dir / p.name / "scores.json").string()), p.scores);
    WriteJsonFileAtomic(stage.Path((dir / p.name / "timings.json").string()),
                        {{"render_key", p.render_key}, {"blocks", p.timings}});
  }
  WriteJsonFileAtomic(stage.Path((dir / "summary.json").string()), summary.ToJson());
  nlohmann::json m = nlohmann::json::array();
  for (const GateMetric& g : metrics) {
    m.push_back({{"metric", g.metric},
                 {"block", g.block},
                 {"value", std::isfinite(g.value) ? nlohmann::json(g.value) : nullptr}});
  }
  WriteJsonFileAtomic(stage.Path((dir / "metrics.json").string()),
                      {{"format", "legotracker.regress_metrics/1"}, {"metrics", m}});
  stage.Commit();
}

}  // namespace

Action AddRegressVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "regress",
      "The regression gate: track and score every play of a scene set (rendering only what\n"
      "the cache lacks), compare every metric (ball precision/recall/F1, release and event\n"
      "frame errors, speed errors, right person, bat and glove shares) with the baseline, and\n"
      "exit 1 with a table (metric, block, baseline, now, tolerance, verdict) when any is\n"
      "worse than its tolerance or has vanished; 0 otherwise. --update writes the baseline\n"
      "instead (keeping the tolerances it already has). Tracker options: the defaults\n"
      "(camera-aware), each scene's \"tracker_options\", then --tracker-options.");
  auto set_file = std::make_shared<std::string>();
  auto baseline_file = std::make_shared<std::string>();
  auto options_file = std::make_shared<std::string>();
  auto cache = std::make_shared<std::string>();
  auto junit = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto update = std::make_shared<bool>(false);
  auto all = std::make_shared<bool>(false);
  auto common = std::make_shared<CommonOptions>();
  cmd->add_option("set", *set_file, "Scene set file (legotracker.scene_set/1)")->required();
  cmd->add_option("--baseline", *baseline_file, "Baseline (legotracker.regress_baseline/1)")
      ->required();
  cmd->add_option("--tracker-options", *options_file,
                  "Tracker options JSON over each scene's (legotracker.tracker_options/1)");
  auto profile = std::make_shared<std::string>();
  AddTrackerProfileOption(*cmd, *profile);
  cmd->add_option("--cache", *cache, "Render cache folder (default: see `set --help`)");
  cmd->add_option("--junit", *junit, "Also write the comparison as JUnit XML");
  cmd->add_option("-o,--out", *out,
                  "Also write per play scores.json and timings.json, summary.json and "
                  "metrics.json here");
  cmd->add_flag("--update", *update, "Write the baseline from this run instead of comparing");
  cmd->add_flag("--all", *all, "Print every metric, not only those that are not ok");
  AddCommonOptions(*cmd, *common);
  return [=] {
    ApplyThreadLimit(common->threads);
    SetScoringOptions options;
    options.cache_dir = RenderCacheDir(*cache);
    options.threads = common->threads;
    // Bad option keys fail here, before any rendering.
    options.overlays = LoadTrackerOptions({}, "", *options_file, *profile).overlays;
    if (!profile->empty()) options.profile = *profile;
    const SceneSet set = LoadSceneSet(*set_file);
    GateBaseline previous;
    const bool have_previous = std::filesystem::exists(*baseline_file);
    if (!*update || have_previous) previous = ReadGateBaseline(*baseline_file);

    const std::vector<ScoredPlay> plays = ScoreSceneSet(set, options);
    const ScoreSummary summary = SummarizeScoredPlays(plays);
    const std::vector<GateMetric> metrics = GateMetricsFromSummary(summary);
    if (!out->empty()) WriteRegressOutputs(*out, plays, summary, metrics);
    if (*update) {
      const GateBaseline baseline =
          MakeGateBaseline(metrics, *set_file, have_previous ? &previous : nullptr);
      WriteJsonFileAtomic(*baseline_file, baseline.ToJson());
      std::printf("%s", FormatGateResult(CompareWithBaseline(baseline, metrics), true).c_str());
      std::printf("wrote %s (%zu metrics over %zu plays)\n", baseline_file->c_str(),
                  baseline.entries.size(), plays.size());
      return;
    }
    const GateResult result = CompareWithBaseline(previous, metrics);
    if (!junit->empty()) {
      FileSetStage stage;
      const std::string temp = stage.Path(*junit);
      std::ofstream(temp) << GateResultToJunit(result, "legotracker.regress " + *set_file);
      stage.Commit();
    }
    std::printf("%s", FormatGateResult(result, *all).c_str());
    if (result.Failed()) {
      std::string names;
      for (const GateRow* r : result.Failures()) {
        names += (names.empty() ? "" : ", ") + r->metric + " (" + r->block + ")";
      }
      throw GateFailed(fmt::format("regress: {} metrics worse than the baseline {}: {}",
                                   result.Failures().size(), *baseline_file, names));
    }
  };
}

}  // namespace lego::cli
