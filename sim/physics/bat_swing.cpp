#include "sim/physics/bat_swing.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kDegToRad = kPi / 180.0;
constexpr double kSweetSpotFromKnobM = BatState::kLengthM - BatState::kSweetSpotFromTipM;

// C2 "smootherstep" on [0, 1], clamped outside.
double Smoother(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (6 * x - 15) + 10);
}

// Integral of the hands' normalised angular-speed profile beta s - (beta-1) s²
// from 0 to s.
double HandProfileIntegral(double beta, double s) {
  return beta * s * s / 2 - (beta - 1) * s * s * s / 3;
}

// Derived constants of a plan (shared by Check() and BatSwing).
struct SwingGeometry {
  Eigen::Vector3d e1, e2, normal, up_normal;
  Eigen::Vector3d cone_axis;  // the bat direction turns about it (through no point)
  double cone_tilt;           // chi: cone_axis = cos(chi) n ± sin(chi) e1
  double hand_radius;
  double hand_beta, hand_omega, bat_omega, bat_exponent;
};

// Computes the geometry; on a broken plan returns false and names the field
// and the problem.
bool Derive(const SwingPlan& p, SwingGeometry* g, std::string* field, std::string* what,
            double* got) {
  const Eigen::Vector3d ray = p.target_m - p.pivot_m;
  const double reach = ray.norm();
  g->hand_radius = reach - kSweetSpotFromKnobM;
  if (!(g->hand_radius >= 0.05 && g->hand_radius <= 0.9)) {
    *field = "pivot_m";
    *what =
        "the hands' radius at contact, |target_m - pivot_m| - 0.711 m, must be in [0.05, 0.9] m";
    *got = g->hand_radius;
    return false;
  }
  g->e1 = ray / reach;
  if (std::abs(g->e1.z()) > std::cos(18 * kDegToRad)) {
    *field = "target_m";
    *what =
        "the bat at contact (pivot_m to target_m) must be at least 18 deg from vertical; z share";
    *got = g->e1.z();
    return false;
  }
  // Horizontal perpendicular to the bat, in the swing's forward sense: a
  // right-hander turns counter-clockwise seen from above.
  Eigen::Vector3d heading(g->e1.x(), g->e1.y(), 0);
  heading.normalize();
  Eigen::Vector3d k = Eigen::Vector3d::UnitZ().cross(heading);
  if (p.side == BatterSide::kLeft) k = -k;
  Eigen::Vector3d w = g->e1.cross(k);
  if (w.z() < 0) w = -w;
  const double sin_attack = std::sin(p.attack_angle_deg * kDegToRad);
  if (std::abs(sin_attack) > 0.999 * w.z()) {
    *field = "attack_angle_deg";
    *what = "unreachable for the bat's tilt at contact";
    *got = p.attack_angle_deg;
    return false;
  }
  const double mu = std::asin(sin_attack / w.z());
  g->e2 = std::cos(mu) * k + std::sin(mu) * w;
  g->normal = g->e1.cross(g->e2).normalized();
  g->up_normal = g->normal.z() >= 0 ? g->normal : Eigen::Vector3d(-g->normal);

  const double big_s = p.hand_peak_phase;
  g->hand_beta = 2 * big_s / (2 * big_s - 1);
  const double speed = MphToMps(p.bat_speed_mph);
  const double hand_sweep = p.hand_sweep_deg * kDegToRad;
  const double bat_sweep = p.bat_sweep_deg * kDegToRad;
  g->hand_omega = hand_sweep / (p.duration_s * HandProfileIntegral(g->hand_beta, 1.0));
  g->bat_omega = (speed - g->hand_radius * g->hand_omega) / kSweetSpotFromKnobM;
  if (!(g->bat_omega > g->hand_omega)) {
    *field = "hand_sweep_deg";
    *what =
        "the hands turn too fast for bat_speed_mph (the bat must turn faster than the hands at "
        "contact)";
    *got = p.hand_sweep_deg;
    return false;
  }
  // The bat's direction turns about a = cos(chi) n + sign sin(chi) e1: at
  // contact it moves along e2 at cos(chi) times the turning rate; a turn of
  // -bat_sweep from contact lifts it out of the plane (toward up) by
  // asin(sin(chi) cos(chi) (1 - cos(bat_sweep))), the loaded lift.
  const double lift_room = 0.5 * (1 - std::cos(bat_sweep));
  const double sin_2chi = std::sin(p.loaded_bat_lift_deg * kDegToRad) / lift_room;
  if (!(sin_2chi <= 1.0)) {
    *field = "loaded_bat_lift_deg";
    *what = "too large for bat_sweep_deg (at most asin((1 - cos(bat_sweep_deg)) / 2))";
    *got = p.loaded_bat_lift_deg;
    return false;
  }
  g->cone_tilt = 0.5 * std::asin(sin_2chi);
  const double up_sign = g->normal.z() >= 0 ? 1.0 : -1.0;
  g->cone_axis = std::cos(g->cone_tilt) * g->normal + up_sign * std::sin(g->cone_tilt) * g->e1;
  g->bat_exponent = g->bat_omega * p.duration_s / (bat_sweep * std::cos(g->cone_tilt)) - 1;
  if (!(g->bat_exponent >= 0.2)) {
    *field = "bat_sweep_deg";
    *what =
        "too large for bat_speed_mph and duration_s (the bat's angular speed would not rise "
        "to its peak at contact)";
    *got = p.bat_sweep_deg;
    return false;
  }
  return true;
}

}  // namespace

