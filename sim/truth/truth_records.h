#pragma once
// The ground truth of one rendered play as records: plain value types that
// truth.json holds (docs/formats.md). sim/truth/truth.h computes them from a
// play and reads and writes the file.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tracker/core/coco_joints.h"
#include "tracker/core/pitchfx_model.h"

namespace lego {

// The ball as block `b` sees it in one frame.
struct BallFrameTruth {
  int frame = 0;
  double time_mid_s = 0;                  // mid-exposure of the rows the ball lies on
  Eigen::Vector3d position_m{0, 0, 0};    // at time_mid_s
  Eigen::Vector2d pixel{0, 0};            // projected centre at time_mid_s
  Eigen::Vector2d streak_start_px{0, 0};  // projected centre when the exposure opens
  Eigen::Vector2d streak_end_px{0, 0};    // ... and when it closes
  double radius_px = 0;                   // projected ball radius at time_mid_s
  bool in_front = false;                  // centre in front of the camera
  bool in_image = false;                  // centre inside the image
  // The pitch is in flight for the whole exposure: after release and before
  // the catch or the bat's contact. These are the frames ball detection is
  // scored on.
  bool in_flight = false;
  // After contact: the batted ball, scored neither way.
  bool batted = false;
  // Share of the ball nothing hides from the camera at time_mid_s: of five
  // points (its centre and four at 0.7 radius across the line of sight),
  // those whose visibility ray meets no other surface first (Embree, like the
  // joints' `occluded`). 0 when the ball is behind the catcher, the umpire or
  // the batter; 1 when truth was computed without a visibility test.
  double visible_share = 1;
};

// One person in one frame of one block, COCO-18 order. Joints at the frame's
// mid-exposure (row 0).
struct PersonFrameTruth {
  std::string role;
  std::array<Eigen::Vector3d, kNumCocoJoints> joints_m;
  std::array<Eigen::Vector2d, kNumCocoJoints> joints_px;
  std::array<bool, kNumCocoJoints> in_image{};
  // Something (another body, the bat, this body's other parts, the stadium)
  // lies between the camera and the joint (Embree visibility ray).
  std::array<bool, kNumCocoJoints> occluded{};
  std::array<double, 4> box_px{0, 0, 0, 0};  // left, top, right, bottom of the projected joints
};

// At least half of the person's joints are in the image: enough of them to
// be a usable target (start hints, localization scoring).
bool MostlyInImage(const PersonFrameTruth& person);

struct BatFrameTruth {
  Eigen::Vector3d knob_m{0, 0, 0}, tip_m{0, 0, 0};
  Eigen::Vector2d knob_px{0, 0}, tip_px{0, 0};
  bool knob_in_image = false, tip_in_image = false;
};

struct GloveFrameTruth {
  Eigen::Vector3d position_m{0, 0, 0};
  Eigen::Vector2d pixel{0, 0};
  bool in_image = false;
};

struct FrameTruth {
  BallFrameTruth ball;
  std::vector<PersonFrameTruth> people;
  std::optional<BatFrameTruth> bat;
  std::optional<GloveFrameTruth> glove;
};

// The pitcher's leg peak as this block sees it: the paper's refined first
// movement f^h (appendix C.3), the frame where the mean image y of both knees
// and ankles is smallest, on the exact projected joints (see
// sim/truth/image_leg_peak.h). It differs from the world-height peak of the stride
// knee (event pitcher_leg_peak) by a few frames, depending on the view.
struct ImageLegPeakTruth {
  // Why a tracker can or cannot be scored against `frame`:
  //  kScorable: the peak lies inside the searched window, all four leg joints
  //    in the image there;
  //  kLegsOutOfView: a knee or an ankle is outside the image at the peak;
  //  kPeakAtWindowEdge: the highest leg is at the first or last frame searched
  //    (the lift is cut by the video's start or end, or never peaks in view);
  //  kNoLegs: no pitcher, no lift events or no projected legs in the window.
  enum class Status { kScorable, kLegsOutOfView, kPeakAtWindowEdge, kNoLegs };
  Status status = Status::kNoLegs;
  std::optional<int> frame;  // the argmin, whenever one was found
  bool Scorable() const { return status == Status::kScorable && frame.has_value(); }
};

// "scorable", "legs_out_of_view", "peak_at_window_edge", "no_legs".
std::string ImageLegPeakStatusName(ImageLegPeakTruth::Status status);

struct BlockTruth {
  std::string name;
  int frame_count = 0;
  // The block's image and rate (0 in files written before they were), to
  // refuse a track of another video.
  int width_px = 0, height_px = 0;
  double fps = 0;
  // The block's true clock: frame i opens at clock_offset_s + i / fps (0 in
  // files before it was written; cameras.json may report another).
  double clock_offset_s = 0;
  int release_frame = -1;         // frame whose exposure interval contains the release
  int plate_crossing_frame = -1;  // ... the crossing of y = 0.4318 m
  std::vector<FrameTruth> frames;
  ImageLegPeakTruth pitcher_leg_peak_image;
};

struct EventTruth {
  std::string name;
  double time_s = 0;
  std::vector<int> frames;  // per block, same order as Truth::blocks
};

// Ground truth of one rendered play ("legotracker.truth/1").
struct Truth {
  std::string scene_file;
  std::string play_id;  // Scene::play_id of the rendered play ("" in files before it)
  uint64_t seed = 0;
  std::string pitch_type;
  std::string pitching_position;  // "windup", "stretch" or "" (no people)
  std::string outcome;            // "take", "swing_miss", "foul", "in_play" or ""
  std::string outcome_class;      // the paper's: "no_swing", "swing_without_run", "run"
  double release_time_s = 0;
  Eigen::Vector3d release_m{0, 0, 0};
  Eigen::Vector3d release_velocity_m_s{0, 0, 0};
  double release_speed_m_s = 0;
  double spin_rpm = 0;
  // The spin vector of the flight (rad/s, world frame, right-hand rule; zero
  // in files before it was written).
  Eigen::Vector3d spin_rad_s{0, 0, 0};
  double plate_crossing_time_s = 0;
  // (x, z) where the ball crosses the front of the plate (y = 17 in), m; NaN
  // when it never does or in files before it was written.
  Eigen::Vector2d plate_crossing_m{std::nan(""), std::nan("")};
  double catch_time_s = 0;  // end of the pitch: caught, hit or stopped
  double ball_radius_m = 0;
  PitchFx9 pitchfx;  // nine-parameter fit of the true flight, y0 = 50 ft to the plate
  std::vector<EventTruth> events;
  std::vector<BlockTruth> blocks;
};

// The person of `role` ("pitcher", "batter", ...) in one frame, or null.
const PersonFrameTruth* RoleIn(const FrameTruth& frame, const std::string& role);
// The frame of event `name` in block `block_index`, nullopt when the play has
// no such event.
std::optional<int> EventFrame(const Truth& truth, size_t block_index, const std::string& name);

}  // namespace lego
