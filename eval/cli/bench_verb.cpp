#include <cstdio>

#include "eval/bench/render_bench.h"
#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"

namespace lego::cli {

Action AddBenchVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "bench",
      "Measure the renderer: frames per second of the fast path (cached background,\n"
      "ray-cast mover boxes) and of the brute-force reference on the same frames of one\n"
      "block, their ratio, and how far the two images differ. Without SCENE the embedded\n"
      "default scene is used (960x540 with players); the block is re-timed to --fps.");
  auto scene_path = std::make_shared<std::string>();
  auto options = std::make_shared<RenderBenchOptions>();
  auto common = std::make_shared<CommonOptions>();
  cmd->add_option("scene", *scene_path, "Scene file (legotracker.scene/1); default: embedded");
  cmd->add_option("--block", options->block, "Camera block to render (default: the first)");
  cmd->add_option("--fps", options->fps, "Frame rate of the block, 0 = its own")
      ->capture_default_str();
  cmd->add_option("--frames", options->fast_frames, "Frames rendered by the fast path")
      ->capture_default_str();
  cmd->add_option("--reference-frames", options->reference_frames,
                  "Frames rendered by brute force (about 1 s each at 960x540)")
      ->capture_default_str();
  cmd->add_option("--lead", options->lead_s, "Start this many seconds before the release")
      ->capture_default_str();
  AddCommonOptions(*cmd, *common);
  return [=] {
    Scene scene = LoadSceneOrDefault(*scene_path);
    ApplyCommonOptions(*common, &scene);
    std::fputs(FormatRenderBench(RunRenderBench(scene, *options)).c_str(), stdout);
  };
}

}  // namespace lego::cli
