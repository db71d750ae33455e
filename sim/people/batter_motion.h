#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "sim/people/batter_spec.h"
#include "sim/people/skeleton.h"
#include "sim/physics/ball_flight.h"
#include "sim/physics/bat_swing.h"
#include "sim/physics/batted_ball.h"

namespace lego {

// A batter's personal style, a pure function of (scene seed, batter_id,
// height): stance, load and swing. Lengths already scaled by height.
struct BatterStyle {
  double stance_x_m;      // |x| of the ankles in the stance (distance from the plate's centre line)
  double stance_y_m;      // y of the midpoint between the ankles
  double stance_width_m;  // ankle to ankle along y
  double crouch_m;        // pelvis drop below straight legs
  double lift_height_m;   // front ankle rise at the leg-lift peak
  double stride_m;        // front foot's step toward the pitcher
  double stride_open_m;   // its step away from (+) or toward (-) the plate
  double lift_duration_s;     // foot leaving the ground to the lift peak
  double stride_duration_s;   // lift peak to foot down
  double foot_down_lead_s;    // foot down to swing start
  double load_turn_deg;       // stance turn of the bat undone by the load
  double bat_speed_mph;       // sweet-spot speed at contact
  double swing_duration_s;    // swing start to contact
  double attack_angle_deg;    // for a pitch at the middle height of the zone
  double hand_lift_m;         // hands above the swing plane when loaded
  double bat_lift_deg;        // loaded bat's tilt out of the swing plane
  double release_delay_s;     // contact to letting the bat go (ball in play)
  double first_step_delay_s;  // contact to the first step toward first base
  double run_speed_m_s;       // top running speed
};

// Draws the style of `batter_id` from the PCG stream keyed by (seed,
// batter_id). Same inputs, same style.
BatterStyle DrawBatterStyle(uint64_t seed, int batter_id, double height_m);

// A batter's whole motion for one pitch and the bat in his hands: stance in
// the box, a small leg lift (load) around the pitcher's release, foot down,
// then a take, a swing and miss, a foul or a ball in play. The swing is
// planned (SwingPlan) so that, with timing_error_s = 0, a contact intent puts
// the sweet spot through the ball (launch and spray aimed at the intent) and a
// miss intent passes at least 4 cm clear of it; contact is then found in 3D
// (FindBatBallContact) and decides Outcome(). After a ball in play the batter
// lets the bat go (it falls to the ground) and runs toward first base; after a
// take, miss or foul he stays in the box.
//
// Guarantees: bone lengths constant (SolvePose); both wrists on the bat's axis
// (3.5 and 13 cm from the knob; bottom hand = lead side) while he holds it;
// planted feet still on the ground (ankles at AnkleHeight()); events in the
// order leg lift < foot down < swing start < contact < first step, each
// present only when it happened; ContactTime() iff the ball and bat really
// met; the pitch before contact is unchanged; with timing_error_s = 0 the
// outcome is the intent. Joints other than the wrists stay below 40 m/s in
// ~99.5% of plays; on high pitches the top hand can pass ~10 cm from the rear
// shoulder near contact, and that elbow then peaks at 40-90 m/s for a few ms.
// Deterministic: the same inputs give the same motion.
//
// The constructor costs ~5-10 ms (swing planning by 1D searches on the exact
// contact model, elbow-bend table); PoseAt ~1 µs.
class BatterMotion {
 public:
  // Throws InputError on an invalid spec or when the pitch never reaches the
  // batter (never crosses the plate's front plane).
  BatterMotion(const BatterSpec& spec, const BallFlight& pitch, double release_time_s,
               uint64_t seed);

  // The 18 COCO joints at scene time t (held before the stance's first key and
  // after the last). In the batter's right-handed frame the body is keyed
  // (KeyframedBody), the ankles follow their own planted/stepping paths, the
  // wrists the bat; a reach assist shifts the pelvis when a hand would be out
  // of reach (or within 10 cm of its shoulder), and the elbows bend along a
  // direction transported smoothly through the play (no IK flips).
  Pose3d PoseAt(double t) const;
  BatState BatAt(double t) const;
  // The ball at t: the pitch up to contact, then the batted ball.
  Eigen::Vector3d BallPositionAt(double t) const;

  // Time of the highest point of the front ankle during the load.
  std::optional<double> LegLiftTime() const { return leg_lift_s_; }
  // Time the front foot lands after the stride.
  std::optional<double> FootDownTime() const { return foot_down_s_; }
  // Start of the swing (absent on a take).
  std::optional<double> SwingStartTime() const { return swing_start_s_; }
  // First touch of ball and bat (only when they really met in 3D).
  std::optional<double> ContactTime() const;
  // The rear foot leaving the ground on the first step toward first base (only
  // after a ball in play).
  std::optional<double> FirstStepTime() const { return first_step_s_; }
  // The actual outcome (see PlayOutcome).
  PlayOutcome Outcome() const { return outcome_; }

  const BatterSpec& spec() const { return spec_; }
  const BatterStyle& style() const { return style_; }
  const BodyProportions& proportions() const { return proportions_; }
  const BallFlight& pitch() const { return pitch_; }
  // The executed swing (also defined on a take, where it never starts).
  const BatSwing& swing() const { return *swing_; }
  const std::optional<BattedBall>& batted_ball() const { return batted_; }
  // When the batter lets go of the bat (ball in play only).
  std::optional<double> BatReleaseTime() const;

