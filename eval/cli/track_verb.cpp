#include <fmt/format.h>

#include <filesystem>

#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "eval/viz/track_overlay.h"
#include "tracker/core/cameras_io.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/output_stage.h"
#include "tracker/pipeline/track_job.h"

namespace lego::cli {

void PrintTrackTimings(const TrackResult& result) {
  for (const auto& b : result.blocks) {
    std::printf(
        "track %-12s %4d frames: decode %.1f, FMO-C %.1f, GBCV %.1f, speed %.1f ms "
        "(%.2f ms/frame)\n",
        b.name.c_str(), b.frame_count, b.timings.decode_ms, b.timings.fmoc_ms, b.timings.gbcv_ms,
        b.timings.speed_ms, b.timings.PerFrameMs());
  }
  if (result.multi_block) {
    const MultiBlockTrack& m = *result.multi_block;
    std::printf("track multi-block fit: %d observations, %.1f ms%s\n", m.observations, m.fit_ms,
                m.ok ? "" : (" (failed: " + m.reason + ")").c_str());
    for (const BlockClock& c : m.clocks) {
      if (!c.estimated) continue;
      const std::string frames =
          c.sd_s > 0 ? fmt::format(" (sd {:.2f} ms)", 1000 * c.sd_s) : std::string();
      std::printf("track clock of %s: estimated against %s, offset %+.3f ms (given %+.3f)%s\n",
                  c.block.c_str(), m.clock_reference.c_str(), 1000 * c.offset_s,
                  1000 * c.given_offset_s, frames.c_str());
    }
    if (m.physical) {
      const PhysicalFitTrack& p = *m.physical;
      if (p.ok) {
        std::printf(
            "track physical fit: transverse spin %.0f rpm (sd %.0f), spin axis %.1f deg (sd "
            "%.1f), %.1f ms\n",
            p.spin_rate_transverse_rpm, p.spin_rate_transverse_sd_rpm, p.spin_axis_deg,
            p.spin_axis_sd_deg, p.fit_ms);
      } else {
        std::printf("track physical fit: failed (%s)\n", p.reason.c_str());
      }
    }
  }
  for (const auto& b : result.blocks) {
    if (!b.players) continue;
    const PlayTrackingTimings& t = b.players->timings;
    std::printf(
        "track %-12s players: localization %.2f, filter %.2f, first-movement FMO-C %.1f, "
        "events %.2f, bat FMO-C %.1f, bat %.2f ms\n",
        b.name.c_str(), t.localization_ms, t.filter_ms, t.first_movement_fmoc_ms, t.events_ms,
        t.bat_fmoc_ms, t.bat_ms);
  }
}

namespace {

// --dump-options: the options each video's block will be tracked with, and
// for a calibrated block the camera-aware thresholds and the ball image they
// were derived from.
void DumpBlockOptions(const TrackerOptionsSource& source, const std::vector<std::string>& videos,
                      const std::string& cameras_file) {
  std::vector<Camera> cameras;
  if (!cameras_file.empty()) cameras = ReadCamerasFile(cameras_file);
  nlohmann::json out = nlohmann::json::array();
  for (const std::string& video : videos) {
    const std::string block = std::filesystem::path(video).stem().string();
    const Camera* cam = cameras.empty() ? nullptr : FindCamera(cameras, block);
    std::optional<ViewBallThresholds> derived;
    nlohmann::json entry = {{"block", block},
                            {"options", TrackerOptionsToJson(source.Resolve(cam, &derived))}};
    entry["view_defaults"] = derived ? ViewBallThresholdsToJson(*derived) : nlohmann::json();
    out.push_back(entry);
  }
  std::printf("%s\n", out.dump(2).c_str());
}

// At most one pose, detection and hint file per video.
void CheckSideFileCounts(const TrackJobInput& input) {
  for (const auto* list : {&input.openpose_files, &input.detection_files, &input.hint_files}) {
    if (list->size() > input.videos.size()) {
      throw InputError("--openpose/--detections/--hint",
                       fmt::format("expected at most one file per video ({}), got {}",
                                   input.videos.size(), list->size()));
    }
  }
}

// Where --overlay writes each video's overlay: with one video the path
// itself, with several <overlay>/<stem>.overlay.mp4; none without --overlay.
std::vector<std::string> OverlayPaths(const std::string& overlay,
                                      const std::vector<std::string>& videos) {
  std::vector<std::string> paths;
  if (overlay.empty()) return paths;
  for (const std::string& video : videos) {
    const std::string name = std::filesystem::path(video).stem().string();
    paths.push_back(videos.size() == 1 ? overlay
                                       : PathInside(overlay, name + ".overlay.mp4").string());
  }
  return paths;
}

}  // namespace

Action AddTrackVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "track",
      "Track the ball in one or more videos (one per camera block) and write track.json.\n"
      "With --cameras each video's file stem must name a block of cameras.json; then the\n"
      "release time and speeds are metric. Without it (real footage) the track is in pixels\n"
      "and frames only. With pose input (OpenPose per-frame folder or file, BODY_25, COCO-18\n"
      "or COCO-17) and a start hint it also localizes pitcher and batter, filters their\n"
      "joints, finds the first movement, the batter's leg lift, foot down and first step, the\n"
      "release from the throwing arm, and the bat and glove (with --detections). Files named\n"
      "<stem>.openpose.json, <stem>.detections.json, <stem>.hint.json beside a video are used\n"
      "when no flag names one. Never reads ground truth.");
  auto videos = std::make_shared<std::vector<std::string>>();
  auto cameras = std::make_shared<std::string>();
  auto options_file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto dump = std::make_shared<bool>(false);
  auto allow_truncated = std::make_shared<bool>(false);
  auto estimate_clocks = std::make_shared<bool>(false);
  auto common = std::make_shared<CommonOptions>();
  cmd->add_option("videos", *videos, "Video files (MP4 etc.), one per block")->required();
  cmd->add_option("-c,--cameras", *cameras, "Calibration (legotracker.cameras/1)");
  cmd->add_option("--options,--tracker-options", *options_file,
                  "Tracker options JSON (legotracker.tracker_options/1); any subset of keys");
  cmd->add_option("-o,--out", *out, "Output track file (required unless --dump-options)");
  auto profile = std::make_shared<std::string>();
  AddTrackerProfileOption(*cmd, *profile);
  cmd->add_flag("--dump-options", *dump,
                "Also print, per block, the options it is tracked with as JSON, with the "
                "camera-aware ball thresholds and the predicted ball image they come from");
  cmd->add_flag("--allow-truncated", *allow_truncated,
                "Track a video that decodes to fewer frames than its container declares (a "
                "file cut short) instead of refusing it; side-file entries past the decoded "
                "frames are dropped");
  cmd->add_flag("--estimate-clock-offsets", *estimate_clocks,
                "Treat every block's clock offset in cameras.json as unknown (unsynchronised "
                "recorders): the multi-block fit estimates each against the first block (whole "
                "frames first, then jointly with the trajectory; fit.clock_search_frames bounds "
                "the search). Blocks that cameras.json marks \"clock_offset_known\": false are "
                "estimated anyway");
  auto openpose = std::make_shared<std::vector<std::string>>();
  auto detections = std::make_shared<std::vector<std::string>>();
  auto hints = std::make_shared<std::vector<std::string>>();
  auto overlay = std::make_shared<std::string>();
  cmd->add_option("--overlay", *overlay,
                  "Also draw what was found (ball track, skeletons, bat, glove, events) over the "
                  "video: with one video the output MP4, with several a directory for "
                  "<block>.overlay.mp4");
  cmd->add_option("--openpose", *openpose,
                  "Pose input per video, in video order (folder of OpenPose per-frame files or "
                  "one file)");
  cmd->add_option("--detections", *detections, "Object detections per video (COCO results)");
  cmd->add_option(
      "--hint", *hints,
      "Start hint per video: {\"pitcher\": {left, top, right, bottom}, \"batter\": ...}");
  AddCommonOptions(*cmd, *common);
  return [=] {
    ApplyThreadLimit(common->threads);
    const TrackerOptionsSource options = LoadTrackerOptions({}, "", *options_file, *profile);
    if (*dump) DumpBlockOptions(options, *videos, *cameras);
    if (out->empty()) {
      if (*dump) return;
      throw InputError("--out", "required: the track file to write (or --dump-options alone)");
    }
    TrackJobInput input;
    input.videos = *videos;
    input.cameras_file = *cameras;
    input.openpose_files = *openpose;
    input.detection_files = *detections;
    input.hint_files = *hints;
    input.allow_truncated = *allow_truncated;
    input.estimate_clock_offsets = *estimate_clocks;
    CheckSideFileCounts(input);
    // Every output is staged beside its final path, checked writable before
    // the tracking, and moved into place only when all are written: a failed
    // overlay leaves no finished-looking track.json.
    FileSetStage stage;
    const std::string track_temp = stage.Path(*out);
    const std::string pitches_file = PitchesCsvPathBeside(*out);
    const std::string pitches_temp = stage.Path(pitches_file);
    const std::vector<std::string> overlay_paths = OverlayPaths(*overlay, input.videos);
    std::vector<std::string> overlay_temps;
    for (const std::string& path : overlay_paths) overlay_temps.push_back(stage.Path(path));
    const TrackResult result = RunTrackJob(input, options);
    WriteJsonFileAtomic(track_temp, TrackResultToJson(result));
    WritePitchesCsv(pitches_temp, PitchesCsvRows(result));
    for (size_t b = 0; b < overlay_temps.size(); ++b) {
      WriteTrackOverlayVideo(result.blocks[b], overlay_temps[b]);
    }
    stage.Commit();
    for (const std::string& path : overlay_paths) std::printf("wrote %s\n", path.c_str());
    PrintTrackTimings(result);
    std::printf("wrote %s\n", out->c_str());
    std::printf("wrote %s\n", pitches_file.c_str());
  };
}

}  // namespace lego::cli
