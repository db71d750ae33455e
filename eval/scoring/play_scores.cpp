#include "eval/scoring/play_scores.h"

#include <fmt/format.h>

#include <cmath>

#include "eval/scoring/text_columns.h"
#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

template <class T>
nlohmann::json OrNull(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json PlayScores::ToJson() const {
  nlohmann::json jb = nlohmann::json::array();
  for (const auto& b : blocks) {
    jb.push_back(
        {{"name", b.name},
         {"fps", b.fps},
         {"ball", b.ball.ToJson()},
         {"release_frame_truth", b.release_frame_truth},
         {"release_frame_estimate", OrNull(b.release_frame_estimate)},
         {"release_frame_error", OrNull(b.release_frame_error)},
         {"single_camera_release_frame_error", OrNull(b.single_camera_release_frame_error)},
         {"plane_release_speed_mph", OrNull(b.plane_release_speed_mph)},
         {"plane_release_speed_error_mph", OrNull(b.plane_release_speed_error_mph)}});
    if (b.players) jb.back()["players"] = b.players->ToJson();
  }
  nlohmann::json out = {{"format", "legotracker.scores/1"},
                        {"blocks", jb},
                        {"truth_release_speed_mph", truth_release_speed_mph},
                        {"truth_start_speed_mph", truth_start_speed_mph},
                        {"multi_block",
                         {{"release_speed_mph", OrNull(multi_release_speed_mph)},
                          {"release_speed_error_mph", OrNull(multi_release_speed_error_mph)},
                          {"start_speed_mph", OrNull(multi_start_speed_mph)},
                          {"start_speed_error_mph", OrNull(multi_start_speed_error_mph)}}}};
  if (pitch) out["multi_block"]["pitch"] = pitch->ToJson();
  if (!play_id.empty()) out["play_id"] = play_id;
  return out;
}

void CheckTrackMatchesTruth(const Truth& truth, const std::string& truth_file,
                            const TrackResult& track, const std::string& track_file) {
  if (track.blocks.empty()) {
    throw InputError(track_file + ":/blocks", "expected at least one tracked block, got none");
  }
  if (!truth.play_id.empty() && !track.play_id.empty() && truth.play_id != track.play_id) {
    throw InputError(track_file + ":/play_id", "the track is of rendered play " + track.play_id +
                                                   " but " + truth_file + " is the truth of play " +
                                                   truth.play_id + "; expected one play");
  }
  for (size_t i = 0; i < track.blocks.size(); ++i) {
    const BlockTrack& bt = track.blocks[i];
    const std::string where = fmt::format("{}:/blocks/{}", track_file, i);
    const BlockTruth* tb = nullptr;
    for (const auto& t : truth.blocks) {
      if (t.name == bt.name) tb = &t;
    }
    if (!tb) {
      throw InputError(where + "/name", "block \"" + bt.name + "\" is not in " + truth_file);
    }
    auto mismatch = [&](const std::string& key, const std::string& got, const std::string& want) {
      throw InputError(where + "/" + key, "is " + got + " but block \"" + bt.name + "\" of " +
                                              truth_file + " has " + want +
                                              "; expected a track of the rendered video");
    };
    if (tb->width_px > 0 && bt.width > 0 &&
        (bt.width != tb->width_px || bt.height != tb->height_px)) {
      mismatch("width_px", fmt::format("{}x{}", bt.width, bt.height),
               fmt::format("{}x{}", tb->width_px, tb->height_px));
    }
    if (tb->fps > 0 && bt.fps > 0 && std::abs(bt.fps - tb->fps) > 0.01 * tb->fps) {
      mismatch("fps", fmt::format("{:f}", bt.fps), fmt::format("{:f}", tb->fps));
    }
    if (bt.frame_count > 0 && bt.frame_count != tb->frame_count) {
      mismatch("frame_count", fmt::format("{}", bt.frame_count),
               fmt::format("{}", tb->frame_count));
    }
  }
}

PlayScores ScorePlay(const Truth& truth, const TrackResult& track,
                     const BallScoringOptions& options) {
  PlayScores scores;
  scores.play_id = truth.play_id;
  scores.truth_release_speed_mph = MpsToMph(truth.release_speed_m_s);
  scores.truth_start_speed_mph = MpsToMph(truth.pitchfx.StartSpeed());
  for (const auto& bt : track.blocks) {
    const BlockTruth* truth_block = nullptr;
    for (const auto& t : truth.blocks) {
      if (t.name == bt.name) truth_block = &t;
    }
    if (!truth_block) {
      throw InputError(bt.video.empty() ? bt.name : bt.video,
                       "block \"" + bt.name + "\" of the track is not in the truth file");
    }
    BlockScores s;
    s.name = bt.name;
    s.fps = bt.fps;
    std::vector<FrameDetection> detections;
    for (const auto& p : bt.ball.points) detections.push_back({p.frame, p.pixel});
    s.ball = ScoreBallDetections(*truth_block, detections, options);
    s.release_frame_truth = truth_block->release_frame;
    if (bt.release_frame) {
      s.release_frame_estimate = *bt.release_frame;
      s.release_frame_error = *bt.release_frame - truth_block->release_frame;
    }
    if (bt.single_camera_release_frame) {
      s.single_camera_release_frame_error =
          *bt.single_camera_release_frame - truth_block->release_frame;
    }
    if (bt.plane && bt.plane->ok) {
      s.plane_release_speed_mph = MpsToMph(bt.plane->release_speed_mps);
      s.plane_release_speed_error_mph = *s.plane_release_speed_mph - scores.truth_release_speed_mph;
    }
    s.track_ms_per_frame = bt.timings.PerFrameMs();
    if (bt.players) {
      const size_t index = static_cast<size_t>(truth_block - truth.blocks.data());
      s.players = ScorePlayers(truth, index, bt);
    }
    scores.blocks.push_back(s);
  }
  if (track.multi_block && track.multi_block->ok) {
    scores.multi_release_speed_mph = MpsToMph(track.multi_block->release_speed_m_s);
    scores.multi_release_speed_error_mph =
        *scores.multi_release_speed_mph - scores.truth_release_speed_mph;
    scores.multi_start_speed_mph = MpsToMph(track.multi_block->pitchfx.StartSpeed());
    scores.multi_start_speed_error_mph =
        *scores.multi_start_speed_mph - scores.truth_start_speed_mph;
    scores.pitch = ScorePitch(truth, *track.multi_block);
  }
  return scores;
}

std::string FormatScoreTable(const PlayScores& s) {
  auto speed = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.2f}", *v) : std::string("-");
  };
  std::string out = fmt::format("{:<14} {:>6} {:>6} {:>6} {:>5}  {:<14} {:<22}\n", "block", "prec",
                                "recall", "F1", "TP/P", "release frame", "plane speed mph (err)");
  for (const auto& b : s.blocks) {
    const std::string rel = b.release_frame_estimate
                                ? fmt::format("{} vs {} ({:+})", *b.release_frame_estimate,
                                              b.release_frame_truth, *b.release_frame_error)
                                : fmt::format("- vs {}", b.release_frame_truth);
    const std::string tp = fmt::format("{}/{}", b.ball.true_positives, b.ball.positives);
    const std::string plane =
        b.plane_release_speed_mph
            ? speed(b.plane_release_speed_mph) + " (" + speed(b.plane_release_speed_error_mph) + ")"
            : "-";
    out += fmt::format("{} {:6.3f} {:6.3f} {:6.3f} {}  {} {}\n", PadRight(b.name, 14),
                       b.ball.precision, b.ball.recall, b.ball.f1, PadLeft(tp, 5),
                       PadRight(rel, 14), PadRight(plane, 22));
  }
  out += fmt::format("truth release speed: {:.2f} mph ({:.2f} m/s)\n", s.truth_release_speed_mph,
                     MphToMps(s.truth_release_speed_mph));
  if (s.multi_release_speed_mph) {
    out += fmt::format(
        "multi-block 3D fit: release {:.2f} mph (err {:+.2f}), start speed at 50 ft {:.2f} mph vs "
        "{:.2f} (err {:+.2f})\n",
        *s.multi_release_speed_mph, *s.multi_release_speed_error_mph, *s.multi_start_speed_mph,
        s.truth_start_speed_mph, *s.multi_start_speed_error_mph);
  } else {
    out += "multi-block 3D fit: not available\n";
  }
  if (s.pitch) out += FormatPitchScores(*s.pitch);
  for (const auto& b : s.blocks) {
    if (!b.players) continue;
    const PlayerModuleScores& p = *b.players;
    auto frames = [](const std::optional<int>& e) {
      return e ? fmt::format("{:+}", *e) : std::string("-");
    };
    for (const LocalizationScore& l : p.localization) {
      out += fmt::format(
          "{} {} right person {:5.1f} % of {} frames ({} wrong, {} missing, {} swaps; {} frames "
          "out of view), joint error {:.1f} px\n",
          PadRight(b.name, 14), PadRight(l.role, 7), 100 * l.ShareRight(), l.frames_with_target,
          l.frames_wrong, l.frames_missing, l.swaps, l.frames_out_of_view, l.mean_joint_error_px);
    }
    std::string first_movement = frames(p.first_movement_error);
    for (const EventComparison& e : p.events) {
      if (e.name == "first_movement" && !e.Scorable()) {
        first_movement = "not scorable (" + e.not_scorable_reason + ")";
      }
    }
    out += fmt::format(
        "{} events (frames, estimate - truth): first movement (image leg peak) {} (world leg "
        "peak {}, run start vs delivery start {}), release from arm {}, batter leg lift {}, foot "
        "down {}, first step {}\n",
        PadRight(b.name, 14), first_movement, frames(p.first_movement_world_error),
        frames(p.first_movement_run_error), frames(p.release_from_arm_error),
        frames(p.batter_leg_lift_error), frames(p.batter_foot_down_error),
        frames(p.batter_first_step_error));
    out += fmt::format(
        "{} bat tip and base within 10 px in {} of {} swing frames; glove within 10 px in {} "
        "of {} frames\n",
        PadRight(b.name, 14), p.bat_frames_within, p.swing_frames, p.glove_frames_within,
        p.glove_frames);
  }
  return out;
}

}  // namespace lego
