#include <fmt/format.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "sim/scene/scene_sampling.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/output_stage.h"

namespace lego::cli {
namespace {

// scene_0007.json: at least four digits.
std::string SampledSceneName(int index) { return fmt::format("scene_{:04d}.json", index); }

}  // namespace

Action AddSampleVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "sample",
      "Expand a scene whose fields may be distributions ({\"uniform\": [a, b]},\n"
      "{\"normal\": [mu, sigma]} with optional \"min\"/\"max\", {\"choice\": [...]} with optional\n"
      "\"weights\") into COUNT concrete scenes DIR/scene_0000.json ... Each draw comes from its\n"
      "own stream keyed by (seed, scene index, the field's JSON path): the same SCENE and\n"
      "--seed give the same files, and adding a distribution leaves the other draws unchanged.\n"
      "Each concrete scene gets its own \"seed\" and a \"sampled_from\" record.\n"
      "Files are written together at the end; a failed run writes none.");
  auto scene_path = std::make_shared<std::string>();
  auto out_dir = std::make_shared<std::string>();
  auto count = std::make_shared<int>(0);
  auto seed = std::make_shared<int64_t>(0);
  cmd->add_option("scene", *scene_path, "Scene file (legotracker.scene/N) with distributions")
      ->required();
  cmd->add_option("-n,--count", *count, "Number of concrete scenes to write (>= 1)")->required();
  auto* seed_option = cmd->add_option(
      "-s,--seed", *seed, "Root seed of the sampling streams (>= 0); default: the scene's seed");
  cmd->add_option("-o,--out", *out_dir, "Output directory")->required();
  return [=] {
    if (*count < 1)
      throw InputError("--count", fmt::format("expected an integer >= 1, got {}", *count));
    const nlohmann::json scene = ReadJsonFile(*scene_path);
    const uint64_t root_seed =
        SamplingRootSeed(scene, *scene_path, seed_option->count() > 0, *seed);
    const bool has_distributions = ContainsDistribution(scene);
    // Index 0 first: it checks every node, so bad input fails before DIR is made.
    nlohmann::json concrete = SampleConcreteScene(scene, root_seed, 0, *scene_path);
    OutputStage stage(*out_dir);
    for (int i = 0; i < *count; ++i) {
      if (i > 0) concrete = SampleConcreteScene(scene, root_seed, i, *scene_path);
      if (ContainsDistribution(concrete)) {
        throw std::logic_error(fmt::format("sampled scene {} still has a distribution", i));
      }
      WriteJsonFileAtomic(stage.Path(SampledSceneName(i)), concrete);
    }
    stage.Commit();
    const std::string last = *count == 1 ? "" : " … " + SampledSceneName(*count - 1);
    std::printf("sampled %d scene%s from %s (seed %llu%s) into %s%s\n", *count,
                *count == 1 ? "" : "s", scene_path->c_str(),
                static_cast<unsigned long long>(root_seed),
                has_distributions ? "" : "; no distributions: copies that differ only in seed",
                stage.FinalPath(SampledSceneName(0)).c_str(), last.c_str());
  };
}

}  // namespace lego::cli
