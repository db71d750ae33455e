#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>

#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "eval/scoring/play_scores.h"
#include "eval/sets/scene_air_density.h"
#include "sim/render/render_job.h"
#include "tracker/core/json_reader.h"
#include "tracker/pipeline/track_job.h"

namespace lego::cli {

void PrintTrackTimings(const TrackResult& result);  // track_verb.cpp

Action AddRunVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run",
      "Render a scene, track it and score it (render + track + score in one go), then print\n"
      "the score table and per-stage timings. Without SCENE the embedded default is used.\n"
      "Tracker options: the defaults (the ball thresholds camera-aware per block), then the\n"
      "scene's \"tracker_options\", then --tracker-options.");
  auto scene_path = std::make_shared<std::string>();
  auto out_dir = std::make_shared<std::string>();
  auto options_file = std::make_shared<std::string>();
  auto common = std::make_shared<CommonOptions>();
  auto scoring = std::make_shared<BallScoringOptions>();
  cmd->add_option("scene", *scene_path, "Scene file (legotracker.scene/1); default: embedded");
  cmd->add_option("-o,--out", *out_dir, "Output directory")->required();
  cmd->add_option("--tracker-options", *options_file, "Tracker options JSON over the scene's");
  auto profile = std::make_shared<std::string>();
  AddTrackerProfileOption(*cmd, *profile);
  cmd->add_option("--max-distance-px", scoring->max_distance_px,
                  "Match distance to the true streak, px")
      ->capture_default_str();
  AddCommonOptions(*cmd, *common);
  return [=] {
    Scene scene = LoadSceneOrDefault(*scene_path);
    ApplyCommonOptions(*common, &scene);
    // The scene's weather gives the physical fit its air density, under the
    // scene's own tracker_options and the user's.
    nlohmann::json scene_options = AirDensityOverlay(scene);
    if (scene.tracker_options.is_object()) scene_options.merge_patch(scene.tracker_options);
    const TrackerOptionsSource options = LoadTrackerOptions(
        scene_options, scene.file + " (tracker_options)", *options_file, *profile);
    // Before the render: options that cannot track a block fail now, naming it.
    for (const Camera& cam : scene.blocks) {
      try {
        options.Resolve(&cam).CheckForBlock(cam.name, cam.fps);
      } catch (const InputError& e) {
        const std::string source =
            options_file->empty() ? scene.file + ":/tracker_options" : *options_file;
        throw InputError(source + " with " + e.where(),
                         std::string(e.what()).substr(e.where().size() + 2));
      }
    }

    const RenderJobResult render = RunRenderJob(scene, *out_dir);
    TrackJobInput input;
    input.videos = render.video_files;
    input.cameras_file = render.cameras_file;
    const TrackResult track = RunTrackJob(input, options);
    const std::string track_file = (std::filesystem::path(*out_dir) / "track.json").string();
    WriteJsonFileAtomic(track_file, TrackResultToJson(track));
    WritePitchesCsv(PitchesCsvPathBeside(track_file), PitchesCsvRows(track));
    const PlayScores scores = ScorePlay(render.truth, track, *scoring);
    const std::string scores_file = (std::filesystem::path(*out_dir) / "scores.json").string();
    WriteJsonFileAtomic(scores_file, scores.ToJson());

    std::printf("%s", FormatScoreTable(scores).c_str());
    std::printf("render: %d frames, %.1f ms/frame (%.1f s with encoding)\n", render.frames_rendered,
                1000.0 * render.render_seconds / std::max(1, render.frames_rendered),
                render.total_seconds);
    PrintTrackTimings(track);
    std::printf(
        "outputs in %s: <block>.mp4, %struth.json, cameras.json, track.json, pitches.csv, "
        "scores.json\n",
        out_dir->c_str(),
        render.openpose_files.empty()
            ? ""
            : "<block>.openpose.json, <block>.detections.json, <block>.hint.json, ");
  };
}

}  // namespace lego::cli
