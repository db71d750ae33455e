#include "tracker/pipeline/play_tracking.h"

#include <chrono>

#include "tracker/ball/fmoc.h"
#include "tracker/core/elapsed.h"
#include "tracker/core/roles.h"

namespace lego {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

void PlayTrackingOptions::Check() const {
  localization.Check();
  joint_filter.Check();
  first_movement.Check();
  batter_events.Check();
  world_leg_height_options.Check();
  batter_run_view.Check();
  release_from_arm.Check();
  bat.Check();
}

BodyJointSeries ToBodyJointSeries(const JointTrajectory& joints) {
  BodyJointSeries s;
  s.fps = joints.fps;
  s.first_frame = joints.first_frame;
  s.px = joints.px;
  s.valid = joints.valid;
  return s;
}

PlayTrack TrackPlay(const std::vector<cv::Mat>& grey_frames, const std::vector<PoseFrame>& poses,
                    const std::vector<Detection>& detections, const StartHint& hint, double fps,
                    std::optional<int> ball_release_frame, const Camera* camera,
                    const PlayTrackingOptions& options) {
  options.Check();
  PlayTrack out;
  auto t0 = Clock::now();
  auto localize = [&](const std::optional<PixelBox>& box, Role role) -> std::optional<PlayerTrack> {
    if (!box || poses.empty() || hint.frame >= static_cast<int>(poses.size())) return std::nullopt;
    PlayerTrack p;
    p.role = RoleName(role);
    p.localized = LocalizePlayer(poses, *box, hint.frame, options.localization);
    return p;
  };
  out.pitcher = localize(hint.pitcher, Role::kPitcher);
  out.batter = localize(hint.batter, Role::kBatter);
  out.timings.localization_ms = MsSince(t0);

  t0 = Clock::now();
  for (std::optional<PlayerTrack>* p : {&out.pitcher, &out.batter}) {
    if (*p) (*p)->joints = BuildJointTrajectory((*p)->localized, fps, options.joint_filter);
  }
  out.timings.filter_ms = MsSince(t0);

  if (out.pitcher) {
    t0 = Clock::now();
    const auto candidates =
        DetectMotionCandidates(grey_frames, FirstMovementFmocOptions(options.first_movement, fps));
    out.timings.first_movement_fmoc_ms = MsSince(t0);
    t0 = Clock::now();
    const BodyJointSeries pitcher = ToBodyJointSeries(out.pitcher->joints);
    out.first_movement = DetectFirstMovement(candidates, pitcher, options.first_movement);
    // The release lies within 2 s after the first movement (a slow windup is
    // 1.6 s); without a first movement, anywhere.
    std::optional<int> first, last;
    if (out.first_movement.frame) {
      first = *out.first_movement.frame;
      last = *out.first_movement.frame + static_cast<int>(2.0 * fps);
    }
    out.release_from_arm = EstimateReleaseFromArm(pitcher, options.release_from_arm, first, last);
    out.timings.events_ms += MsSince(t0);
  }
  if (out.batter) {
    t0 = Clock::now();
    const BodyJointSeries batter = ToBodyJointSeries(out.batter->joints);
    std::optional<int> release = ball_release_frame;
    if (!release) release = out.release_from_arm.release_frame;
    out.batter_window_release_frame = release;
    if (camera)
      out.batter_run_view = BatterRunViewFromCamera(*camera, batter, options.batter_run_view);
    out.batter_events = DetectBatterEvents(batter, release, options.batter_events,
                                           out.batter_run_view ? &*out.batter_run_view : nullptr);
    out.timings.events_ms += MsSince(t0);

    if (!grey_frames.empty()) {
      t0 = Clock::now();
      const auto bat_candidates = DetectMotionCandidates(
          grey_frames, BatFmocOptions(options.bat, grey_frames.front().size(),
                                      BatLengthPx(detections, options.bat)));
      out.timings.bat_fmoc_ms = MsSince(t0);
      t0 = Clock::now();
      out.bat = TrackBat(bat_candidates, detections, batter, options.bat);
      out.timings.bat_ms = MsSince(t0);
    }
  }
  out.glove = TrackGlove(detections, options.bat);
  return out;
}

void RefineBatterLegEventsInTheWorld(const std::vector<const Camera*>& cameras,
                                     const std::vector<const PlayTrackingOptions*>& options,
                                     const std::vector<PlayTrack*>& plays) {
  std::vector<PlayerView> views(plays.size());
  for (size_t b = 0; b < plays.size(); ++b) {
    if (plays[b] && plays[b]->batter && cameras[b]) {
      views[b] = {cameras[b], &plays[b]->batter->joints};
    }
  }
  for (size_t b = 0; b < plays.size(); ++b) {
    PlayTrack* play = plays[b];
    if (!play || !play->batter || !cameras[b] || !options[b]->world_leg_height) continue;
    if (!play->batter_window_release_frame) continue;
    const std::optional<BodyJointSeries> heights =
        WorldLegHeightSeries(views, b, options[b]->world_leg_height_options);
    if (!heights) continue;
    BatterEventsOptions events = options[b]->batter_events;
    // The higher leg's knee-ankle mean: the lifted leg alone. The mean of
    // all four halves the lift and adds the standing leg's noise: on 40
    // fresh 120 fps plays it found the lift within 3 frames in 78 % (one
    // 56 frames off), the higher leg in 85 % (none beyond 6).
    events.leg_height = LegHeight::kHigherLeg;
    const std::optional<int> first_step =
        play->batter_events.first_step ? std::optional<int>(play->batter_events.first_step->frame)
                                       : std::nullopt;
    const std::optional<BatterLegLift> lift =
        DetectBatterLegLift(*heights, *play->batter_window_release_frame, first_step, events);
    if (!lift) continue;
    play->batter_events.leg_lift = lift;
    play->batter_leg_height = "world";
  }
}

}  // namespace lego
