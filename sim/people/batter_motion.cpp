#include "sim/people/batter_motion.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <pcg_random.hpp>
#include <string>
#include <tuple>
#include <utility>

#include "tracker/core/field_geometry.h"
#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kDegToRad = kPi / 180.0;
constexpr double kPlateFrontYM = 0.4318;

// A planned miss passes at least this far from the ball (surface to surface).
constexpr double kMissClearanceM = 0.04;

// Stream purposes (the low byte of the stream key).
constexpr uint64_t kStyleStream = 1;
constexpr uint64_t kPlayStream = 2;

// Portable draws from a PCG stream keyed by (scene seed, batter id, purpose):
// the same key gives the same numbers on every platform and thread count.
class Stream {
 public:
  Stream(uint64_t seed, int batter_id, uint64_t purpose)
      : rng_(SplitMix64(seed ^ 0x6261747465726d6full),
             SplitMix64((static_cast<uint64_t>(batter_id) << 8) | purpose)) {}
  // Uniform in [0, 1), 53 random bits.
  double Uniform() {
    const uint64_t hi = rng_() >> 5, lo = rng_() >> 6;  // 27 + 26 bits
    return static_cast<double>((hi << 26) | lo) * (1.0 / 9007199254740992.0);
  }
  double Uniform(double a, double b) { return a + (b - a) * Uniform(); }
  // Normal by Box-Muller (one value per call).
  double Normal(double mu, double sigma) {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    return mu + sigma * std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
  }
  double ClampedNormal(double mu, double sigma, double lo, double hi) {
    return std::clamp(Normal(mu, sigma), lo, hi);
  }
  bool Chance(double p) { return Uniform() < p; }

 private:
  pcg32 rng_;
};

// C1 smoothstep on [0, 1], clamped.
double Smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

double Wrap(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

// Yaw (from +y toward +x) of a horizontal direction.
double YawOf(const Eigen::Vector3d& d) { return std::atan2(d.x(), d.y()); }

// Grip: wrist joint centres on the bat's axis, measured from the knob.
constexpr double kBottomHandM = 0.035;
constexpr double kTopHandM = 0.13;

// Result of one trial swing for planning.
struct Trial {
  SwingPlan plan;
  std::optional<BatBallContact> contact;
  std::optional<BatBallExit> exit;
};

}  // namespace

void BatterSpec::Check() const {
  if (batter_id < 0) {
    throw InputError("BatterSpec.batter_id", fmt::format("must be >= 0 (got {})", batter_id));
  }
  if (!(std::isfinite(height_m) && height_m >= 1.5 && height_m <= 2.2)) {
    throw InputError("BatterSpec.height_m",
                     fmt::format("must be finite and in [1.5, 2.2] m (got {:g})", height_m));
  }
  if (!(std::isfinite(timing_error_s) && std::abs(timing_error_s) <= 0.2)) {
    throw InputError(
        "BatterSpec.timing_error_s",
        fmt::format("must be finite and within [-0.2, 0.2] s (got {:g})", timing_error_s));
  }
}

BatterStyle DrawBatterStyle(uint64_t seed, int batter_id, double height_m) {
  Stream r(seed, batter_id, kStyleStream);
  const double k = height_m / 1.85;
  BatterStyle s;
  s.stance_x_m = k * r.Uniform(0.86, 0.98);
  s.stance_y_m = r.Uniform(0.15, 0.40);
  s.stance_width_m = k * r.Uniform(0.55, 0.78);
  s.crouch_m = k * r.Uniform(0.05, 0.10);
  s.lift_height_m = k * r.Uniform(0.04, 0.16);
  s.stride_m = k * r.Uniform(0.10, 0.26);
  s.stride_open_m = r.Uniform(-0.04, 0.08);
  s.lift_duration_s = r.Uniform(0.12, 0.22);
  s.stride_duration_s = r.Uniform(0.14, 0.24);
  s.foot_down_lead_s = r.Uniform(0.03, 0.07);
  s.load_turn_deg = r.Uniform(5, 20);
  s.bat_speed_mph = r.ClampedNormal(71.5, 3.5, 62, 79);
  s.swing_duration_s = r.ClampedNormal(0.150, 0.010, 0.128, 0.172);
  s.attack_angle_deg = r.ClampedNormal(10, 4.5, -2, 22);
  s.hand_lift_m = k * r.Uniform(0.12, 0.24);
  s.bat_lift_deg = r.Uniform(40, 65);
  s.release_delay_s = r.Uniform(0.15, 0.25);
  s.first_step_delay_s = r.Uniform(0.30, 0.45);
  s.run_speed_m_s = r.Uniform(7.0, 8.5);
  return s;
}

Eigen::Vector3d BatterMotion::Mirror(const Eigen::Vector3d& p) const {
  return spec_.side == BatterSide::kRight ? p : Eigen::Vector3d(-p.x(), p.y(), p.z());
}

BodyTargets BatterMotion::MirrorTargets(const BodyTargets& t) const {
  return spec_.side == BatterSide::kRight ? t : MirrorTargetsAcrossX0(t);
}

void BatterMotion::HandsOnBat(const BatState& bat_world, Eigen::Vector3d* left,
                              Eigen::Vector3d* right) const {
  const Eigen::Vector3d knob = Mirror(bat_world.knob_m);
  const Eigen::Vector3d axis = (Mirror(bat_world.tip_m) - knob).normalized();
  *left = knob + kBottomHandM * axis;
  *right = knob + kTopHandM * axis;
}

Eigen::Vector3d BatterMotion::FootAt(const std::vector<FootMove>& moves,
                                     const Eigen::Vector3d& rest, double t, double* airborne) {
  Eigen::Vector3d p = rest;
  *airborne = 0;
  for (const FootMove& m : moves) {
    if (t <= m.t0) return p;
    if (t >= m.t1) {
      p = m.p1;
      continue;
    }
    const double x = (t - m.t0) / (m.t1 - m.t0);
    *airborne = Smooth(x / 0.2) * Smooth((1 - x) / 0.2);
    return m.p0 + Smooth(x) * (m.p1 - m.p0) +
           m.lift_m * 16 * x * x * (1 - x) * (1 - x) * Eigen::Vector3d::UnitZ();
  }
  return p;
}