double BatState::RadiusAt(double s) const {
  const double x = std::clamp((s - kTaperBeginS) / (kTaperEndS - kTaperBeginS), 0.0, 1.0);
  const double w = x * x * (3 - 2 * x);
  return kKnobRadiusM + (kBarrelRadiusM - kKnobRadiusM) * w;
}

BatState RotateBat(const BatState& bat, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                   double angle_rad) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  BatState out;
  out.knob_m = centre + r * (bat.knob_m - centre);
  out.tip_m = centre + r * (bat.tip_m - centre);
  return out;
}

void SwingPlan::Check() const {
  const OptionCheck check("SwingPlan");
  check.Range("contact_time_s", contact_time_s, -1e6, 1e6);
  check.Range("duration_s", duration_s, 0.05, 0.5);
  check(target_m.allFinite(), "target_m", "finite");
  check(pivot_m.allFinite(), "pivot_m", "finite");
  check.Range("bat_speed_mph", bat_speed_mph, 20, 110);
  check.Range("attack_angle_deg", attack_angle_deg, -40, 50);
  check.RangeAbove("bat_sweep_deg", bat_sweep_deg, 0, 330);
  check.Range("hand_sweep_deg", hand_sweep_deg, 0, 270);
  check.RangeAbove("hand_peak_phase", hand_peak_phase, 0.5, 1);
  check.RangeAbove("drop_phase", drop_phase, 0, 1);
  check.Range("loaded_bat_lift_deg", loaded_bat_lift_deg, 0, 89);
  check.Range("loaded_hand_radius_m", loaded_hand_radius_m, 0, 1);
  check.Range("loaded_hand_lift_m", loaded_hand_lift_m, 0, 1);
  check.Range("follow_bat_deg", follow_bat_deg, 0, 720);
  check.Range("follow_hand_deg", follow_hand_deg, 0, 720);
  check.RangeAbove("finish_time_s", finish_time_s, 0, 5);
  check.Range("finish_hand_lift_m", finish_hand_lift_m, 0, 1);
  check.Range("finish_hand_radius_m", finish_hand_radius_m, 0, 1);
  check.Range("stance_turn_deg", stance_turn_deg, -90, 90);
  check.Range("load_begin_s", load_begin_s, -1e6, 1e6);
  check.Range("load_end_s", load_end_s, load_begin_s, contact_time_s - duration_s);
  SwingGeometry g;
  std::string field, what;
  double got = 0;
  const bool derived = Derive(*this, &g, &field, &what, &got);
  check.Expect(derived, field, what, got);
}

