#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "sim/people/pitcher_delivery.h"
#include "sim/people/skeleton.h"

namespace lego {

// The catcher: in a crouch behind the plate (hip joints ≈ 0.55 m high at
// y ≈ −0.95 m), facing the pitcher, the glove held up as a target; the glove
// hand reaches from its resting target to the catch point and arrives there
// at the catch time, then gives a little toward the body; the bare hand rests
// beside the throwing-side knee. A pure function of its arguments.
class CatcherMotion {
 public:
  // y of the plane where the glove meets a pitch in an ordinary catch (about
  // half a metre in front of the catcher's hips): glove_target_m is normally
  // the ball's position when it crosses this plane.
  static constexpr double kGlovePlaneYM = -0.45;

  // glove_target_m: where the ball is when it reaches the catcher (glove
  // centre); catch_time_s: when it gets there; glove_hand: the hand wearing the
  // glove. Throws InputError naming the argument when height_m is outside
  // [1.5, 2.2] or a value is not finite.
  CatcherMotion(double height_m, const Eigen::Vector3d& glove_target_m, double catch_time_s,
                Hand glove_hand, uint64_t seed);

  // Joint positions at scene time t. Bone lengths are exact (SolvePose); the
  // feet stay planted.
  Pose3d PoseAt(double t) const;
  // Glove centre (GloveHoldDistance() beyond the glove wrist along the
  // forearm) at time t. Equals glove_target_m at catch_time_s (within 1 mm)
  // when the target is within the arm's reach, else the closest point the
  // arm reaches toward it.
  Eigen::Vector3d GloveAt(double t) const;
  // The resting glove centre the catcher shows before the pitch.
  Eigen::Vector3d RestingGlove() const { return rest_glove_m_; }
  const BodyProportions& proportions() const { return proportions_; }
  double GloveHoldDistance() const { return 0.05 * proportions_.height_m; }

 private:
  BodyTargets TargetsAt(double t) const;
  Eigen::Vector3d GloveCentreTarget(double t) const;

  BodyProportions proportions_;
  Eigen::Vector3d glove_target_m_;
  double catch_time_s_;
  bool glove_left_;
  Eigen::Vector3d rest_glove_m_;
  BodyTargets crouch_;
  // Body adjustment reached at the catch: hip shift, extra lean and tilt.
  Eigen::Vector3d catch_shift_m_ = Eigen::Vector3d::Zero();
  double catch_lean_rad_ = 0, catch_roll_rad_ = 0;
  double sway_phase_ = 0, sway_amp_m_ = 0;
};

// The plate umpire: stands behind the catcher (pelvis at y ≈ −1.8 m) in the
// slot between the catcher and the batter, drops into his set (feet wide,
// knees bent, trunk forward, hands on the knees, eyes over the catcher) so
// that he is set at set_time_s (a little before the pitch arrives), sways
// slightly while set and stands up again 1.5 s later.
class UmpireMotion {
 public:
  // batter_right_handed: a right-handed batter stands on the −x side, so the
  // umpire's slot is at x ≈ −0.25 m (else +0.25 m). Throws InputError naming
  // the argument when height_m is outside [1.5, 2.2] or set_time_s is not
  // finite.
  UmpireMotion(double height_m, bool batter_right_handed, double set_time_s, uint64_t seed);

  // Joint positions at scene time t; bones exact, feet planted throughout.
  Pose3d PoseAt(double t) const;
  const BodyProportions& proportions() const { return proportions_; }
  // When the set starts and when he is fully set, s.
  double SetStartTime() const { return set_time_s_ - 0.6; }
  double SetTime() const { return set_time_s_; }

 private:
  BodyProportions proportions_;
  double set_time_s_;
  KeyframedBody body_;
  double sway_phase_ = 0, sway_amp_m_ = 0;
};

}  // namespace lego
