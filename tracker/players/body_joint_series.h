#pragma once

// One person's 12 body joints over consecutive frames: the input of the event
// detectors (pitcher first movement, batter events, release from the arm, bat
// tip/base). Field for field the same as JointTrajectory (being written in
// tracker/players/joint_trajectory.h), so one can later become an alias of the other.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "tracker/core/coco_joints.h"
#include "tracker/core/pose_types.h"

namespace lego {

// px[i] and valid[i] describe frame first_frame + i; joints in kBodyJoints
// order. A joint with valid false has a meaningless pixel.
struct BodyJointSeries {
  double fps = 30;
  int first_frame = 0;
  std::vector<std::array<Eigen::Vector2d, 12>> px;
  std::vector<std::array<bool, 12>> valid;
};

// Slot of `joint` in kBodyJoints (0..11), or -1 when it is not a body joint
// (nose, neck, eyes, ears).
constexpr int BodyJointSlot(CocoJoint joint) {
  for (int i = 0; i < static_cast<int>(kBodyJoints.size()); ++i) {
    if (kBodyJoints[i] == joint) return i;
  }
  return -1;
}

// Throws lego::InputError(where + ".<field>", ...) unless fps is finite and
// > 0, px and valid have the same length, and every valid pixel is finite.
void CheckBodyJointSeries(const BodyJointSeries& series, const std::string& where);

// Index into px/valid of video frame `frame`, or -1 when the series does not
// cover it.
inline int SeriesIndex(const BodyJointSeries& series, int frame) {
  const long i = static_cast<long>(frame) - series.first_frame;
  return (i >= 0 && i < static_cast<long>(series.px.size())) ? static_cast<int>(i) : -1;
}

// How "the height of the leg" (the paper's y^t, used for the batter's leg lift
// and the pitcher's refined first movement) is measured in one frame.
enum class LegHeight {
  // The paper's: mean image y of both knees and both ankles; needs all four.
  // With the standing leg still, its minimum is the lifted leg's highest
  // point; a standing leg that bends or is missed shifts it.
  kMeanOfBothLegs,
  // The smaller (higher in the image) of the two legs' knee-ankle mean y; a
  // leg counts when its knee and ankle are both found. Follows the lifted leg
  // alone, and survives the other leg being missed, but at rest it takes the
  // higher of two similar legs (slightly biased upward).
  kHigherLeg,
};

// y^t of series index i (0 <= i < px.size()) as `mode` defines it, in pixels
// (smaller is higher in the image); nullopt when the joints it needs are not
// found.
std::optional<double> LegHeightY(const BodyJointSeries& series, int index, LegHeight mode);

// frames * fps / reference_fps rounded to the nearest integer, and at least
// min_frames. Turns a frame count the paper gives at its 30 fps into the same
// duration at the video's rate (reference_fps == fps leaves it unchanged).
inline int ScaleFrameCount(int frames, double fps, double reference_fps, int min_frames = 1) {
  const long scaled = std::lround(frames * fps / reference_fps);
  return static_cast<int>(std::max<long>(min_frames, scaled));
}

// The paper's clips are all 30 fps (section "Dataset"); its frame windows are
// given at that rate.
inline constexpr double kPaperFps = 30;

}  // namespace lego