BatSwing::BatSwing(const SwingPlan& plan) : plan_(plan) {
  plan_.Check();
  SwingGeometry g;
  std::string field, what;
  double got = 0;
  Derive(plan_, &g, &field, &what, &got);
  e1_ = g.e1;
  e2_ = g.e2;
  normal_ = g.normal;
  up_normal_ = g.up_normal;
  hand_radius_ = g.hand_radius;
  bat_omega_ = g.bat_omega;
  hand_omega_ = g.hand_omega;
  bat_exponent_ = g.bat_exponent;
  hand_beta_ = g.hand_beta;
  cone_axis_ = g.cone_axis;
  cone_rate_ = bat_omega_ / std::cos(g.cone_tilt);
}

BatSwing::Coordinates BatSwing::CoordinatesAt(double t) const {
  const SwingPlan& p = plan_;
  const double bat_sweep = p.bat_sweep_deg * kDegToRad;
  const double hand_sweep = p.hand_sweep_deg * kDegToRad;
  const double t_start = SwingStart();
  Coordinates c;
  if (t <= p.contact_time_s) {
    const double s = std::max(0.0, (t - t_start) / p.duration_s);
    c.bat_turn = -bat_sweep * (1 - std::pow(s, bat_exponent_ + 1));
    c.hand_angle = -hand_sweep *
                   (1 - HandProfileIntegral(hand_beta_, s) / HandProfileIntegral(hand_beta_, 1.0));
    const double in_plane = Smoother(s / p.drop_phase);
    c.hand_radius = hand_radius_ + (p.loaded_hand_radius_m - hand_radius_) * (1 - in_plane);
    c.hand_lift = p.loaded_hand_lift_m * (1 - in_plane);
    return c;
  }
  const double dt = t - p.contact_time_s;
  const double follow_bat = p.follow_bat_deg * kDegToRad;
  const double follow_hand = p.follow_hand_deg * kDegToRad;
  c.bat_turn = follow_bat > 0 ? follow_bat * (1 - std::exp(-dt * cone_rate_ / follow_bat)) : 0;
  c.hand_angle = (follow_hand > 0 && hand_omega_ > 0)
                     ? follow_hand * (1 - std::exp(-dt * hand_omega_ / follow_hand))
                     : 0;
  const double finish = Smoother(dt / p.finish_time_s);
  c.hand_radius = hand_radius_ + (p.finish_hand_radius_m - hand_radius_) * finish;
  c.hand_lift = p.finish_hand_lift_m * finish;
  return c;
}

BatState BatSwing::FromCoordinates(const Coordinates& c) const {
  auto in_plane = [&](double angle) -> Eigen::Vector3d {
    return std::cos(angle) * e1_ + std::sin(angle) * e2_;
  };
  const Eigen::Vector3d dir = (Eigen::AngleAxisd(c.bat_turn, cone_axis_) * e1_).normalized();
  BatState b;
  b.knob_m = plan_.pivot_m + c.hand_radius * in_plane(c.hand_angle) + c.hand_lift * up_normal_;
  b.tip_m = b.knob_m + BatState::kLengthM * dir;
  return b;
}

BatState BatSwing::BatAt(double t) const {
  const BatState b = FromCoordinates(CoordinatesAt(t));
  if (t >= plan_.load_end_s || plan_.stance_turn_deg == 0) return b;
  double share = 1.0;  // of the stance turn still applied
  if (t > plan_.load_begin_s) {
    share = 1 - Smoother((t - plan_.load_begin_s) / (plan_.load_end_s - plan_.load_begin_s));
  }
  return RotateBat(b, plan_.pivot_m, normal_, share * plan_.stance_turn_deg * kDegToRad);
}

Eigen::Vector3d BatSwing::PointVelocityAt(double t, double s) const {
  constexpr double h = 1e-6;
  return (BatAt(t + h).PointAt(s) - BatAt(t - h).PointAt(s)) / (2 * h);
}

double BatSwing::AngularSpeedAt(double t) const {
  constexpr double h = 1e-6;
  return (BatAt(t + h).Axis() - BatAt(t - h).Axis()).norm() / (2 * h);
}

// ---------------------------------------------------------------------------