BatterMotion::BatterMotion(const BatterSpec& spec, const BallFlight& pitch, double release_time_s,
                           uint64_t seed)
    : spec_(spec), pitch_(pitch) {
  spec_.Check();
  if (!std::isfinite(release_time_s)) {
    throw InputError("BatterMotion release_time_s", "must be finite");
  }
  proportions_.height_m = spec_.height_m;
  proportions_.Check();
  style_ = DrawBatterStyle(seed, spec_.batter_id, spec_.height_m);
  if (!pitch_.TimeAtY(kPlateFrontYM)) {
    throw InputError("BatterMotion pitch", "never crosses the front plane of home plate");
  }
  PlaceStance();
  SwingPlan plan = PlanSwing(seed);
  // Execute with the timing error: everything of the swing shifts.
  plan.contact_time_s += spec_.timing_error_s;
  plan.load_begin_s += spec_.timing_error_s;
  plan.load_end_s += spec_.timing_error_s;
  swing_.emplace(plan);
  swings_ = spec_.intent != PlayOutcome::kNoSwing;

  // --- Contact in 3D over the whole pitch. -----------------------------------
  contact_ = FindBatBallContact(
      pitch_, [this](double t) { return HeldBatAt(t); }, pitch_.StartTime(), pitch_.EndTime());
  if (contact_ && swings_ && contact_->time_s < swing_->SwingStart()) {
    // The ball met the still, loaded bat: there was no swing.
    swings_ = false;
  }
  if (contact_) {
    batted_.emplace(HitBall(*contact_, pitch_, BattedBallOptions{}));
    outcome_ = batted_->exit.fair ? PlayOutcome::kInPlay : PlayOutcome::kFoul;
  } else {
    outcome_ = swings_ ? PlayOutcome::kSwingMiss : PlayOutcome::kNoSwing;
  }
  if (outcome_ == PlayOutcome::kInPlay) {
    release_s_ = contact_->time_s + style_.release_delay_s;
    hands_free_s_ = release_s_ + 0.25;
    const BatState at_release = swing_->BatAt(release_s_);
    dropped_.emplace(release_s_, at_release, swing_->PointVelocityAt(release_s_, 0.0),
                     swing_->PointVelocityAt(release_s_, 1.0));
    first_step_s_ = contact_->time_s + style_.first_step_delay_s;
  }

  // --- Body. -------------------------------------------------------------------
  const double t_s = swing_->SwingStart();
  foot_down_s_ = t_s - style_.foot_down_lead_s;
  leg_lift_s_ = *foot_down_s_ - style_.stride_duration_s;
  if (swings_) swing_start_s_ = t_s;
  BuildBody(release_time_s);
  BuildElbowBends();
}

void BatterMotion::PlaceStance() {
  const double k = spec_.height_m / 1.85;
  const double ankle_z = proportions_.AnkleHeight();
  const double leg = proportions_.Thigh() + proportions_.Shank();
  const double half_hip = 0.5 * proportions_.HipWidth();
  left_rest_ =
      Eigen::Vector3d(-style_.stance_x_m, style_.stance_y_m + 0.5 * style_.stance_width_m, ankle_z);
  right_rest_ =
      Eigen::Vector3d(-style_.stance_x_m, style_.stance_y_m - 0.5 * style_.stance_width_m, ankle_z);
  front_down_ = left_rest_ + Eigen::Vector3d(-style_.stride_open_m, style_.stride_m, 0);
  // Pelvis height that keeps both legs bent by the crouch.
  auto pelvis_height = [&](double pelvis_y, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double off_a = std::abs(a.y() - (pelvis_y + half_hip)) + 0.02;
    const double off_b = std::abs(b.y() - (pelvis_y - half_hip)) + 0.02;
    const double off = std::max(off_a, off_b);
    return ankle_z + std::sqrt(std::max(0.0, leg * leg - off * off)) - style_.crouch_m;
  };
  const double stance_pelvis_y = style_.stance_y_m - 0.02;
  pelvis_stance_ = Eigen::Vector3d(-style_.stance_x_m + 0.03 * k, stance_pelvis_y,
                                   pelvis_height(stance_pelvis_y, left_rest_, right_rest_));
  const double fd_pelvis_y = 0.5 * (front_down_.y() + right_rest_.y()) - 0.02;
  pelvis_down_ = Eigen::Vector3d(0.5 * (front_down_.x() + right_rest_.x()) + 0.03 * k, fd_pelvis_y,
                                 pelvis_height(fd_pelvis_y, front_down_, right_rest_));
}

namespace {

// Solves f(x) = 0 on [lo, hi] by a scan and bisection; `f` returns nullopt
// where undefined. Returns the root or the scanned point of smallest |f|.
template <typename F>
double SolveScan(const F& f, double lo, double hi) {
  constexpr int kScan = 12;
  double best_x = 0.5 * (lo + hi), best_abs = 1e300;
  double prev_x = 0;
  std::optional<double> prev_f;
  for (int i = 0; i <= kScan; ++i) {
    const double x = lo + (hi - lo) * i / kScan;
    const std::optional<double> fx = f(x);
    if (!fx) {
      prev_f.reset();
      continue;
    }
    if (std::abs(*fx) < best_abs) best_abs = std::abs(*fx), best_x = x;
    if (prev_f && ((*prev_f <= 0) != (*fx <= 0))) {
      double a = prev_x, b = x, fa = *prev_f;
      for (int j = 0; j < 22; ++j) {
        const double m = 0.5 * (a + b);
        const std::optional<double> fm = f(m);
        if (!fm) break;
        if ((*fm <= 0) == (fa <= 0)) {
          a = m;
          fa = *fm;
        } else {
          b = m;
        }
      }
      return 0.5 * (a + b);
    }
    prev_x = x;
    prev_f = fx;
  }
  return best_x;
}

// The swing plans of one batter against one pitch: trial swings at a contact
// depth and undercut, aimed at a spray and launch angle, and the plan for
// each intent. Draws come from the play stream in a fixed order.
class SwingPlanner {
 public:
  // `k` is the batter's height over 1.85 m, `swing_centre` (world) the
  // centre of the hands' circle.
  SwingPlanner(const BatterSpec& spec, const BatterStyle& style, const BallFlight& pitch, double k,
               const Eigen::Vector3d& swing_centre)
      : spec_(spec), style_(style), pitch_(pitch), k_(k), swing_centre_(swing_centre) {}

