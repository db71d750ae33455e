#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "tracker/core/json_reader.h"
#include "tracker/track_job.h"

namespace lego::cli {

void PrintTrackTimings(const TrackResult& result) {
  for (const auto& b : result.blocks) {
    std::printf("track %-12s %4d frames: decode %.1f, FMO-C %.1f, GBCV %.1f, speed %.1f ms "
                "(%.2f ms/frame)\n",
                b.name.c_str(), b.frame_count, b.timings.decode_ms, b.timings.fmoc_ms,
                b.timings.gbcv_ms, b.timings.speed_ms, b.timings.PerFrameMs());
  }
  if (result.multi_block) {
    std::printf("track multi-block fit: %d observations, %.1f ms%s\n",
                result.multi_block->observations, result.multi_block->fit_ms,
                result.multi_block->ok ? "" : (" (failed: " + result.multi_block->reason + ")").c_str());
  }
}

Action AddTrackVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "track",
      "Track the ball in one or more videos (one per camera block) and write track.json.\n"
      "With --cameras each video's file stem must name a block of cameras.json; then the\n"
      "release time and speeds are metric. Without it (real footage) the track is in pixels\n"
      "and frames only. Never reads ground truth.");
  auto videos = std::make_shared<std::vector<std::string>>();
  auto cameras = std::make_shared<std::string>();
  auto options_file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto dump = std::make_shared<bool>(false);
  auto common = std::make_shared<CommonOptions>();
  cmd->add_option("videos", *videos, "Video files (MP4 etc.), one per block")->required();
  cmd->add_option("-c,--cameras", *cameras, "Calibration (legotracker.cameras/1)");
  cmd->add_option("--options", *options_file,
                  "Tracker options JSON (legotracker.tracker_options/1); any subset of keys");
  cmd->add_option("-o,--out", *out, "Output track file")->required();
  cmd->add_flag("--dump-options", *dump, "Also print the effective options as JSON");
  AddCommonOptions(*cmd, *common);
  return [=] {
    ApplyThreadLimit(common->threads);
    const TrackerOptions options = LoadTrackerOptions({}, "", *options_file);
    if (*dump) std::printf("%s\n", TrackerOptionsToJson(options).dump(2).c_str());
    const TrackResult result = RunTrackJob({*videos, *cameras}, options);
    WriteJsonFileAtomic(*out, TrackResultToJson(result));
    PrintTrackTimings(result);
    std::printf("wrote %s\n", out->c_str());
  };
}

}  // namespace lego::cli
