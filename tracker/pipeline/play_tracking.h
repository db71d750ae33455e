#pragma once

// The paper's player, event and bat pipeline for one block's video, on top of
// the ball track: pitcher and batter localization in the pose estimator's
// output, their filtered joint trajectories, the pitcher's first movement,
// the batter's leg lift, foot down and first step, the release frame from the
// throwing arm, the bat's tip and base and the catcher's glove. Reads only
// the video frames, pose and detection lists and the start hint: never truth.

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tracker/core/pose_types.h"
#include "tracker/events/batter_events.h"
#include "tracker/events/first_movement.h"
#include "tracker/events/release_from_arm.h"
#include "tracker/pipeline/world_leg_height.h"
#include "tracker/players/bat_tracker.h"
#include "tracker/players/batter_run_view.h"
#include "tracker/players/body_joint_series.h"
#include "tracker/players/joint_trajectory.h"
#include "tracker/players/player_localization.h"

namespace lego {

struct PlayTrackingOptions {
  LocalizationOptions localization;
  JointFilterOptions joint_filter;
  FirstMovementOptions first_movement;
  BatterEventsOptions batter_events;
  BatterRunViewOptions batter_run_view;
  ReleaseFromArmOptions release_from_arm;
  BatTrackerOptions bat;
  // With two or more calibrated blocks that see the batter, his leg lift and
  // foot down are found in his triangulated leg height (world_leg_height.h)
  // instead of image y (RefineBatterLegEventsInTheWorld). False: image y in
  // every block (the paper).
  bool world_leg_height = true;
  WorldLegHeightOptions world_leg_height_options;
  void Check() const;
};

// One localized player and the 12 body joints after interpolation and
// filtering.
struct PlayerTrack {
  std::string role;  // "pitcher", "batter"
  LocalizedTrack localized;
  JointTrajectory joints;
};

struct PlayTrackingTimings {
  double localization_ms = 0, filter_ms = 0, first_movement_fmoc_ms = 0, events_ms = 0,
         bat_fmoc_ms = 0, bat_ms = 0;
};

struct PlayTrack {
  std::optional<PlayerTrack> pitcher, batter;
  FirstMovementResult first_movement;
  BatterEvents batter_events;
  // The batter's run in the image, with a calibrated camera (when it could
  // be measured): the first step is then measured along it.
  std::optional<BatterRunView> batter_run_view;
  ReleaseFromArm release_from_arm;
  // The release frame the batter's event windows were anchored at.
  std::optional<int> batter_window_release_frame;
  // How the leg lift and foot down were measured: "image" (image y of knees
  // and ankles, the paper) or "world" (their triangulated height).
  std::string batter_leg_height = "image";
  BatTrack bat;
  std::vector<GloveObservation> glove;
  PlayTrackingTimings timings;
};

// For every block whose batter was tracked, with options.world_leg_height on
// and a world leg height series from the other calibrated blocks
// (WorldLegHeightSeries): the leg lift and foot down found again in that
// series (DetectBatterLegLift, its windows as before, the higher leg's
// knee-ankle height), and
// batter_leg_height set to "world". `plays[b]` may be null (no players);
// `cameras[b]` null (uncalibrated). Blocks left as they were otherwise.
void RefineBatterLegEventsInTheWorld(const std::vector<const Camera*>& cameras,
                                     const std::vector<const PlayTrackingOptions*>& options,
                                     const std::vector<PlayTrack*>& plays);

// The joints of a trajectory as the event detectors take them.
BodyJointSeries ToBodyJointSeries(const JointTrajectory& joints);

// Runs the pipeline on one block. `grey_frames` are the decoded video (for
// FMO-C at the first-movement and bat settings), `poses` indexed by frame
// (ReadPoses), `fps` the video's rate, `ball_release_frame` the release from
// the ball track when there is one (anchors the batter's windows), `camera`
// the block's calibration or null (footage without one). A role
// without a hint box is not tracked, and what depends on it is left empty.
// Throws InputError on bad options.
PlayTrack TrackPlay(const std::vector<cv::Mat>& grey_frames, const std::vector<PoseFrame>& poses,
                    const std::vector<Detection>& detections, const StartHint& hint, double fps,
                    std::optional<int> ball_release_frame, const Camera* camera,
                    const PlayTrackingOptions& options);

}  // namespace lego