 private:
  // A foot's path: planted between moves; each move a smooth arc.
  struct FootMove {
    double t0, t1;
    Eigen::Vector3d p0, p1;
    double lift_m;
  };
  // `airborne` is 0 while the foot is planted and rises smoothly to 1 within
  // a move (back to 0 at its landing).
  static Eigen::Vector3d FootAt(const std::vector<FootMove>& moves, const Eigen::Vector3d& rest,
                                double t, double* airborne);
  // World <-> the batter's right-handed frame (x mirrored for a left-hander).
  Eigen::Vector3d Mirror(const Eigen::Vector3d& p) const;
  BodyTargets MirrorTargets(const BodyTargets& local) const;
  // Wrist targets (local frame) from the bat held at t: bottom (left) hand,
  // top (right) hand.
  void HandsOnBat(const BatState& bat_world, Eigen::Vector3d* left, Eigen::Vector3d* right) const;
  BatState HeldBatAt(double t) const;
  // Stance geometry: rest ankles, the stride's landing, pelvis positions.
  void PlaceStance();
  // The swing for the intent (before the timing error), from the play's PCG
  // stream: aims the contact depth at a drawn spray angle and the undercut at
  // a drawn launch angle (in play, foul), or passes the ball by a clearance
  // (miss).
  SwingPlan PlanSwing(uint64_t seed) const;
  // Keys of the stance, load, stride, swing and follow-through (and the run).
  void BuildBody(double release_time_s);
  // BuildBody's keying state: the trunk length, the wrist-to-shoulder
  // distances the trunk nudge keeps to (near, far; m), and the last key's
  // nudge (trunk yaw and pitch, rad; horizontal pelvis shift, local x toward
  // the plate and y toward the pitcher, m).
  struct TrunkNudge {
    double yaw = 0, pitch = 0, x = 0, y = 0;
  };
  struct BodyKeying {
    double trunk_len = 0, near = 0, far = 0;
    TrunkNudge last;
  };
  // The ball at t in the local frame, never behind y = 0.
  Eigen::Vector3d BallLocal(double t) const;
  // The cost of nudging key `b` by `n`: the change itself plus a steep
  // penalty for a wrist nearer than `near` to its shoulder or beyond `far`.
  double TrunkNudgeCost(BodyTargets b, const TrunkNudge& n, const BodyKeying& keying) const;
  // Nudges b's trunk by a coordinate descent of TrunkNudgeCost from the last
  // key's nudge (within ±0.08 rad and ±0.02 m of it, ±0.8 rad yaw, ±0.3 rad
  // pitch and ±0.15 m shift in all); keying->last becomes b's nudge.
  void NudgeTrunk(BodyTargets* b, BodyKeying* keying) const;
  // Completes `b` (wrists on the bat held at t, trunk nudged, head toward
  // `look`) and adds it as a key.
  void AddBodyKey(double t, BodyTargets& b, const Eigen::Vector3d& look, BodyKeying* keying);
  // Keys of the swing every T/10 through the follow-through, the finish and
  // (ball in play) the run.
  void BuildSwingKeys(BodyKeying* keying);
  // The targets at t in the world frame, reach-assisted, all but the elbow
  // poles; `hands_free` is the share of the keyed (free) wrists, `pose` the
  // pose solved from them (shoulders and wrists final).
  BodyTargets WorldTargetsAt(double t, double* hands_free, Pose3d* pose) const;
  // The natural bend direction of an elbow (before transport).
  Eigen::Vector3d PreferredBend(const BodyTargets& world, double hands_free, bool left_arm) const;
  // Fills the elbow bend tables.
  void BuildElbowBends();
  // Keys of the run to first base from the first step (ball in play),
  // starting from the follow-through's last key `finish`.
  void BuildRun(const BodyTargets& finish);

  BatterSpec spec_;
  BatterStyle style_;
  BodyProportions proportions_;
  BallFlight pitch_;
  std::optional<BatSwing> swing_;
  bool swings_ = true;
  std::optional<BatBallContact> contact_;
  std::optional<BattedBall> batted_;
  std::optional<DroppedBat> dropped_;
  PlayOutcome outcome_ = PlayOutcome::kNoSwing;

  std::optional<double> leg_lift_s_, foot_down_s_, swing_start_s_, first_step_s_;
  double release_s_ = 0;     // bat let go (in play)
  double hands_free_s_ = 0;  // wrists fully on their own keys

  KeyframedBody body_;                           // local frame; ankles and wrists overridden
  Eigen::Vector3d left_rest_, right_rest_;       // stance ankle positions (local)
  Eigen::Vector3d front_down_;                   // lead ankle after the stride (local)
  Eigen::Vector3d pelvis_stance_, pelvis_down_;  // pelvis in the stance / at foot down (local)
  std::vector<FootMove> left_moves_, right_moves_;
  // Elbow bend directions (world) every kBendStepS from bend_t0_.
  static constexpr double kBendStepS = 2e-3;
  double bend_t0_ = 0;
  std::vector<Eigen::Vector3d> bend_left_, bend_right_;
};

}  // namespace lego