  // A ball put in play (fair) or fouled off: up to 6 drawn aims, the first
  // with the wanted fairness, else the first tried.
  SwingPlan Batted(Stream* play_stream, bool want_fair) const {
    Stream& play = *play_stream;
    std::optional<Trial> best;
    for (int attempt = 0; attempt < 6; ++attempt) {
      Trial t;
      if (want_fair) {
        const double spray = pull_sign_ * play.ClampedNormal(8, 16, -36, 36);
        const double launch = play.ClampedNormal(14, 16, -15, 48);
        t = Aim(spray, launch);
      } else {
        const double mode = play.Uniform();
        if (mode < 0.45) {
          // Off the top or the bottom of the bat: popped up or chopped back.
          const double sign = play.Chance(0.65) ? 1.0 : -1.0;
          t = Try(kPlateFrontYM + play.Uniform(0.05, 0.4), sign * play.Uniform(0.80, 0.93) * r_sum_,
                  true);
        } else if (mode < 0.75) {
          t = Aim(pull_sign_ * play.Uniform(50, 65), play.ClampedNormal(12, 14, -10, 40));
        } else {
          t = Aim(-pull_sign_ * play.Uniform(48, 58), play.ClampedNormal(12, 14, -10, 40));
        }
      }
      if (!best) best = t;
      if (t.exit && t.exit->fair == want_fair) {
        best = t;
        break;
      }
    }
    return best->plan;
  }

  // A swing and miss, over the top of the ball more often than under it,
  // clear of it by at least kMissClearanceM over the whole pitch (up to 8
  // widenings).
  SwingPlan Miss(Stream* play_stream) const {
    Stream& play = *play_stream;
    SwingPlan plan;
    const double sign = play.Chance(0.6) ? -1.0 : 1.0;
    double miss = r_sum_ + play.Uniform(0.05, 0.12);
    const double y_c = kPlateFrontYM + play.Uniform(0.15, 0.5);
    for (int attempt = 0; attempt < 8; ++attempt) {
      const Trial t = Try(y_c, sign * miss, false);
      plan = t.plan;
      const BatSwing s(plan);
      // Clear of the ball by at least kMissClearanceM over the whole pitch.
      if (MinimumBallBatGap(
              pitch_, [&s](double tt) { return s.BatAt(tt); }, pitch_.StartTime(),
              pitch_.EndTime()) >= kMissClearanceM) {
        break;
      }
      miss += 0.05;
    }
    return plan;
  }

  // A take: the plan of a swing through the middle (it is never started).
  SwingPlan Take() const { return Try(kPlateFrontYM + 0.3, 0.0, false).plan; }

 private:
  // The plan whose sweet spot reaches `target` at t_c: the hands' pivot on
  // the ray from the swing centre (reach clamped), attack angle by height,
  // the load timed back from the swing start.
  SwingPlan MakePlan(double t_c, const Eigen::Vector3d& target) const {
    const double k = k_;
    SwingPlan p;
    p.side = spec_.side;
    p.contact_time_s = t_c;
    p.duration_s = style_.swing_duration_s;
    p.target_m = target;
    const Eigen::Vector3d ray = target - swing_centre_;
    const double reach =
        std::clamp(ray.norm(), sweet_from_knob_ + 0.18 * k, sweet_from_knob_ + 0.42 * k);
    p.pivot_m = target - reach * ray.normalized();
    p.bat_speed_mph = style_.bat_speed_mph;
    // Low pitches get a steeper upward swing, high ones a flatter one.
    p.attack_angle_deg =
        std::clamp(style_.attack_angle_deg + 30.0 * (0.80 * k - target.z()), -8.0, 28.0);
    p.loaded_hand_lift_m = style_.hand_lift_m;
    p.loaded_bat_lift_deg = style_.bat_lift_deg;
    p.loaded_hand_radius_m = 0.30 * k;
    p.finish_hand_radius_m = 0.25 * k;
    p.finish_hand_lift_m = 0.25 * k;
    p.stance_turn_deg = style_.load_turn_deg;
    const double t_s = t_c - p.duration_s;
    const double t_fd = t_s - style_.foot_down_lead_s;
    const double t_ll = t_fd - style_.stride_duration_s;
    p.load_begin_s = t_ll - style_.lift_duration_s;
    p.load_end_s = t_fd;
    return p;
  }

  // A trial: the sweet spot at contact depth y_c, `undercut` below the ball's
  // centre (perpendicular to the bat and to the relative velocity); with
  // `search_contact`, the contact and exit it gives. Empty if the ball never
  // reaches y_c.
  Trial Try(double y_c, double undercut, bool search_contact) const {
    Trial tr;
    const std::optional<double> t_c = pitch_.TimeAtY(y_c);
    if (!t_c) return tr;
    const Eigen::Vector3d ball = pitch_.PositionAt(*t_c);
    Eigen::Vector3d target = ball;
    for (int it = 0; it < 2; ++it) {
      const BatSwing probe(MakePlan(*t_c, target));
      const Eigen::Vector3d u = pitch_.VelocityAt(*t_c) -
                                MphToMps(style_.bat_speed_mph) * probe.ContactVelocityDirection();
      Eigen::Vector3d up = probe.ContactBatDirection().cross(u).normalized();
      if (up.z() < 0) up = -up;
      target = ball - undercut * up;
    }
    tr.plan = MakePlan(*t_c, target);
    if (!search_contact) return tr;
    const BatSwing swing(tr.plan);
    tr.contact = FindBatBallContact(
        pitch_, [&swing](double t) { return swing.BatAt(t); }, *t_c - 0.03, *t_c + 0.01);
    if (tr.contact) {
      tr.exit = ComputeBatBallExit(*tr.contact, pitch_.spin_rad_s(), r_ball_, BattedBallOptions{});
    }
    return tr;
  }

