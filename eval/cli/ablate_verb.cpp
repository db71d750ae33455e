#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>

#include "eval/ablate/ablation_plan.h"
#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "eval/regress/regression_gate.h"
#include "eval/sets/render_cache.h"
#include "eval/sets/scene_set.h"
#include "eval/sets/set_scoring.h"
#include "tracker/core/decoded_video_cache.h"
#include "tracker/core/elapsed.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/output_stage.h"

namespace lego::cli {

Action AddAblateVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "ablate",
      "Score tracker variants on the same cached plays of a scene set and print one table of\n"
      "module scores per block (rows: variants). The shipped plan (scenes/profiles/\n"
      "ablation.json) holds the paper profile, the default profile, and the default with\n"
      "each deviation from the paper turned back to the paper's behaviour, one at a time.\n"
      "Renders only what the cache lacks; decodes each video once for all variants.");
  auto set_file = std::make_shared<std::string>();
  auto plan_file = std::make_shared<std::string>();
  auto only = std::make_shared<std::vector<std::string>>();
  auto cache = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto tolerance_args = std::make_shared<std::vector<std::string>>();
  auto common = std::make_shared<CommonOptions>();
  cmd->add_option("set", *set_file, "Scene set file (legotracker.scene_set/1)")->required();
  cmd->add_option("--plan", *plan_file,
                  "Variants (legotracker.ablation/1); default: the shipped plan");
  cmd->add_option("--variant", *only, "Run only these variants of the plan (repeatable)");
  cmd->add_option("--cache", *cache, "Render cache folder (default: see `set --help`)");
  cmd->add_option("--tolerance", *tolerance_args,
                  "EVENT=FRAMES or EVENT=SECONDSs, as for evaluate (repeatable)");
  cmd->add_option("-o,--out", *out,
                  "Also write ablation.json (legotracker.ablation_result/1) and ablation.md here");
  AddCommonOptions(*cmd, *common);
  return [=] {
    ApplyThreadLimit(common->threads);
    AblationPlan plan = plan_file->empty()
                            ? DefaultAblationPlan()
                            : AblationPlanFromJson(ReadJsonFile(*plan_file), *plan_file);
    if (!only->empty()) {
      AblationPlan chosen;
      for (const std::string& name : *only) {
        auto it = std::find_if(plan.variants.begin(), plan.variants.end(),
                               [&](const AblationVariant& v) { return v.name == name; });
        if (it == plan.variants.end()) {
          std::vector<std::string> names;
          for (const AblationVariant& v : plan.variants) names.push_back(v.name);
          throw InputError("--variant " + name,
                           "no such variant in the plan" + DidYouMean(name, names));
        }
        chosen.variants.push_back(*it);
      }
      plan = chosen;
    }
    const std::map<std::string, EventTolerance> tolerances =
        EventTolerancesFromArgs(*tolerance_args);
    const SceneSet set = LoadSceneSet(*set_file);
    DecodedVideoCache decoded;
    std::vector<AblationResult> results;
    const auto t0 = std::chrono::steady_clock::now();
    for (size_t i = 0; i < plan.variants.size(); ++i) {
      const AblationVariant& v = plan.variants[i];
      SetScoringOptions options;
      options.cache_dir = RenderCacheDir(*cache);
      options.threads = common->threads;
      options.decoded_videos = &decoded;
      options.profile = v.profile;
      options.overlays.push_back(
          {v.options, (plan_file->empty() ? std::string("ablation plan") : *plan_file) +
                          " variant " + v.name});
      const std::vector<ScoredPlay> plays = ScoreSceneSet(set, options);
      results.push_back({v.name, GateMetricsFromSummary(SummarizeScoredPlays(plays, tolerances))});
      const double s = SecondsSince(t0);
      spdlog::info(
          "ablate: variant {}/{} ({}) done, {:.0f} s elapsed, ETA {:.0f} s", i + 1,
          plan.variants.size(), v.name, s,
          s / static_cast<double>(i + 1) * static_cast<double>(plan.variants.size() - i - 1));
    }
    const std::string table = FormatAblationTables(results);
    std::printf("%s", table.c_str());
    if (!out->empty()) {
      FileSetStage stage;
      const std::filesystem::path dir(*out);
      nlohmann::json doc = AblationResultsToJson(results);
      doc["set"] = *set_file;
      WriteJsonFileAtomic(stage.Path((dir / "ablation.json").string()), doc);
      WriteTextFileAtomic(stage.Path((dir / "ablation.md").string()), table);
      stage.Commit();
      std::printf("wrote %s/ablation.json, ablation.md\n", out->c_str());
    }
  };
}

}  // namespace lego::cli
