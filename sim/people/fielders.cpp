#include "sim/people/fielders.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <pcg_random.hpp>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

// A PCG stream keyed by (seed, purpose).
pcg32 Stream(uint64_t seed, uint64_t purpose) {
  const uint64_t key = SplitMix64(SplitMix64(seed) ^ purpose);
  return pcg32(key, SplitMix64(key ^ purpose));
}
constexpr uint64_t kCatcherPurpose = 0xca7c4e2f1e1d0001ull;
constexpr uint64_t kUmpirePurpose = 0x0e1e1d5e7b0a2d02ull;

double Uniform(pcg32& rng, double a, double b) {
  return a + (b - a) * (static_cast<double>(rng()) / 4294967296.0);
}

double SmoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

void CheckHeight(const std::string& where, double h) {
  if (!(std::isfinite(h) && h >= 1.5 && h <= 2.2)) {
    throw InputError(where, fmt::format("must be finite and in [1.5, 2.2] m (got {:g})", h));
  }
}

// Highest pelvis height (pelvis at xy, facing +y) with both ankles within
// frac of the leg's reach.
double PelvisZ(const BodyProportions& p, const Eigen::Vector2d& xy, const Eigen::Vector3d& left,
               const Eigen::Vector3d& right, double frac) {
  const double reach = frac * (p.Thigh() + p.Shank());
  double z = 1e9;
  for (int side : {-1, 1}) {
    const Eigen::Vector3d& a = side < 0 ? left : right;
    const double dx = xy.x() + side * 0.5 * p.HipWidth() - a.x(), dy = xy.y() - a.y();
    z = std::min(z, a.z() + std::sqrt(std::max(0.0, reach * reach - dx * dx - dy * dy)));
  }
  return z;
}

}  // namespace

CatcherMotion::CatcherMotion(double height_m, const Eigen::Vector3d& glove_target_m,
                             double catch_time_s, Hand glove_hand, uint64_t seed)
    : glove_target_m_(glove_target_m),
      catch_time_s_(catch_time_s),
      glove_left_(glove_hand == Hand::kLeft) {
  CheckHeight("CatcherMotion.height_m", height_m);
  if (!glove_target_m.allFinite()) {
    throw InputError("CatcherMotion.glove_target_m", "must be finite");
  }
  if (!std::isfinite(catch_time_s)) {
    throw InputError("CatcherMotion.catch_time_s", "must be finite");
  }
  proportions_.height_m = height_m;
  const BodyProportions& p = proportions_;
  const double h = height_m;
  pcg32 rng = Stream(seed, kCatcherPurpose);
  const double x0 = Uniform(rng, -0.05, 0.05);
  sway_phase_ = Uniform(rng, 0, 2 * kPi);
  sway_amp_m_ = Uniform(rng, 0.004, 0.010);

  // The crouch: heels a little ahead of and wider than the hips, hips about
  // 0.55 m up, trunk leaning toward the pitcher, head up.
  crouch_.pelvis_yaw_rad = crouch_.trunk_yaw_rad = 0;  // facing the pitcher (+y)
  crouch_.trunk_pitch_rad = 0.42;
  crouch_.head_pitch_rad = -0.38;
  crouch_.left_ankle_m = Eigen::Vector3d(x0 - 0.16 * h, -0.80, p.AnkleHeight());
  crouch_.right_ankle_m = Eigen::Vector3d(x0 + 0.16 * h, -0.80, p.AnkleHeight());
  const Eigen::Vector2d xy(x0, -0.95);
  crouch_.pelvis_m << xy, std::min(0.55 + 0.1 * (h - 1.85), PelvisZ(p, xy, crouch_.left_ankle_m,
                                                                    crouch_.right_ankle_m, 0.9));
  crouch_.left_knee_pole = Eigen::Vector3d(-0.7, 1, 0.3);
  crouch_.right_knee_pole = Eigen::Vector3d(0.7, 1, 0.3);
  const double glove_side = glove_left_ ? -1 : 1;  // +x is the catcher's right
  rest_glove_m_ = Eigen::Vector3d(x0 + 0.06 * glove_side, -0.42, 0.40 * h);
  // Bare hand tucked beside the throwing-side knee.
  const Eigen::Vector3d bare =
      crouch_.pelvis_m + Eigen::Vector3d(-glove_side * 0.15 * h, 0.20, 0.0);
  // Body adjustment for the catch: shift the hips toward the ball, then
  // choose lean and sideways tilt (grid search) that bring the glove
  // shoulder comfortably within reach of the catch point.
  catch_shift_m_ = Eigen::Vector3d(std::clamp(0.35 * (glove_target_m.x() - x0), -0.18, 0.18), 0,
                                   std::clamp(0.25 * (glove_target_m.z() - 1.0), 0.0, 0.12));
  {
    const double reach = 0.85 * (p.UpperArm() + p.Forearm() + GloveHoldDistance());
    const int shoulder =
        CocoIndex(glove_left_ ? CocoJoint::kLeftShoulder : CocoJoint::kRightShoulder);
    double best = 1e18;
    for (int i = 0; i <= 16; ++i) {
      for (int k = 0; k <= 16; ++k) {
        BodyTargets b = crouch_;
        b.pelvis_m += catch_shift_m_;
        const double lean = -0.25 + 0.9 * i / 16.0, roll = -0.5 + 1.0 * k / 16.0;
        b.trunk_pitch_rad += lean;
        b.trunk_roll_rad += roll;
        const double d = (SolvePose(p, b)[shoulder] - glove_target_m).norm();
        const double cost = 100 * std::max(0.0, d - reach) + 0.1 * (lean * lean + roll * roll);
        if (cost < best) best = cost, catch_lean_rad_ = lean, catch_roll_rad_ = roll;
      }
    }
  }
  if (glove_left_) {
    crouch_.right_wrist_m = bare;
    crouch_.right_elbow_pole = Eigen::Vector3d(1, -0.3, -0.5);
    crouch_.left_elbow_pole = Eigen::Vector3d(-1, 0, -0.6);
  } else {
    crouch_.left_wrist_m = bare;
    crouch_.left_elbow_pole = Eigen::Vector3d(-1, -0.3, -0.5);
    crouch_.right_elbow_pole = Eigen::Vector3d(1, 0, -0.6);
  }
}