  // Aims the contact depth at a spray angle and the undercut at a launch
  // angle (two rounds of alternating 1D solves).
  Trial Aim(double spray, double launch) const {
    double y_c = kPlateFrontYM + 0.3, undercut = 0.0;
    for (int round = 0; round < 2; ++round) {
      y_c = SolveScan(
          [&](double y) -> std::optional<double> {
            const Trial t = Try(y, undercut, true);
            if (!t.exit) return std::nullopt;
            return Wrap((t.exit->spray_angle_deg - spray) * kDegToRad);
          },
          y_lo_, y_hi_);
      undercut = SolveScan(
          [&](double d) -> std::optional<double> {
            const Trial t = Try(y_c, d, true);
            if (!t.exit) return std::nullopt;
            return t.exit->launch_angle_deg - launch;
          },
          -0.85 * r_sum_, 0.85 * r_sum_);
    }
    return Try(y_c, undercut, true);
  }

  const BatterSpec& spec_;
  const BatterStyle& style_;
  const BallFlight& pitch_;
  const double k_;
  const Eigen::Vector3d swing_centre_;
  const double r_ball_ = pitch_.options().ball_radius_m;
  const double r_sum_ = r_ball_ + BatState::kBarrelRadiusM;
  const double sweet_from_knob_ = BatState::kLengthM - BatState::kSweetSpotFromTipM;
  const double pull_sign_ = spec_.side == BatterSide::kRight ? -1.0 : 1.0;
  // Contact depths searched: from behind the plate's front to 0.6 m in front
  // of it (further out the hands would leave the batter's reach).
  const double y_lo_ = kPlateFrontYM - 0.35, y_hi_ = kPlateFrontYM + 0.6;
};

}  // namespace

SwingPlan BatterMotion::PlanSwing(uint64_t seed) const {
  Stream play(seed, spec_.batter_id, kPlayStream);
  const double k = spec_.height_m / 1.85;
  // Centre of the hands' circle: in front of the chest.
  const Eigen::Vector3d swing_centre = Mirror(pelvis_down_ + k * Eigen::Vector3d(0.10, 0.02, 0.36));
  const SwingPlanner planner(spec_, style_, pitch_, k, swing_centre);
  const PlayOutcome intent = spec_.intent;
  if (intent == PlayOutcome::kInPlay || intent == PlayOutcome::kFoul) {
    return planner.Batted(&play, intent == PlayOutcome::kInPlay);
  }
  if (intent == PlayOutcome::kSwingMiss) return planner.Miss(&play);
  return planner.Take();
}

std::optional<double> BatterMotion::ContactTime() const {
  if (!contact_) return std::nullopt;
  return contact_->time_s;
}

std::optional<double> BatterMotion::BatReleaseTime() const {
  if (!dropped_) return std::nullopt;
  return release_s_;
}

BatState BatterMotion::HeldBatAt(double t) const {
  if (!swings_) return swing_->BatAt(std::min(t, swing_->SwingStart()));
  return swing_->BatAt(t);
}

BatState BatterMotion::BatAt(double t) const {
  if (dropped_ && t >= release_s_) return dropped_->BatAt(t);
  return HeldBatAt(t);
}

Eigen::Vector3d BatterMotion::BallPositionAt(double t) const {
  if (batted_ && t >= batted_->contact.time_s) return batted_->flight.PositionAt(t);
  return pitch_.PositionAt(t);
}

namespace {

// Turns b's head toward `look` (local) from a neck trunk_len above the
// pelvis, within the neck's range.
void AimHead(BodyTargets* b, const Eigen::Vector3d& look, double trunk_len) {
  const Eigen::Vector3d neck = b->pelvis_m + Eigen::Vector3d(0, 0, trunk_len);
  const Eigen::Vector3d d = look - neck;
  b->head_yaw_rad = std::clamp(Wrap(YawOf(d) - b->trunk_yaw_rad), -1.45, 1.45);
  const double down = std::atan2(-d.z(), std::hypot(d.x(), d.y()));
  b->head_pitch_rad = std::clamp(down - 0.5 * b->trunk_pitch_rad, -0.5, 0.8);
}

// A key's pelvis and trunk, knees pointing toward the plate.
BodyTargets KeyPose(const Eigen::Vector3d& pelvis, double pelvis_yaw, double trunk_yaw,
                    double pitch, double roll) {
  BodyTargets b;
  b.pelvis_m = pelvis;
  b.pelvis_yaw_rad = pelvis_yaw;
  b.trunk_yaw_rad = trunk_yaw;
  b.trunk_pitch_rad = pitch;
  b.trunk_roll_rad = roll;
  b.left_knee_pole = Eigen::Vector3d(1, 0.25, 0);
  b.right_knee_pole = Eigen::Vector3d(1, -0.25, 0);
  return b;
}

// One anchor of the body's schedule through the swing: pelvis offset (dy, dz,
// scaled), pelvis and trunk yaw, trunk pitch and roll, rear knee pole.
struct SwingKey {
  double t, dy, dz, pelvis_yaw, trunk_yaw, pitch, roll;
  Eigen::Vector3d rear_knee;
};

// The schedule at t: linear between the anchors around t, held outside.
SwingKey NominalSwingKey(const SwingKey (&anchors)[5], double t) {
  size_t i = 0;
  while (i + 2 < std::size(anchors) && t > anchors[i + 1].t) ++i;
  const SwingKey& a0 = anchors[i];
  const SwingKey& a1 = anchors[i + 1];
  const double x = std::clamp((t - a0.t) / (a1.t - a0.t), 0.0, 1.0);
  auto mix = [x](double u, double v) { return u + x * (v - u); };
  SwingKey out{t,
               mix(a0.dy, a1.dy),
               mix(a0.dz, a1.dz),
               mix(a0.pelvis_yaw, a1.pelvis_yaw),
               mix(a0.trunk_yaw, a1.trunk_yaw),
               mix(a0.pitch, a1.pitch),
               mix(a0.roll, a1.roll),
               a0.rear_knee + x * (a1.rear_knee - a0.rear_knee)};
  return out;
}

}  // namespace

