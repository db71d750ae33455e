#pragma once

#include <Eigen/Core>

#include "sim/physics/bat_side.h"

namespace lego {

// A rigid, round, tapered wooden bat of fixed size: 34 in long, a handle of
// 1.2 cm radius at the knob end, a barrel of 2.625 in diameter toward the head.
// The state is the two end points of its axis; every state a simulator hands
// out keeps |tip_m - knob_m| == kLengthM (to rounding).
struct BatState {
  static constexpr double kLengthM = 34 * 0.0254;               // 0.8636 m
  static constexpr double kKnobRadiusM = 0.012;                 // handle radius
  static constexpr double kBarrelRadiusM = 2.625 * 0.0254 / 2;  // 0.0333 m
  // Where the handle starts to widen / the barrel reaches full size (fraction
  // of the length from the knob).
  static constexpr double kTaperBeginS = 0.30;
  static constexpr double kTaperEndS = 0.72;
  // The sweet spot (and the point where bat speed is measured): 6 in from the
  // head.
  static constexpr double kSweetSpotFromTipM = 6 * 0.0254;
  static constexpr double kSweetSpotS = 1.0 - kSweetSpotFromTipM / kLengthM;
  // Balance point (centre of mass), fraction of the length from the knob.
  static constexpr double kBalanceS = 0.67;

  Eigen::Vector3d knob_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d tip_m{0, 0, kLengthM};

  // Radius of the bat's surface around the axis at fraction s of the length
  // (0 knob .. 1 tip, clamped): kKnobRadiusM up to kTaperBeginS, a C1
  // smoothstep taper to kBarrelRadiusM at kTaperEndS, kBarrelRadiusM beyond.
  // Monotone non-decreasing in s.
  double RadiusAt(double s) const;
  // knob_m + s (tip_m - knob_m); s is not clamped.
  Eigen::Vector3d PointAt(double s) const { return knob_m + s * (tip_m - knob_m); }
  // Unit vector from the knob toward the tip.
  Eigen::Vector3d Axis() const { return (tip_m - knob_m).normalized(); }
  Eigen::Vector3d SweetSpot() const { return PointAt(kSweetSpotS); }
};

// The state of `bat` turned rigidly by `angle_rad` (right-hand rule) about the
// line through `centre` along `axis` (need not be unit; must be non-zero).
BatState RotateBat(const BatState& bat, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                   double angle_rad);

// What a swing must achieve and its shape. At contact_time_s the bat lies on
// the ray from pivot_m through target_m (the "hands' circle" centre, the knob
// and the sweet spot in a line) with the sweet spot exactly on target_m, moving
// at bat_speed_mph along a direction attack_angle_deg above horizontal. The
// swing starts duration_s earlier from the loaded position (bat tilted up and
// back behind the rear shoulder).
struct SwingPlan {
  BatterSide side = BatterSide::kRight;
  double contact_time_s = 0.7;                 // when the sweet spot reaches target_m
  double duration_s = 0.15;                    // swing start to contact
  Eigen::Vector3d target_m{0.0, 0.75, 0.80};   // sweet-spot position at contact
  Eigen::Vector3d pivot_m{-0.85, 0.45, 1.25};  // centre of the hands' circle
  double bat_speed_mph = 71.5;                 // speed of the sweet spot at contact
  double attack_angle_deg = 10;                // its direction above horizontal at contact

  // Shape (defaults give a Statcast-like swing: ~7 ft of sweet-spot path).
  // The bat's direction turns about one fixed axis, tilted from the swing
  // plane's normal toward the bat's direction at contact: a cone through the
  // contact direction, tangent to the swing plane there. Turning back from
  // contact by bat_sweep_deg gives the loaded bat, loaded_bat_lift_deg out of
  // the plane (up); the follow-through turns on and rises again.
  double bat_sweep_deg = 150;         // angle the bat turns about that axis, start to contact
  double loaded_bat_lift_deg = 55;    // bat tilt out of the swing plane at swing start
  double hand_sweep_deg = 95;         // in-plane angle the hands turn from start to contact
  double hand_peak_phase = 0.75;      // share of the swing at which the hands turn fastest
  double drop_phase = 0.7;            // share of the swing by which the hands are in the plane
  double loaded_hand_radius_m = 0.3;  // hands' distance from the circle centre at start
  double loaded_hand_lift_m = 0.2;    // hands' height above the swing plane at start
  // Follow-through: angles the bat and hands still turn after contact (reached
  // exponentially), and the hands' finish (lift, radius) reached finish_time_s
  // after contact.
  double follow_bat_deg = 170;
  double follow_hand_deg = 140;
  double finish_time_s = 0.3;
  double finish_hand_lift_m = 0.25;
  double finish_hand_radius_m = 0.25;
  // Before the swing: the load. Until load_begin_s the whole loaded bat is
  // turned forward by stance_turn_deg about the swing axis through pivot_m;
  // the turn goes to zero (C2) by load_end_s, which must not be after the
  // swing start.
  double load_begin_s = 0.2;
  double load_end_s = 0.5;
  double stance_turn_deg = 15;