Eigen::Vector3d CatcherMotion::GloveCentreTarget(double t) const {
  constexpr double kReachS = 0.30, kGiveS = 0.25;
  const double w = SmoothStep((t - (catch_time_s_ - kReachS)) / kReachS);
  Eigen::Vector3d g = rest_glove_m_ + w * (glove_target_m_ - rest_glove_m_);
  // After the catch the glove gives 8 cm toward the body and 3 cm down.
  const double give = SmoothStep((t - catch_time_s_) / kGiveS);
  g += give * Eigen::Vector3d(0, -0.08, -0.03);
  return g;
}

BodyTargets CatcherMotion::TargetsAt(double t) const {
  BodyTargets b = crouch_;
  // Shift and lean toward the pitch as the glove goes to it (feet planted).
  const double w = SmoothStep((t - (catch_time_s_ - 0.30)) / 0.30);
  b.pelvis_m += w * catch_shift_m_;
  b.trunk_pitch_rad += w * catch_lean_rad_;
  b.trunk_roll_rad += w * catch_roll_rad_;
  b.pelvis_m.x() += sway_amp_m_ * std::sin(2 * kPi * 0.3 * t + sway_phase_);
  b.pelvis_m.z() += 0.4 * sway_amp_m_ * std::sin(2 * kPi * 0.23 * t + 2 * sway_phase_);
  const double leg = proportions_.Thigh() + proportions_.Shank();
  b.pelvis_m.z() = std::min(b.pelvis_m.z(), PelvisZ(proportions_, b.pelvis_m.head<2>(),
                                                    b.left_ankle_m, b.right_ankle_m, 0.95) -
                                                1e-3 * leg);

  // Glove wrist so that the glove centre (wrist + c along the forearm) is on
  // its path: fixed-point iterations through the IK (c is small).
  const Eigen::Vector3d g = GloveCentreTarget(t);
  const double c = GloveHoldDistance();
  Eigen::Vector3d& wrist = glove_left_ ? b.left_wrist_m : b.right_wrist_m;
  const int shoulder =
      CocoIndex(glove_left_ ? CocoJoint::kLeftShoulder : CocoJoint::kRightShoulder);
  const int elbow = CocoIndex(glove_left_ ? CocoJoint::kLeftElbow : CocoJoint::kRightElbow);
  wrist = b.pelvis_m;  // placeholder for the first solve (only the shoulder is used)
  Eigen::Vector3d s = SolvePose(proportions_, b)[shoulder];
  Eigen::Vector3d u = (g - s).normalized();
  for (int i = 0; i < 6; ++i) {
    wrist = g - c * u;
    const Pose3d pose = SolvePose(proportions_, b);
    const Eigen::Vector3d next = (g - pose[elbow]).normalized();
    if ((next - u).norm() < 1e-12) break;
    u = next;
  }
  wrist = g - c * u;
  return b;
}

Pose3d CatcherMotion::PoseAt(double t) const { return SolvePose(proportions_, TargetsAt(t)); }

Eigen::Vector3d CatcherMotion::GloveAt(double t) const {
  const Pose3d pose = PoseAt(t);
  const Eigen::Vector3d w =
      pose[CocoIndex(glove_left_ ? CocoJoint::kLeftWrist : CocoJoint::kRightWrist)];
  const Eigen::Vector3d e =
      pose[CocoIndex(glove_left_ ? CocoJoint::kLeftElbow : CocoJoint::kRightElbow)];
  return w + GloveHoldDistance() * (w - e).normalized();
}