Eigen::Vector3d BatterMotion::BallLocal(double t) const {
  Eigen::Vector3d p = Mirror(BallPositionAt(t));
  p.y() = std::max(p.y(), 0.0);
  return p;
}

// A nudge's pelvis shift lets the body make room where turning alone cannot,
// e.g. for hands pulled in high and tight: the rear hand must not pass by the
// rear shoulder, where the elbow would whip around it.
double BatterMotion::TrunkNudgeCost(BodyTargets b, const TrunkNudge& n,
                                    const BodyKeying& keying) const {
  const double near = keying.near, far = keying.far;
  b.trunk_yaw_rad += n.yaw;
  b.trunk_pitch_rad += n.pitch;
  b.pelvis_m += Eigen::Vector3d(n.x, n.y, 0);
  const BodyTargets w = MirrorTargets(b);
  const Pose3d pose = SolvePose(proportions_, w);
  double c = 0.02 * (n.yaw * n.yaw + 4 * n.pitch * n.pitch) + 0.5 * (n.x * n.x + n.y * n.y);
  for (const auto& [shoulder, wrist] : {std::pair{CocoJoint::kLeftShoulder, w.left_wrist_m},
                                        std::pair{CocoJoint::kRightShoulder, w.right_wrist_m}}) {
    const double d = (wrist - pose[static_cast<int>(shoulder)]).norm();
    c += 100 * std::pow(std::max(0.0, near - d), 2) + 100 * std::pow(std::max(0.0, d - far), 2);
  }
  return c;
}

void BatterMotion::NudgeTrunk(BodyTargets* b, BodyKeying* keying) const {
  TrunkNudge& last = keying->last;
  // Coordinate descent from the previous key's nudge, within ±0.08 rad and
  // ±0.02 m of it (the nudge is smooth from key to key) and within ±0.8 rad
  // yaw, ±0.3 rad pitch and ±0.15 m shift in all.
  const TrunkNudge prev = last;
  double best = TrunkNudgeCost(*b, last, *keying);
  for (double h : {0.04, 0.02, 0.01, 0.005}) {
    for (int it = 0; it < 4; ++it) {
      bool moved = false;
      for (int axis = 0; axis < 4; ++axis) {
        for (double sign : {1.0, -1.0}) {
          TrunkNudge n = last;
          double* v[4] = {&n.yaw, &n.pitch, &n.x, &n.y};
          const double* p0[4] = {&prev.yaw, &prev.pitch, &prev.x, &prev.y};
          const bool shift = axis >= 2;
          *v[axis] += sign * (shift ? 0.25 * h : h);
          if (std::abs(*v[axis] - *p0[axis]) > (shift ? 0.02 : 0.08) + 1e-12) continue;
          if (std::abs(n.yaw) > 0.8 || std::abs(n.pitch) > 0.3 || std::abs(n.x) > 0.15 ||
              std::abs(n.y) > 0.15) {
            continue;
          }
          const double c = TrunkNudgeCost(*b, n, *keying);
          if (c < best - 1e-12) {
            best = c;
            last = n;
            moved = true;
          }
        }
      }
      if (!moved) break;
    }
  }
  b->trunk_yaw_rad += last.yaw;
  b->trunk_pitch_rad += last.pitch;
  b->pelvis_m += Eigen::Vector3d(last.x, last.y, 0);
}

void BatterMotion::AddBodyKey(double t, BodyTargets& b, const Eigen::Vector3d& look,
                              BodyKeying* keying) {
  HandsOnBat(HeldBatAt(t), &b.left_wrist_m, &b.right_wrist_m);
  NudgeTrunk(&b, keying);
  AimHead(&b, look, keying->trunk_len);
  body_.AddKey(t, b);
}

