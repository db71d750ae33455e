#include <spdlog/spdlog.h>

#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "sim/render/render_job.h"

namespace lego::cli {

Action AddRenderVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "render",
      "Render a scene: one MP4 per camera block, truth.json (ball, events) and cameras.json\n"
      "(what a calibrated rig knows). Without SCENE the embedded default scene is used.");
  auto scene_path = std::make_shared<std::string>();
  auto out_dir = std::make_shared<std::string>();
  auto common = std::make_shared<CommonOptions>();
  auto reference = std::make_shared<bool>(false);
  cmd->add_option("scene", *scene_path, "Scene file (legotracker.scene/1); default: embedded");
  auto aux = std::make_shared<bool>(false);
  cmd->add_option("-o,--out", *out_dir, "Output directory")->required();
  cmd->add_flag("--reference", *reference,
                "Brute force: every pixel casts every sample (no cached background, no\n"
                "adaptive time sampling); ~50x slower, to check the fast path");
  cmd->add_flag("--aux", *aux,
                "Also write <block>/aux_NNNNNN.exr per frame: depth along the ray, instance id, "
                "ball coverage (same as render.aux in the scene)");
  AddCommonOptions(*cmd, *common);
  return [=] {
    Scene scene = LoadSceneOrDefault(*scene_path);
    ApplyCommonOptions(*common, &scene);
    if (*aux) scene.aux_frames = true;
    const RenderJobResult r = RunRenderJob(scene, *out_dir, *reference);
    std::printf("rendered %d frames in %.1f s (render %.1f ms/frame)\n", r.frames_rendered,
                r.total_seconds, 1000.0 * r.render_seconds / std::max(1, r.frames_rendered));
    for (const auto& v : r.video_files) std::printf("  %s\n", v.c_str());
    std::printf("  %s\n  %s\n", r.truth_file.c_str(), r.cameras_file.c_str());
  };
}

}  // namespace lego::cli