UmpireMotion::UmpireMotion(double height_m, bool batter_right_handed, double set_time_s,
                           uint64_t seed)
    : set_time_s_(set_time_s) {
  CheckHeight("UmpireMotion.height_m", height_m);
  if (!std::isfinite(set_time_s)) throw InputError("UmpireMotion.set_time_s", "must be finite");
  proportions_.height_m = height_m;
  const BodyProportions& p = proportions_;
  const double h = height_m;
  pcg32 rng = Stream(seed, kUmpirePurpose);
  const double slot_x = (batter_right_handed ? -0.25 : 0.25) + Uniform(rng, -0.04, 0.04);
  sway_phase_ = Uniform(rng, 0, 2 * kPi);
  sway_amp_m_ = Uniform(rng, 0.004, 0.012);
  const double y0 = -1.8;

  // Wide stance throughout (the feet never move); the slot-side foot a little
  // back.
  const double toward = batter_right_handed ? -1 : 1;
  BodyTargets stand;
  stand.left_ankle_m =
      Eigen::Vector3d(slot_x - 0.17 * h, y0 + 0.10 + (toward < 0 ? -0.08 : 0.0), p.AnkleHeight());
  stand.right_ankle_m =
      Eigen::Vector3d(slot_x + 0.17 * h, y0 + 0.10 + (toward > 0 ? -0.08 : 0.0), p.AnkleHeight());
  Eigen::Vector2d xy(slot_x, y0);
  stand.pelvis_m << xy, PelvisZ(p, xy, stand.left_ankle_m, stand.right_ankle_m, 0.95);
  stand.trunk_pitch_rad = 0.05;
  stand.left_knee_pole = Eigen::Vector3d(-0.4, 1, 0);
  stand.right_knee_pole = Eigen::Vector3d(0.4, 1, 0);
  {
    const Pose3d pose = SolvePose(p, stand);
    const double arm = 0.93 * (p.UpperArm() + p.Forearm());
    stand.left_wrist_m =
        pose[CocoIndex(CocoJoint::kLeftShoulder)] + Eigen::Vector3d(-0.06, 0.05, -arm);
    stand.right_wrist_m =
        pose[CocoIndex(CocoJoint::kRightShoulder)] + Eigen::Vector3d(0.06, 0.05, -arm);
    stand.left_elbow_pole = Eigen::Vector3d(-0.3, -1, 0);
    stand.right_elbow_pole = Eigen::Vector3d(0.3, -1, 0);
  }

  // The set: sits back and down, trunk forward, head up over the catcher,
  // hands on the knees.
  BodyTargets set = stand;
  xy = Eigen::Vector2d(slot_x, y0 - 0.06);
  set.pelvis_m << xy,
      std::min(0.53 * h - 0.30, PelvisZ(p, xy, set.left_ankle_m, set.right_ankle_m, 0.9));
  set.trunk_pitch_rad = 0.60;
  set.head_pitch_rad = -0.55;
  set.left_knee_pole = Eigen::Vector3d(-0.6, 1, 0.2);
  set.right_knee_pole = Eigen::Vector3d(0.6, 1, 0.2);
  {
    const Pose3d pose = SolvePose(p, set);
    set.left_wrist_m = pose[CocoIndex(CocoJoint::kLeftKnee)] + Eigen::Vector3d(0.03, -0.02, 0.07);
    set.right_wrist_m =
        pose[CocoIndex(CocoJoint::kRightKnee)] + Eigen::Vector3d(-0.03, -0.02, 0.07);
    set.left_elbow_pole = Eigen::Vector3d(-1, -0.2, 0);
    set.right_elbow_pole = Eigen::Vector3d(1, -0.2, 0);
  }
  body_.AddKey(SetStartTime(), stand);
  body_.AddKey(set_time_s_, set);
  body_.AddKey(set_time_s_ + 1.5, set);
  body_.AddKey(set_time_s_ + 2.1, stand);
}

Pose3d UmpireMotion::PoseAt(double t) const {
  BodyTargets b = body_.TargetsAt(t);
  b.pelvis_m.x() += sway_amp_m_ * std::sin(2 * kPi * 0.25 * t + sway_phase_);
  b.pelvis_m.y() += 0.5 * sway_amp_m_ * std::sin(2 * kPi * 0.19 * t + 3 * sway_phase_);
  // Keep both feet within reach while swaying (they stay planted).
  b.pelvis_m.z() = std::min(b.pelvis_m.z(), PelvisZ(proportions_, b.pelvis_m.head<2>(),
                                                    b.left_ankle_m, b.right_ankle_m, 0.965));
  return SolvePose(proportions_, b);
}

}  // namespace lego