  // Throws InputError naming the field when a value is not finite or breaks:
  // duration_s in [0.05, 0.5]; bat_speed_mph in [20, 110]; attack_angle_deg in
  // [-40, 50] and reachable for the bat's tilt at contact; |target - pivot|
  // minus the knob-to-sweet-spot length (the hands' radius at contact) in
  // [0.05, 0.9] m; the bat at contact not within 18 deg of vertical;
  // bat_sweep_deg in (0, 330]; loaded_bat_lift_deg in [0, 89] and at most
  // asin((1 - cos(bat_sweep_deg)) / 2); hand_sweep_deg in [0, 270];
  // hand_peak_phase in (0.5, 1]; drop_phase in (0, 1]; lifts and radii in
  // [0, 1] m; follow angles in [0, 720]; finish_time_s in (0, 5];
  // load_begin_s <= load_end_s <= contact_time_s - duration_s; the swing shape
  // needs the bat to accelerate into contact (its angular-speed exponent at
  // least 0.2) and to turn faster than the hands at contact.
  void Check() const;
};

// A planned swing as a function of time: the bat in the hands from the stance
// through the load, the swing and the follow-through (held at the finish
// afterwards). Guarantees: constant bat length (BatState invariant); at
// PlannedContactTime() the sweet spot is on plan.target_m (to rounding) and
// every point of the bat moves along the same direction, attack_angle_deg above
// horizontal, the sweet spot at bat_speed_mph; the bat's angular speed and the
// hands' speed are continuous; the bat is still (zero velocity) at the swing
// start and before the load; the hands lead (their in-plane angle is ahead of
// the bat's) through the second half of the swing; the bat's angular speed
// rises strictly from the swing start to its maximum at contact and decays
// after it.
class BatSwing {
 public:
  // Throws InputError (plan.Check()) on an invalid plan.
  explicit BatSwing(const SwingPlan& plan);

  BatState BatAt(double t) const;
  // Velocity of the bat's axis point at fraction s (0 knob .. 1 tip) at time
  // t, m/s (central difference of BatAt over ±1e-6 s).
  Eigen::Vector3d PointVelocityAt(double t, double s) const;
  // Magnitude of the bat axis's angular velocity at t, rad/s (central
  // difference over ±1e-6 s).
  double AngularSpeedAt(double t) const;

  double SwingStart() const { return plan_.contact_time_s - plan_.duration_s; }
  double PlannedContactTime() const { return plan_.contact_time_s; }
  const SwingPlan& plan() const { return plan_; }

  // Geometry of the swing (world): the hands' radius at contact, the unit bat
  // direction at contact, the unit velocity direction at contact and the swing
  // plane's unit normal (e1 x e2).
  double HandRadiusAtContact() const { return hand_radius_; }
  const Eigen::Vector3d& ContactBatDirection() const { return e1_; }
  const Eigen::Vector3d& ContactVelocityDirection() const { return e2_; }
  const Eigen::Vector3d& SwingNormal() const { return normal_; }
  // Angular speeds (rad/s) of the bat and the hands about the swing normal at
  // contact.
  double BatAngularSpeedAtContact() const { return bat_omega_; }
  double HandAngularSpeedAtContact() const { return hand_omega_; }

 private:
  // The swing's coordinates at t (without the stance turn).
  struct Coordinates {
    double bat_turn;  // about cone_axis_, 0 at contact
    double hand_angle, hand_radius, hand_lift;
  };
  Coordinates CoordinatesAt(double t) const;
  BatState FromCoordinates(const Coordinates& c) const;

  SwingPlan plan_;
  Eigen::Vector3d e1_, e2_, normal_, up_normal_;
  double hand_radius_ = 0;
  double bat_omega_ = 0, hand_omega_ = 0;
  double bat_exponent_ = 1;
  double hand_beta_ = 3;  // hands' angular speed ∝ beta s - (beta - 1) s²
  Eigen::Vector3d cone_axis_;
  double cone_rate_ = 0;  // turning rate about cone_axis_ at contact, rad/s
};

// A bat let go of: a free rigid body (its centre of mass on a ballistic path,
// its axis turning at a constant rate about the angular velocity it had) until
// one end touches the ground, then it tips over that end onto the ground and
// lies there. Guarantees: constant length; continuous position; no end ever
// below its own radius above the ground (z = 0); at rest from RestTime() on.
class DroppedBat {
 public:
  // Released at `t0` in state `bat` with knob and tip velocities (m/s); the
  // velocities' components along the axis are averaged (rigid body).
  DroppedBat(double t0, const BatState& bat, const Eigen::Vector3d& knob_velocity_m_s,
             const Eigen::Vector3d& tip_velocity_m_s);

  // The state at t; the release state before t0.
  BatState BatAt(double t) const;
  double ReleaseTime() const { return t0_; }
  double GroundTime() const { return t_ground_; }
  double RestTime() const { return t_rest_; }

 private:
  BatState FlightAt(double t) const;

  double t0_;
  BatState bat0_;
  Eigen::Vector3d com0_, com_velocity_, omega_;
  double t_ground_, t_rest_;
  bool knob_down_ = true;     // which end touched first
  BatState ground_state_;     // state at t_ground_
  Eigen::Vector3d tip_axis_;  // horizontal axis of the tipping-over rotation
  double tip_angle_ = 0;      // angle turned while tipping over
};

}  // namespace lego