void BatterMotion::BuildSwingKeys(BodyKeying* keying) {
  const double k = spec_.height_m / 1.85;
  const double yaw0 = kPi / 2;  // facing +x (the plate) in the local frame
  const double t_s = swing_->SwingStart();
  const double t_c = swing_->PlannedContactTime();
  const double T = t_c - t_s;
  const Eigen::Vector3d contact_look = Mirror(swing_->plan().target_m);
  // Turn the shoulders toward where the hands are at contact (hands further
  // out front turn them more); 0.22 rad is the typical offset between the
  // trunk's facing and the pelvis-to-knob direction then.
  const Eigen::Vector3d knob_c = Mirror(swing_->BatAt(t_c).knob_m);
  const double turn =
      std::clamp(Wrap(YawOf(knob_c - pelvis_down_) + 0.22 - (yaw0 - 0.50)), -0.6, 0.3);
  // The body's schedule through the swing (anchors; linear in between).
  const SwingKey anchors[] = {
      {t_s, 0.0, 0.0, yaw0 + 0.05, yaw0 + 0.30, 0.32, 0.04, {1, -0.25, 0}},
      {t_s + 0.35 * T, 0.02, -0.01, yaw0 - 0.20, yaw0 + 0.15, 0.31, 0.10, {1, 0.0, 0}},
      {t_s + 0.70 * T,
       0.035,
       -0.02,
       yaw0 - 0.50,
       yaw0 - 0.15 + 0.5 * turn,
       0.30,
       0.20,
       {0.9, 0.5, 0}},
      {t_c, 0.05, -0.02, yaw0 - 0.75, yaw0 - 0.50 + turn, 0.28, 0.25, {0.6, 0.8, 0}},
      {t_c + 0.12, 0.06, -0.01, yaw0 - 0.95, yaw0 - 1.05 + 0.5 * turn, 0.22, 0.15, {0.4, 1, 0}},
  };
  // Keys every T/10 from the swing start through the follow-through.
  const double step = T / 10;
  for (double t = t_s + step; t < t_c + 0.12 + 1e-9; t += step) {
    const SwingKey sk = NominalSwingKey(anchors, t);
    BodyTargets b = KeyPose(pelvis_down_ + k * Eigen::Vector3d(0, sk.dy, sk.dz), sk.pelvis_yaw,
                            sk.trunk_yaw, sk.pitch, sk.roll);
    b.right_knee_pole = sk.rear_knee;
    AddBodyKey(t, b, t <= t_c ? BallLocal(t) : contact_look, keying);
  }
  double t_finish = t_c + 0.28;
  if (first_step_s_) t_finish = std::min(t_finish, *first_step_s_ - 0.03);
  BodyTargets finish = KeyPose(pelvis_down_ + k * Eigen::Vector3d(0, 0.06, 0.0), yaw0 - 1.05,
                               yaw0 - 1.35, 0.18, 0.05);
  finish.right_knee_pole = Eigen::Vector3d(0.3, 1, 0);
  const Eigen::Vector3d finish_look =
      batted_ ? BallLocal(t_finish) : Eigen::Vector3d(contact_look + Eigen::Vector3d(0, -1, 0));
  AddBodyKey(t_finish, finish, finish_look, keying);
  if (first_step_s_) BuildRun(finish);
}

void BatterMotion::BuildBody(double release_time_s) {
  const double k = spec_.height_m / 1.85;
  const double yaw0 = kPi / 2;  // facing +x (the plate) in the local frame
  const double t_s = swing_->SwingStart();
  const double t_c = swing_->PlannedContactTime();
  const double t_fd = *foot_down_s_;
  const double t_ll = *leg_lift_s_;
  const double t_lb = t_ll - style_.lift_duration_s;
  const double t_first = std::min(t_lb - 0.4, release_time_s - 0.5);
  const Eigen::Vector3d release_point = Mirror(pitch_.PositionAt(pitch_.StartTime()));

  // At each key the trunk's yaw and pitch and the pelvis's place are nudged
  // (rate-limited from key to key, least change first) so that each wrist
  // stays at least 0.2 m (scaled) from its shoulder and within reach: the
  // hands' path never brushes a shoulder (over 600 sampled plays the closest
  // is 0.10 m, slowly) and the arms are never straight.
  BodyKeying keying;
  keying.trunk_len = proportions_.TrunkLength();
  const double reach = proportions_.UpperArm() + proportions_.Forearm();
  keying.near = 0.20 * k;
  keying.far = reach - 0.03;

  // Stance, load (leg lift), stride to foot down.
  BodyTargets stance = KeyPose(pelvis_stance_, yaw0 + 0.10, yaw0 + 0.20, 0.30, 0.0);
  AddBodyKey(t_first, stance, release_point, &keying);
  AddBodyKey(t_lb, stance, release_point, &keying);
  // The lead foot: up to the lift peak (drawn back a little), then the stride.
  const Eigen::Vector3d peak = left_rest_ + Eigen::Vector3d(0, -0.05 * k, style_.lift_height_m);
  left_moves_.push_back({t_lb, t_ll, left_rest_, peak, 0.0});
  left_moves_.push_back({t_ll, t_fd, peak, front_down_, 0.0});
  BodyTargets lift = KeyPose(pelvis_stance_ + k * Eigen::Vector3d(0, -0.04, 0.01), yaw0 + 0.22,
                             yaw0 + 0.35, 0.32, 0.02);
  lift.left_knee_pole = Eigen::Vector3d(1, 0.3, 0.4);
  AddBodyKey(t_ll, lift, BallLocal(t_ll), &keying);
  BodyTargets down = KeyPose(pelvis_down_, yaw0 + 0.12, yaw0 + 0.32, 0.32, 0.03);
  AddBodyKey(t_fd, down, BallLocal(t_fd), &keying);
  BodyTargets loaded = KeyPose(pelvis_down_, yaw0 + 0.05, yaw0 + 0.30, 0.32, 0.04);
  AddBodyKey(t_s, loaded, BallLocal(t_s), &keying);
  if (!swings_) {
    // A take: stays loaded, then relaxes a little after the pitch has gone by.
    BodyTargets relax = loaded;
    relax.trunk_pitch_rad = 0.22;
    relax.pelvis_m.z() += 0.02 * k;
    AddBodyKey(t_c + 0.45, relax, release_point, &keying);
  } else {
    BuildSwingKeys(&keying);
  }
}

