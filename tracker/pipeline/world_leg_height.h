#pragma once

// The batter's leg height in the world, from two or more calibrated blocks.
// The paper measures the leg's height as image y (the mean of both knees and
// ankles). From behind home plate that is not the leg's height: the stride
// toward the pitcher moves the foot away from the camera, which a high camera
// sees as a rise just as it sees a lift; with the true joints, the highest
// image point over the window of 30 fps plays comes at the stride's end, 12
// frames after the lift. One view cannot tell the two apart (the image
// directions of "up" and "toward the mound" at the batter differ by a few
// degrees), but two views can: each knee and ankle is triangulated at the
// target block's exposure times, and the world height z is the leg height.

#include <optional>
#include <vector>

#include "tracker/core/camera.h"
#include "tracker/players/body_joint_series.h"
#include "tracker/players/joint_trajectory.h"

namespace lego {

// One block's view of the player.
struct PlayerView {
  const Camera* camera = nullptr;
  const JointTrajectory* joints = nullptr;
};

struct WorldLegHeightOptions {
  // Rays of two views closer than this angle (deg, in (0, 90)) are not
  // triangulated: depth along them is too uncertain.
  double min_ray_angle_deg = 5;
  // Only frames where all four knee and ankle joints were triangulated count
  // as a leg height; the world series is used only when at least this share
  // (in (0, 1]) of the target's frames have one.
  double min_valid_share = 0.5;
  void Check() const;
};

// For each frame of views[target]: its knees and ankles triangulated with
// the other views at the same instant (the target's mid-exposure of that
// joint's row; another view's pixel linearly interpolated between its two
// frames around that time, both valid). Returned as a BodyJointSeries of the
// target's frames whose knee and ankle entries hold (0, -1000 z) with z the
// world height in metres, so that a LegHeight over it (the mean of both
// legs, the higher leg) is that height in millimetres, negated (smaller is
// higher, as image y); the other joints are invalid. nullopt when fewer than two views have a
// camera and joints, or fewer than min_valid_share of the target's frames have all four joints.
// Throws InputError on bad options or target out of range.
std::optional<BodyJointSeries> WorldLegHeightSeries(const std::vector<PlayerView>& views,
                                                    size_t target,
                                                    const WorldLegHeightOptions& options = {});

}  // namespace lego