DroppedBat::DroppedBat(double t0, const BatState& bat, const Eigen::Vector3d& knob_velocity_m_s,
                       const Eigen::Vector3d& tip_velocity_m_s)
    : t0_(t0), bat0_(bat) {
  constexpr double sb = BatState::kBalanceS;
  constexpr double length = BatState::kLengthM;
  com0_ = bat.PointAt(sb);
  com_velocity_ = knob_velocity_m_s + sb * (tip_velocity_m_s - knob_velocity_m_s);
  const Eigen::Vector3d d = bat.Axis();
  omega_ = d.cross(tip_velocity_m_s - knob_velocity_m_s) / length;

  auto clearance = [&](const BatState& b) {
    return std::min(b.knob_m.z() - BatState::kKnobRadiusM, b.tip_m.z() - BatState::kBarrelRadiusM);
  };
  // First time an end reaches the ground: 1 ms scan, then bisection.
  t_ground_ = t0;
  if (clearance(bat) > 0) {
    double lo = t0, hi = t0;
    constexpr double kStep = 1e-3;
    for (int i = 1; i <= 20000; ++i) {
      hi = t0 + i * kStep;
      if (clearance(FlightAt(hi)) <= 0) break;
      lo = hi;
    }
    for (int i = 0; i < 60 && hi - lo > 1e-10; ++i) {
      const double mid = 0.5 * (lo + hi);
      (clearance(FlightAt(mid)) > 0 ? lo : hi) = mid;
    }
    t_ground_ = lo;  // last time with both ends above the ground
  }
  ground_state_ = FlightAt(t_ground_);
  const double knob_gap = ground_state_.knob_m.z() - BatState::kKnobRadiusM;
  const double tip_gap = ground_state_.tip_m.z() - BatState::kBarrelRadiusM;
  knob_down_ = knob_gap <= tip_gap;
  const Eigen::Vector3d end = knob_down_ ? ground_state_.knob_m : ground_state_.tip_m;
  const Eigen::Vector3d other = knob_down_ ? ground_state_.tip_m : ground_state_.knob_m;
  const double r_other = knob_down_ ? BatState::kBarrelRadiusM : BatState::kKnobRadiusM;
  const Eigen::Vector3d a = other - end;
  Eigen::Vector3d horizontal(a.x(), a.y(), 0);
  if (horizontal.norm() < 1e-9) horizontal = Eigen::Vector3d::UnitX();
  horizontal.normalize();
  tip_axis_ = horizontal.cross(Eigen::Vector3d::UnitZ());
  const double rise = std::clamp(a.z() / length, -1.0, 1.0);
  const double e0 = std::asin(rise);
  // The other end comes to rest on its own radius, the touching end on its own.
  const double e_final = std::asin(std::clamp((r_other - end.z()) / length, -1.0, 1.0));
  tip_angle_ = std::min(0.0, e_final - e0);
  t_rest_ = t_ground_ + 0.25 + 0.35 * std::abs(tip_angle_) / (kPi / 2);
}

BatState DroppedBat::FlightAt(double t) const {
  const double tau = t - t0_;
  const Eigen::Vector3d com =
      com0_ + com_velocity_ * tau - 0.5 * kStandardGravity * tau * tau * Eigen::Vector3d::UnitZ();
  Eigen::Vector3d d = bat0_.Axis();
  const double w = omega_.norm();
  if (w > 0) d = Eigen::AngleAxisd(w * tau, omega_ / w) * d;
  BatState b;
  b.knob_m = com - BatState::kBalanceS * BatState::kLengthM * d;
  b.tip_m = b.knob_m + BatState::kLengthM * d;
  return b;
}

BatState DroppedBat::BatAt(double t) const {
  if (t <= t0_) return bat0_;
  if (t <= t_ground_) return FlightAt(t);
  const double x = std::min(1.0, (t - t_ground_) / (t_rest_ - t_ground_));
  const double angle = tip_angle_ * x * x;  // falls over, accelerating
  const Eigen::Vector3d end = knob_down_ ? ground_state_.knob_m : ground_state_.tip_m;
  BatState b = RotateBat(ground_state_, end, tip_axis_, angle);
  // Keep the exact length: rebuild the free end from the touching one.
  if (knob_down_) {
    b.tip_m = b.knob_m + BatState::kLengthM * (b.tip_m - b.knob_m).normalized();
  } else {
    b.knob_m = b.tip_m + BatState::kLengthM * (b.knob_m - b.tip_m).normalized();
  }
  return b;
}

}  // namespace lego