void BatterMotion::BuildRun(const BodyTargets& finish) {
  const double k = spec_.height_m / 1.85;
  const double t0 = *first_step_s_;
  const double ankle_z = proportions_.AnkleHeight();
  const double leg = proportions_.Thigh() + proportions_.Shank();
  const Eigen::Vector3d pelvis0 = finish.pelvis_m;
  Eigen::Vector3d h = Mirror(kFirstBaseM) - pelvis0;
  h.z() = 0;
  const double path_len = h.norm() - 0.3;
  h.normalize();
  const Eigen::Vector3d side = h.cross(Eigen::Vector3d::UnitZ());  // runner's right
  const double heading = YawOf(h);
  const double v_top = style_.run_speed_m_s;
  constexpr double kAccel = 0.8;    // s, time constant of the speed build-up
  constexpr double kPeriod = 0.25;  // s between successive foot lift-offs
  constexpr double kFlight = 0.42;  // s each foot is off the ground per stride
  auto distance = [&](double tau) {
    tau = std::max(0.0, tau);
    return std::min(path_len, v_top * (tau - kAccel * (1 - std::exp(-tau / kAccel))));
  };
  auto speed = [&](double tau) { return v_top * (1 - std::exp(-std::max(0.0, tau) / kAccel)); };
  const double run_z = ankle_z + 0.86 * leg;  // knees never near full extension
  auto pelvis_at = [&](double tau) {
    Eigen::Vector3d p = pelvis0 + distance(tau) * h;
    p.z() = pelvis0.z() + (run_z - pelvis0.z()) * Smooth(tau / 0.4);
    return p;
  };

  body_.AddKey(t0, finish);
  Eigen::Vector3d last_right = right_rest_, last_left = front_down_;
  int j = 0;
  double t_last = t0;
  for (; j < 40; ++j) {
    const double tj = t0 + j * kPeriod;
    const double tau = tj - t0;
    if (distance(tau) >= path_len - 0.01) break;
    const bool right_foot = j % 2 == 0;
    const double t_land = tj + kFlight;
    const double tau_mid = t_land - t0 + 0.5 * (2 * kPeriod - kFlight);
    Eigen::Vector3d land = pelvis_at(tau_mid) + (right_foot ? 0.1 : -0.1) * k * side;
    land.z() = ankle_z;
    Eigen::Vector3d& last = right_foot ? last_right : last_left;
    (right_foot ? right_moves_ : left_moves_)
        .push_back({tj, t_land, last, land, 0.10 + 0.02 * speed(tau)});
    last = land;
    t_last = t_land;
    if (j == 0) continue;
    // Body key at this lift-off: leaning into the run, arms swinging opposite
    // to the legs.
    BodyTargets b;
    b.pelvis_m = pelvis_at(tau);
    const double twist = right_foot ? 0.08 : -0.08;
    b.pelvis_yaw_rad = heading + twist;
    b.trunk_yaw_rad = heading - 1.2 * twist;
    b.trunk_pitch_rad = 0.22;
    b.trunk_roll_rad = 0;
    b.left_knee_pole = h + Eigen::Vector3d(0, 0, 0.3);
    b.right_knee_pole = b.left_knee_pole;
    const Eigen::Vector3d fwd_arm = b.pelvis_m + k * (0.28 * h + Eigen::Vector3d(0, 0, 0.30));
    const Eigen::Vector3d back_arm = b.pelvis_m + k * (-0.22 * h + Eigen::Vector3d(0, 0, 0.12));
    // Right foot lifting (swinging forward): left arm forward.
    b.left_wrist_m = (right_foot ? fwd_arm : back_arm) - 0.18 * k * side;
    b.right_wrist_m = (right_foot ? back_arm : fwd_arm) + 0.18 * k * side;
    b.head_yaw_rad = 0;
    b.head_pitch_rad = 0.1;
    body_.AddKey(tj, b);
  }
  // Arrives and stands.
  BodyTargets end;
  const double t_end = t_last + 0.5;
  end.pelvis_m = 0.5 * (last_left + last_right);
  end.pelvis_m.z() = ankle_z + 0.92 * leg;
  end.pelvis_yaw_rad = heading;
  end.trunk_yaw_rad = heading;
  end.trunk_pitch_rad = 0.05;
  end.left_knee_pole = h;
  end.right_knee_pole = h;
  end.left_wrist_m = end.pelvis_m - 0.22 * k * side + 0.05 * k * h;
  end.right_wrist_m = end.pelvis_m + 0.22 * k * side + 0.05 * k * h;
  body_.AddKey(t_end, end);
}

BodyTargets BatterMotion::WorldTargetsAt(double t, double* hands_free, Pose3d* pose_out) const {
  BodyTargets local = body_.TargetsAt(t);
  double left_air = 0, right_air = 0;
  local.left_ankle_m = FootAt(left_moves_, left_rest_, t, &left_air);
  local.right_ankle_m = FootAt(right_moves_, right_rest_, t, &right_air);
  Eigen::Vector3d held_left, held_right;
  HandsOnBat(HeldBatAt(t), &held_left, &held_right);
  double w = 0;  // share of the free (keyed) wrists
  if (dropped_ && t > release_s_) w = Smooth((t - release_s_) / (hands_free_s_ - release_s_));
  local.left_wrist_m = held_left + w * (local.left_wrist_m - held_left);
  local.right_wrist_m = held_right + w * (local.right_wrist_m - held_right);
  *hands_free = w;

  BodyTargets world = MirrorTargets(local);
  if (spec_.side == BatterSide::kLeft) std::swap(left_air, right_air);

  // A foot in the air never stretches its leg straight (the knee would snap
  // through the straight-leg singularity): within 95% of the leg, the limit
  // easing in after lift-off and out before landing. Hips depend only on the
  // pelvis.
  {
    const double leg = proportions_.Thigh() + proportions_.Shank();
    const Eigen::Vector3d r(std::cos(world.pelvis_yaw_rad), -std::sin(world.pelvis_yaw_rad), 0);
    const Eigen::Vector3d half_hip = 0.5 * proportions_.HipWidth() * r;
    for (const auto& [air, hip, ankle] :
         {std::tuple{left_air, Eigen::Vector3d(world.pelvis_m - half_hip), &world.left_ankle_m},
          std::tuple{right_air, Eigen::Vector3d(world.pelvis_m + half_hip),
                     &world.right_ankle_m}}) {
      const double limit = leg * (1 - 0.05 * air);
      const Eigen::Vector3d d = *ankle - hip;
      if (air > 0 && d.norm() > limit) *ankle = hip + limit * d.normalized();
    }
  }

  // Reach assist, so both hands stay on the bat: a wrist target beyond the
  // arm.s reach (scaled) to its shoulder (where the
  // folded elbow would whip around: its angle changes as r / (ab sin) with
  // the shoulder-wrist distance r), moves the pelvis (and so the trunk)
  // toward or away from it by the excess, lowering it if a planted leg would
  // otherwise be stretched. The two arms' corrections add, so the result is
  // continuous in time. Rare and brief: the swing keys already keep the wrists
  // 0.2 m from the shoulders where they can.
  const double upper = proportions_.UpperArm(), fore = proportions_.Forearm();
  const double max_reach = 0.97 * (upper + fore);  // a straight arm is singular too
  const double min_reach =
      std::max(std::abs(upper - fore) + 2e-3, 0.10 * proportions_.height_m / 1.85);
  const CocoJoint shoulders[2] = {CocoJoint::kLeftShoulder, CocoJoint::kRightShoulder};
  Pose3d pose = SolvePose(proportions_, world);
  for (int it = 0; it < 8; ++it) {
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
    for (int arm = 0; arm < 2; ++arm) {
      const Eigen::Vector3d wrist = arm == 0 ? world.left_wrist_m : world.right_wrist_m;
      const Eigen::Vector3d d = wrist - pose[static_cast<int>(shoulders[arm])];
      const double dist = d.norm();
      const double excess = dist - std::clamp(dist, min_reach + 1e-4, max_reach - 1e-4);
      if (excess != 0) shift += excess * d / dist;
    }
    if (shift.isZero()) break;
    world.pelvis_m += shift;
    // Planted feet stay put: lower the pelvis as far as a stretched leg needs.
    const Eigen::Vector3d r(std::cos(world.pelvis_yaw_rad), -std::sin(world.pelvis_yaw_rad), 0);
    const Eigen::Vector3d half_hip = 0.5 * proportions_.HipWidth() * r;
    const double leg = proportions_.Thigh() + proportions_.Shank() - 1e-4;
    double drop = 0;
    for (const auto& [air, hip, ankle] :
         {std::tuple{left_air, Eigen::Vector3d(world.pelvis_m - half_hip), world.left_ankle_m},
          std::tuple{right_air, Eigen::Vector3d(world.pelvis_m + half_hip), world.right_ankle_m}}) {
      const Eigen::Vector3d d = hip - ankle;
      const double horizontal = std::hypot(d.x(), d.y());
      if (air >= 1 || d.norm() <= leg || horizontal >= leg) continue;
      // Fades out (continuously) as the foot lifts off.
      drop = std::max(drop, (1 - air) * (d.z() - std::sqrt(leg * leg - horizontal * horizontal)));
    }
    world.pelvis_m.z() -= drop;
    pose = SolvePose(proportions_, world);
  }
  *pose_out = pose;
  return world;
}

Eigen::Vector3d BatterMotion::PreferredBend(const BodyTargets& world, double hands_free,
                                            bool left_arm) const {
  // Holding the bat the lead elbow points down and a little forward, the rear
  // one down and back; running both point back; always a little outward.
  const Eigen::Vector3d f(std::sin(world.trunk_yaw_rad), std::cos(world.trunk_yaw_rad), 0);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d r = f.cross(z);
  const bool lead = left_arm == (spec_.side == BatterSide::kRight);
  const Eigen::Vector3d out = left_arm ? Eigen::Vector3d(-r) : r;
  const Eigen::Vector3d hold =
      (lead ? Eigen::Vector3d(-z + 0.3 * f) : Eigen::Vector3d(-z - 0.8 * f)) + 0.3 * out;
  const Eigen::Vector3d run = -1.2 * f - 0.4 * z + 0.4 * out;
  return hold + hands_free * (run - hold);
}

void BatterMotion::BuildElbowBends() {
  // Transports each elbow's bend direction along the arm's motion: every step
  // projects the previous bend perpendicular to the new arm direction, plus a
  // weak pull (time constant ~50 ms) toward the preferred bend. The bend can
  // thus never flip, wherever the arm points, and the elbows stay smooth.
  bend_t0_ = body_.FirstTime() - 0.01;
  const double t_end = std::max(body_.LastTime(), pitch_.EndTime()) + 0.5;
  const int n = static_cast<int>(std::ceil((t_end - bend_t0_) / kBendStepS)) + 1;
  bend_left_.resize(n);
  bend_right_.resize(n);
  constexpr double kPull = 0.04;
  for (int k = 0; k < n; ++k) {
    double w = 0;
    Pose3d pose;
    const BodyTargets world = WorldTargetsAt(bend_t0_ + k * kBendStepS, &w, &pose);
    for (int arm = 0; arm < 2; ++arm) {
      const bool left = arm == 0;
      const Eigen::Vector3d d =
          ((left ? world.left_wrist_m : world.right_wrist_m) -
           pose[static_cast<int>(left ? CocoJoint::kLeftShoulder : CocoJoint::kRightShoulder)])
              .normalized();
      const Eigen::Vector3d pref = PreferredBend(world, w, left);
      std::vector<Eigen::Vector3d>& table = left ? bend_left_ : bend_right_;
      Eigen::Vector3d b = k == 0 ? pref : Eigen::Vector3d(table[k - 1] + kPull * pref.normalized());
      b -= b.dot(d) * d;
      if (b.norm() < 1e-9) b = k == 0 ? Eigen::Vector3d(d.unitOrthogonal()) : table[k - 1];
      table[k] = b.normalized();
    }
  }
}

Pose3d BatterMotion::PoseAt(double t) const {
  double w = 0;
  Pose3d pose;
  BodyTargets world = WorldTargetsAt(t, &w, &pose);
  const double x =
      std::clamp((t - bend_t0_) / kBendStepS, 0.0, static_cast<double>(bend_left_.size() - 1));
  const size_t k = std::min(static_cast<size_t>(x), bend_left_.size() - 1);
  const size_t k1 = std::min(k + 1, bend_left_.size() - 1);
  const double a = x - static_cast<double>(k);
  world.left_elbow_pole = bend_left_[k] + a * (bend_left_[k1] - bend_left_[k]);
  world.right_elbow_pole = bend_right_[k] + a * (bend_right_[k1] - bend_right_[k]);
  return SolvePose(proportions_, world);
}

}  // namespace lego
