#include "sim/people/pitcher_delivery.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <pcg_random.hpp>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kDeg = kPi / 180.0;
constexpr double kMph = 0.44704;

// A PCG stream keyed by (seed, purpose, entity).
pcg32 Stream(uint64_t seed, uint64_t purpose, int entity) {
  const uint64_t key = SplitMix64(SplitMix64(seed ^ purpose) ^ static_cast<uint64_t>(entity));
  return pcg32(key, SplitMix64(key ^ purpose));
}
constexpr uint64_t kStylePurpose = 0x5717e0f9a7c4e201ull;     // "pitcher style"
constexpr uint64_t kDeliveryPurpose = 0xde11e7e2b0a55e7dull;  // "pitcher delivery"

double Uniform(pcg32& rng, double a, double b) {
  return a + (b - a) * (static_cast<double>(rng()) / 4294967296.0);
}

// Standard normal clamped to ±2.5 (Box–Muller).
double Normal(pcg32& rng) {
  const double u1 = (static_cast<double>(rng()) + 1.0) / 4294967297.0;
  const double u2 = static_cast<double>(rng()) / 4294967296.0;
  return std::clamp(std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2), -2.5, 2.5);
}

double SmoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

Eigen::Vector3d Mx(const Eigen::Vector3d& v) { return {-v.x(), v.y(), v.z()}; }

// Pulls `target` toward `root` so that its distance d becomes
// L·(k + (1 − k)·tanh((d/L − k)/(1 − k))) once d exceeds k·L (k = 0.975):
// unchanged below, smooth (C1) at the threshold, always short of L.
void SoftReach(const Eigen::Vector3d& root, double reach, Eigen::Vector3d* target) {
  constexpr double kKnee = 0.975;
  const Eigen::Vector3d d = *target - root;
  const double x = d.norm() / reach;
  if (x <= kKnee) return;
  const double y = kKnee + (1 - kKnee) * std::tanh((x - kKnee) / (1 - kKnee));
  *target = root + d * (y / x);
}

// Horizontal facing and right-hand axes of a yaw (from +y toward +x).
Eigen::Vector3d Facing(double yaw) { return {std::sin(yaw), std::cos(yaw), 0}; }
Eigen::Vector3d RightOf(double yaw) { return {std::cos(yaw), -std::sin(yaw), 0}; }

// Trunk frame of a solved pose: right (shoulder line), up (pelvis->neck),
// forward = up x right.
struct TrunkFrame {
  Eigen::Vector3d shoulder_r, shoulder_l, neck, right, up, forward;
};
TrunkFrame FrameOf(const Pose3d& pose, const Eigen::Vector3d& pelvis) {
  TrunkFrame f;
  f.shoulder_r = pose[CocoIndex(CocoJoint::kRightShoulder)];
  f.shoulder_l = pose[CocoIndex(CocoJoint::kLeftShoulder)];
  f.neck = pose[CocoIndex(CocoJoint::kNeck)];
  f.right = (f.shoulder_r - f.shoulder_l).normalized();
  f.up = (f.neck - pelvis).normalized();
  f.forward = f.up.cross(f.right);
  return f;
}

// The throwing (right) arm from its joint angles relative to the trunk:
// abduction from the trunk's down axis toward the right, horizontal abduction
// (positive swings the arm behind the frontal plane), elbow flexion (0 =
// straight) and external rotation (direction the forearm bends: 0 forward,
// 90° up when abducted, ~170° laid back).
struct ArmPoint {
  Eigen::Vector3d elbow, wrist, ball, pole;
};
ArmPoint ArmFromAngles(const TrunkFrame& fr, double upper, double fore, double hold, double abd,
                       double hor, double flex, double rot) {
  const Eigen::Vector3d r1 = std::cos(hor) * fr.right - std::sin(hor) * fr.forward;
  const Eigen::Vector3d f1 = std::sin(hor) * fr.right + std::cos(hor) * fr.forward;
  const Eigen::Vector3d a = std::sin(abd) * r1 - std::cos(abd) * fr.up;
  const Eigen::Vector3d c = a.cross(f1);
  const Eigen::Vector3d w = std::cos(rot) * f1 + std::sin(rot) * c;
  const Eigen::Vector3d v = std::cos(flex) * a + std::sin(flex) * w;
  ArmPoint p;
  p.elbow = fr.shoulder_r + upper * a;
  p.wrist = p.elbow + fore * v;
  p.ball = p.elbow + (fore + hold) * v;
  p.pole = -w;
  return p;
}

// How the pitch type changes the arm action (small on purpose).
struct TypeArm {
  double slot_deg = 0;         // added to the arm slot
  double rotation_deg = 0;     // added to the forearm rotation at release
  double flexion_deg = 0;      // added to the elbow flexion at release
  double arm_speed = 1.0;      // hand-speed factor
  double release_shift_s = 0;  // release earlier (<0) relative to foot plant
  double extension_m = 0;      // added to the extension
};
TypeArm TypeArmFor(const std::string& type) {
  TypeArm t;
  if (type == "CU" || type == "KC" || type == "CS") {
    t.slot_deg = 5;
    t.rotation_deg = 9;
    t.flexion_deg = 5;
    t.arm_speed = 0.975;
    t.release_shift_s = -0.008;
    t.extension_m = -0.05;
  } else if (type == "SL" || type == "ST" || type == "SV") {
    t.slot_deg = -4;
    t.rotation_deg = -6;
    t.arm_speed = 0.99;
    t.release_shift_s = -0.003;
  } else if (type == "CH") {
    t.rotation_deg = -3;
    t.arm_speed = 0.955;
    t.release_shift_s = 0.004;
  } else if (type == "FS" || type == "FO") {
    t.rotation_deg = 3;
    t.arm_speed = 0.975;
  } else if (type == "SI" || type == "FT") {
    t.slot_deg = -2;
    t.rotation_deg = -4;
  } else if (type == "FC") {
    t.slot_deg = -1;
    t.rotation_deg = -3;
    t.arm_speed = 0.99;
  } else if (type == "KN") {
    t.flexion_deg = 6;
    t.arm_speed = 0.85;
    t.extension_m = -0.08;
  }
  return t;
}

// Monotone cubic Hermite tangent (Fritsch–Butland), as in KeyframedBody.
double MonotoneTangent(double d0, double d1, double h0, double h1) {
  if (d0 * d1 <= 0) return 0;
  return 3 * (h0 + h1) / ((2 * h1 + h0) / d0 + (h1 + 2 * h0) / d1);
}

// Arm acceleration (maximum external rotation to release), s, and how far the
// forearm is laid back at MER beyond its release rotation, degrees.
constexpr double kAccelerationS = 0.030;
constexpr double kMerLaybackDeg = 65;

// The release-velocity correction fades out this long after release, s.
constexpr double kCorrectionAfterS = 0.04;

// Elbow extension rate at release, rad/s.
constexpr double kReleaseFlexionRate = -4.0;

// Nominal hand (ball-in-hand) speed at release: 0.9 × a 94 mph fastball.
constexpr double kHandSpeedMps = 0.9 * 94.0 * kMph;

// Per-pitcher and per-pitch draws the delivery's keys depend on: rubber
// position and stride direction (m), tempo factor, release jitter (m).
struct DeliveryDraws {
  double rubber_x_m, stride_x_m, tempo_jitter, extension_jitter_m, height_jitter_m;
};

// A release lean's result: cost (height miss, then distance from a 31° lean),
// pelvis, throwing-arm abduction and rotation, ball.
struct ReleaseCandidate {
  double cost;
  Eigen::Vector3d pelvis;
  double abd, rot;
  Eigen::Vector3d ball;
};

// The body keys of one right-handed delivery, phase by phase (set, windup
// rocker and pivot, leg peak, release, foot plant, stride, arm acceleration,
// release, follow-through), and the throwing arm's angles at release. The
// constructor fixes the timeline and the places; each phase appends its keys
// in time order within the phase.
class DeliveryKeyer {
 public:
  DeliveryKeyer(const PitcherSpec& spec, const PitcherStyle& style, const BodyProportions& p,
                const DeliveryDraws& draws, double hold)
      : spec_(spec), style_(style), p_(p), d_(draws), hold_(hold) {}

  // All keys, unsorted, in the order the phases add them.
  std::vector<std::pair<double, BodyTargets>> BuildKeys() {
    const BodyTargets set = SetKey();
    if (windup_) WindupKeys(set);
    Eigen::Vector3d peak_knee;
    const BodyTargets peak = PeakKey(&peak_knee);
    BodyTargets rel = SolveRelease();
    BodyTargets plant = PlantTargets(rel);
    GloveTowardPlate(&plant, 0.80, 0.15);
    EarlyStrideKey(peak, peak_knee, plant);
    LateStrideKey(peak, plant);
    LookHome(&plant);
    keys_.push_back({foot_plant_s_, plant});
    AccelerationKeys(plant, rel);
    ReleaseKey(&rel);
    FollowThroughKeys(rel);
    return keys_;
  }

  // The timeline (scene clock) and the release arm angles.
  double FirstMovementTime() const { return t0_; }
  double FootPlantTime() const { return foot_plant_s_; }
  double ReleaseTime() const { return release_s_; }
  double MerTime() const { return mer_s_; }
  double HandBreakTime() const { return hand_break_; }
  double Tempo() const { return te_; }
  std::array<double, 4> ArmRelease() const { return {abd_r_, hor_r_, flex_r_, rot_r_}; }

 private:
  // Ankle position on the mound at (x, y).
  Eigen::Vector3d AtGround(double x, double y) const {
    return Eigen::Vector3d(x, y, MoundGeometry::HeightAt(x, y) + ankle_);
  }
  // Highest pelvis z (at pelvis xy and yaw) with each listed ankle within
  // frac·leg of its hip; side +1 = right leg, -1 = left leg.
  double PelvisZFor(const Eigen::Vector2d& xy, double yaw,
                    std::initializer_list<std::pair<int, Eigen::Vector3d>> legs,
                    double frac) const {
    double z = 1e9;
    for (const auto& [side, a] : legs) {
      const Eigen::Vector3d hip =
          Eigen::Vector3d(xy.x(), xy.y(), 0) + side * half_hip_ * RightOf(yaw);
      const double horiz = std::hypot(hip.x() - a.x(), hip.y() - a.y());
      const double reach = frac * leg_;
      z = std::min(z, a.z() + std::sqrt(std::max(0.0, reach * reach - horiz * horiz)));
    }
    return z;
  }
  // An ankle target moved toward its hip until within frac·leg.
  Eigen::Vector3d Reachable(const BodyTargets& t, int side, const Eigen::Vector3d& a,
                            double frac) const {
    const Eigen::Vector3d hip = t.pelvis_m + side * half_hip_ * RightOf(t.pelvis_yaw_rad);
    const Eigen::Vector3d d = a - hip;
    if (d.norm() <= frac * leg_) return a;
    return Eigen::Vector3d(hip + frac * leg_ * d.normalized());
  }
  Pose3d Solve(const BodyTargets& t) const { return SolvePose(p_, t); }
  // Hands together in front of the chest (the set), glove hand left.
  void HandsAtChest(BodyTargets* t, bool right_too) const {
    const TrunkFrame fr = FrameOf(Solve(*t), t->pelvis_m);
    Eigen::Vector3d fwd = fr.forward;
    fwd.z() = 0;
    fwd.normalize();
    const Eigen::Vector3d chest = fr.neck + 0.12 * h_ * fwd - 0.13 * h_ * Eigen::Vector3d::UnitZ();
    t->left_wrist_m = chest - 0.015 * h_ * fr.right;
    t->left_elbow_pole = -Eigen::Vector3d::UnitZ() - 0.8 * fr.right;
    if (right_too) {
      t->right_wrist_m = chest + 0.025 * h_ * fr.right;
      t->right_elbow_pole = -Eigen::Vector3d::UnitZ() + 0.8 * fr.right;
    }
  }
  // Eyes on the plate.
  void LookHome(BodyTargets* t) const {
    const Pose3d pose = Solve(*t);
    const Eigen::Vector3d neck = pose[CocoIndex(CocoJoint::kNeck)];
    const Eigen::Vector3d d = Eigen::Vector3d(0, 0.3, 0.9) - neck;
    const double yaw_world = std::atan2(d.x(), d.y());
    double rel = std::remainder(yaw_world - t->trunk_yaw_rad, 2 * kPi);
    t->head_yaw_rad = std::clamp(rel, -1.45, 1.45);
    const double down = std::atan2(-d.z(), std::hypot(d.x(), d.y()));
    t->head_pitch_rad = std::clamp(down - t->trunk_pitch_rad * std::cos(rel), -0.7, 0.5);
  }
  // Knees pointing along the pelvis's facing, a little apart.
  static void KneesForward(BodyTargets* t) {
    const Eigen::Vector3d f = Facing(t->pelvis_yaw_rad), r = RightOf(t->pelvis_yaw_rad);
    t->left_knee_pole = f - 0.25 * r;
    t->right_knee_pole = f + 0.25 * r;
  }
  // Glove arm reaching toward the plate; the throwing wrist keyed in front of
  // the neck (unused after the hand break).
  void GloveTowardPlate(BodyTargets* t, double reach, double up) const {
    const TrunkFrame fr = FrameOf(Solve(*t), t->pelvis_m);
    const Eigen::Vector3d dir = Eigen::Vector3d(0.12, -1, up).normalized();
    t->left_wrist_m = fr.shoulder_l + reach * (p_.UpperArm() + p_.Forearm()) * dir;
    t->left_elbow_pole = Eigen::Vector3d(0.3, 0, 1);
    t->right_wrist_m = fr.neck + 0.1 * h_ * fr.forward;  // unused after the hand break
    t->right_elbow_pole = -Eigen::Vector3d::UnitZ();
  }
  // Glove tucked in front of the glove shoulder (forward f, down d, out, in
  // heights).
  void GloveTucked(BodyTargets* t, double f, double d, double out) const {
    const TrunkFrame fr = FrameOf(Solve(*t), t->pelvis_m);
    t->left_wrist_m = fr.shoulder_l + f * h_ * fr.forward - d * h_ * fr.up - out * h_ * fr.right;
    t->left_elbow_pole = -fr.right - 0.3 * fr.up;
    t->right_wrist_m = fr.neck + 0.1 * h_ * fr.forward;
    t->right_elbow_pole = -Eigen::Vector3d::UnitZ();
  }

  // ---- Set: feet on the rubber (windup: facing home; stretch: side-on),
  // hands together at the chest.
  BodyTargets SetKey() {
    BodyTargets set;
    if (windup_) {
      set.pelvis_yaw_rad = set.trunk_yaw_rad = kPi;
      set.right_ankle_m = Eigen::Vector3d(d_.rubber_x_m - 0.10, rubber_y_ + 0.03, top_z_ + ankle_);
      set.left_ankle_m = Eigen::Vector3d(d_.rubber_x_m + 0.14, rubber_y_ + 0.10, top_z_ + ankle_);
    } else {
      set.pelvis_yaw_rad = set.trunk_yaw_rad = kSideOn;
      set.right_ankle_m = pivot_;
      set.left_ankle_m = AtGround(d_.rubber_x_m - 0.03, pivot_.y() - 0.24 * h_);
    }
    {
      Eigen::Vector2d xy = 0.5 * (set.right_ankle_m + set.left_ankle_m).head<2>();
      set.pelvis_m << xy, PelvisZFor(xy, set.pelvis_yaw_rad,
                                     {{1, set.right_ankle_m}, {-1, set.left_ankle_m}}, 0.975);
      set.trunk_pitch_rad = 0.10;
      KneesForward(&set);
      HandsAtChest(&set, true);
      LookHome(&set);
    }
    keys_.push_back({t0_, set});
    return set;
  }

  // ---- Windup only: the rocker step (stride foot back behind the rubber,
  // hands rise) and the pivot (pivot foot in front of the rubber, hips
  // side-on, stride leg starting to rise).
  void WindupKeys(const BodyTargets& set) {
    // Rocker: the stride foot steps back behind the rubber, hands rise.
    BodyTargets rock = set;
    rock.left_ankle_m = Eigen::Vector3d(d_.rubber_x_m + 0.22, rubber_y_ + 0.34, top_z_ + ankle_);
    Eigen::Vector2d xy = set.pelvis_m.head<2>() + Eigen::Vector2d(0.04, 0.09);
    rock.pelvis_m << xy, PelvisZFor(xy, rock.pelvis_yaw_rad,
                                    {{1, rock.right_ankle_m}, {-1, rock.left_ankle_m}}, 0.97);
    rock.trunk_pitch_rad = 0.03;
    KneesForward(&rock);
    HandsAtChest(&rock, true);
    rock.left_wrist_m.z() += 0.12 * h_ * 0.5;
    rock.right_wrist_m.z() += 0.12 * h_ * 0.5;
    LookHome(&rock);
    BodyTargets mid = Blend(set, rock, 0.5);
    mid.left_ankle_m.z() += 0.05;
    keys_.push_back({t0_ + 0.11 * te_, mid});
    keys_.push_back({t0_ + 0.22 * te_, rock});

    // Pivot: the pivot foot slides into place in front of the rubber, the
    // hips turn side-on and the stride leg starts to rise.
    BodyTargets piv = rock;
    piv.pelvis_yaw_rad = kSideOn + 0.05;
    piv.trunk_yaw_rad = kSideOn + 0.05;
    piv.right_ankle_m = pivot_;
    piv.left_ankle_m =
        Eigen::Vector3d(d_.rubber_x_m + 0.02, rubber_y_ + 0.12, top_z_ + ankle_ + 0.16);
    xy = pivot_.head<2>() - 0.6 * half_hip_ * RightOf(piv.pelvis_yaw_rad).head<2>();
    piv.pelvis_m << xy, PelvisZFor(xy, piv.pelvis_yaw_rad, {{1, pivot_}}, 0.965);
    KneesForward(&piv);
    HandsAtChest(&piv, true);
    LookHome(&piv);
    keys_.push_back({t0_ + 0.42 * te_, piv});
  }

  // ---- Leg peak: balanced on the pivot leg, stride knee high (its place in
  // *peak_knee), slight coil.
  BodyTargets PeakKey(Eigen::Vector3d* peak_knee) {
    BodyTargets peak;
    peak.pelvis_yaw_rad = kSideOn + 0.15;
    peak.trunk_yaw_rad = kSideOn + 0.22;
    peak.trunk_pitch_rad = -0.04;
    peak.trunk_roll_rad = 0.04;
    peak.right_ankle_m = pivot_;
    const Eigen::Vector2d xy =
        pivot_.head<2>() - 0.6 * half_hip_ * RightOf(peak.pelvis_yaw_rad).head<2>();
    peak.pelvis_m << xy, PelvisZFor(xy, peak.pelvis_yaw_rad, {{1, pivot_}}, 0.955);
    const double lift = style_.leg_lift_height * (windup_ ? 1.0 : 0.8);
    const Eigen::Vector3d hip = peak.pelvis_m - half_hip_ * RightOf(peak.pelvis_yaw_rad);
    const double knee_z = top_z_ + lift * h_;
    const double s_el = std::clamp((knee_z - hip.z()) / p_.Thigh(), -0.6, 0.85);
    Eigen::Vector3d dir_h =
        (Facing(peak.pelvis_yaw_rad) + 0.35 * RightOf(peak.pelvis_yaw_rad)).normalized();
    const Eigen::Vector3d knee =
        hip + p_.Thigh() * (std::sqrt(1 - s_el * s_el) * dir_h + s_el * Eigen::Vector3d::UnitZ());
    *peak_knee = knee;
    const Eigen::Vector3d shank = (-Eigen::Vector3d::UnitZ() - 0.2 * dir_h).normalized();
    peak.left_ankle_m = knee + p_.Shank() * shank;
    const Eigen::Vector3d d = (peak.left_ankle_m - hip).normalized();
    peak.left_knee_pole = (knee - hip) - (knee - hip).dot(d) * d;
    peak.right_knee_pole = Facing(peak.pelvis_yaw_rad) + 0.25 * RightOf(peak.pelvis_yaw_rad);
    HandsAtChest(&peak, true);
    LookHome(&peak);
    keys_.push_back({peak_nominal_, peak});
    return peak;
  }

  // Forearm rotation at release: internal rotation sweeps the ball
  // horizontally toward the plate (the bent forearm points up in the world),
  // plus the pitch type's change.
  double RotationFor(const TrunkFrame& fr, double abd) const {
    const Eigen::Vector3d r1 = std::cos(hor_r_) * fr.right - std::sin(hor_r_) * fr.forward;
    const Eigen::Vector3d f1 = std::sin(hor_r_) * fr.right + std::cos(hor_r_) * fr.forward;
    const Eigen::Vector3d a = std::sin(abd) * r1 - std::cos(abd) * fr.up;
    const Eigen::Vector3d c = a.cross(f1);
    double rot = std::atan2(c.z(), f1.z());
    // dw/drot must point away from the plate (rates are negative).
    if (-std::sin(rot) * f1.y() + std::cos(rot) * c.y() < 0) rot += kPi;
    rot = std::remainder(rot, 2 * kPi);
    if (rot < 0) rot += 2 * kPi;
    return rot + type_.rotation_deg * kDeg;
  }
  // Ball offset from the pelvis of `rel` leaned by `pitch` (abduction solved
  // for the slot by bisection, three passes with the rotation).
  Eigen::Vector3d ReleaseOffset(const BodyTargets& rel, double pitch, double* abd_out,
                                double* rot_out) const {
    BodyTargets t = rel;
    t.pelvis_m.setZero();
    t.trunk_pitch_rad = pitch;
    const TrunkFrame fr = FrameOf(Solve(t), t.pelvis_m);
    double abd = 95 * kDeg, rot = RotationFor(fr, abd);
    for (int pass = 0; pass < 3; ++pass) {
      double lo = 30 * kDeg, hi = 160 * kDeg;
      for (int i = 0; i < 28; ++i) {
        const double mid = 0.5 * (lo + hi);
        const ArmPoint a =
            ArmFromAngles(fr, p_.UpperArm(), p_.Forearm(), hold_, mid, hor_r_, flex_r_, rot);
        const Eigen::Vector3d d = a.ball - fr.shoulder_r;
        const double s = std::atan2(d.z(), std::max(1e-9, -d.x()));
        (s < slot_ ? lo : hi) = mid;
      }
      abd = 0.5 * (lo + hi);
      rot = RotationFor(fr, abd);
    }
    *abd_out = abd;
    *rot_out = rot;
    return ArmFromAngles(fr, p_.UpperArm(), p_.Forearm(), hold_, abd, hor_r_, flex_r_, rot).ball;
  }
  // For a lean, the pelvis puts the ball at (ball_y, ball_z) if the braced
  // front leg allows (hip-ankle distance in [0.72, 0.96] leg), else as close
  // as it does. Cost: the height miss, then the distance from a 31° lean.
  ReleaseCandidate CandidateFor(const BodyTargets& rel, double pitch) const {
    ReleaseCandidate c;
    const Eigen::Vector3d o = ReleaseOffset(rel, pitch, &c.abd, &c.rot);
    // The pelvis stays at least 0.1 m behind the stride ankle.
    c.pelvis.y() = std::max(ball_y_ - o.y(), front_.y() + 0.10);
    c.pelvis.x() = front_.x() + half_hip_ * RightOf(rel.pelvis_yaw_rad).x();
    const double z_hi = PelvisZFor(c.pelvis.head<2>(), rel.pelvis_yaw_rad, {{-1, front_}}, 0.96);
    const double z_lo = PelvisZFor(c.pelvis.head<2>(), rel.pelvis_yaw_rad, {{-1, front_}}, 0.72);
    c.pelvis.z() = std::clamp(ball_z_ - o.z(), std::min(z_lo, z_hi), z_hi);
    c.ball = c.pelvis + o;
    const double miss_z = c.pelvis.z() + o.z() - ball_z_;
    const double miss_y = c.pelvis.y() + o.y() - ball_y_;
    c.cost = 100 * (miss_z * miss_z + miss_y * miss_y) + 0.01 * (pitch - 0.55) * (pitch - 0.55);
    return c;
  }

  // ---- Release pose: the trunk lean (a scan, then a golden-section search)
  // that puts the ball at the style's extension and height with the front
  // leg braced. When the ball cannot reach the extension (low slots, short
  // strides), the stride lengthens by the shortfall (up to 0.88 of height)
  // and the solve repeats. Sets the release arm angles and pitch_r_.
  BodyTargets SolveRelease() {
    BodyTargets rel;
    rel.pelvis_yaw_rad = kPi - 0.10;
    rel.trunk_yaw_rad = yaw_r_;
    rel.trunk_roll_rad = roll_r_;
    for (int attempt = 0; attempt < 4; ++attempt) {
      double best_pitch = 0.55, best_cost = 1e18;
      for (int i = 0; i <= 25; ++i) {
        const double pitch = 0.15 + 0.70 * i / 25.0;
        const double cost = CandidateFor(rel, pitch).cost;
        if (cost < best_cost) best_cost = cost, best_pitch = pitch;
      }
      double lo = std::max(0.15, best_pitch - 0.028), hi = std::min(0.85, best_pitch + 0.028);
      for (int i = 0; i < 24; ++i) {
        const double m1 = hi - 0.618034 * (hi - lo), m2 = lo + 0.618034 * (hi - lo);
        if (CandidateFor(rel, m1).cost < CandidateFor(rel, m2).cost) {
          hi = m2;
        } else {
          lo = m1;
        }
      }
      rel.trunk_pitch_rad = 0.5 * (lo + hi);
      const ReleaseCandidate c = CandidateFor(rel, rel.trunk_pitch_rad);
      rel.pelvis_m = c.pelvis;
      abd_r_ = c.abd;
      rot_r_ = c.rot;
      const double short_by = c.ball.y() - ball_y_;
      const double longest_y = pivot_.y() - 0.88 * h_;
      if (short_by < 0.003 || front_.y() <= longest_y + 1e-6) break;
      front_.y() = std::max(longest_y, front_.y() - short_by - 0.01);
      front_.z() = MoundGeometry::HeightAt(front_.x(), front_.y()) + ankle_;
    }
    rel.left_ankle_m = front_;
    KneesForward(&rel);
    rel.left_knee_pole = Facing(rel.pelvis_yaw_rad) + 0.3 * Eigen::Vector3d::UnitZ();
    pitch_r_ = rel.trunk_pitch_rad;
    return rel;
  }

  // ---- Foot plant: hips open ~30°, shoulders still closed, pelvis lower and
  // further back than at release (arms and head not yet keyed).
  BodyTargets PlantTargets(const BodyTargets& rel) const {
    BodyTargets plant;
    plant.pelvis_yaw_rad = kSideOn - 0.55;
    plant.trunk_yaw_rad = kSideOn - 0.08;
    plant.trunk_pitch_rad = 0.06;
    plant.trunk_roll_rad = 0.03;
    plant.left_ankle_m = front_;
    // The pelvis is 0.25 m short of its release position (most of the travel
    // happens in the stride), as high as the front leg allows; the pivot heel
    // has lifted and the back ankle trails at the leg's reach.
    const Eigen::Vector3d heel_up = pivot_ + Eigen::Vector3d(0.0, -0.04, 0.04);
    const Eigen::Vector2d back = (heel_up.head<2>() - rel.pelvis_m.head<2>()).normalized();
    const Eigen::Vector2d xy = rel.pelvis_m.head<2>() + 0.25 * back;
    const double z = std::min(rel.pelvis_m.z() - 0.03,
                              PelvisZFor(xy, plant.pelvis_yaw_rad, {{-1, front_}}, 0.95));
    plant.pelvis_m << xy, z;
    plant.right_ankle_m = Reachable(plant, 1, heel_up, 0.975);
    KneesForward(&plant);
    plant.left_knee_pole = Facing(plant.pelvis_yaw_rad) + 0.3 * Eigen::Vector3d::UnitZ();
    plant.right_knee_pole = Facing(plant.pelvis_yaw_rad) - 0.3 * Eigen::Vector3d::UnitZ();
    return plant;
  }

  // The pelvis of stride key t travels from over the pivot toward its plant
  // position (the share `along` of the way) as far as the planted pivot leg
  // reaches (frac·leg from the right hip), at most at height z.
  void OverPivot(const BodyTargets& peak, const BodyTargets& plant, BodyTargets* t, double along,
                 double z, double frac) const {
    auto fits = [&](double lambda) {
      const Eigen::Vector2d xy =
          peak.pelvis_m.head<2>() + lambda * (plant.pelvis_m.head<2>() - peak.pelvis_m.head<2>());
      return PelvisZFor(xy, t->pelvis_yaw_rad, {{1, pivot_}}, frac) >= z;
    };
    double lo = 0, hi = along;
    if (!fits(hi)) {
      for (int i = 0; i < 40; ++i) (fits(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
    } else {
      lo = hi;
    }
    const Eigen::Vector2d xy =
        peak.pelvis_m.head<2>() + lo * (plant.pelvis_m.head<2>() - peak.pelvis_m.head<2>());
    t->pelvis_m << xy, std::min(z, PelvisZFor(xy, t->pelvis_yaw_rad, {{1, pivot_}}, frac));
  }

  // ---- Early stride (0.45 of the way from the peak to the heel lift): the
  // pelvis drifts toward the plate, the stride knee drops and turns toward
  // it, the hands separate.
  void EarlyStrideKey(const BodyTargets& peak, const Eigen::Vector3d& peak_knee,
                      const BodyTargets& plant) {
    BodyTargets s1 = Blend(peak, plant, 0.3);
    s1.pelvis_yaw_rad = kSideOn + 0.10;
    s1.trunk_yaw_rad = kSideOn + 0.18;
    s1.trunk_pitch_rad = -0.02;
    s1.right_ankle_m = pivot_;
    OverPivot(peak, plant, &s1, 0.35, peak.pelvis_m.z() - 0.05, 0.955);
    {
      // Stride leg starting down and out: the knee drops a little and turns
      // toward the plate, the shin hangs nearly vertical.
      const Eigen::Vector3d hip = s1.pelvis_m - half_hip_ * RightOf(s1.pelvis_yaw_rad);
      const Eigen::Vector3d peak_hip = peak.pelvis_m - half_hip_ * RightOf(peak.pelvis_yaw_rad);
      const Eigen::Vector3d peak_knee_dir = (peak_knee - peak_hip).normalized();
      Eigen::Vector3d dir_h = peak_knee_dir;
      dir_h.z() = 0;
      dir_h = (dir_h.normalized() + 0.8 * Eigen::Vector3d(0, -1, 0)).normalized();
      const double el = std::asin(std::clamp(peak_knee_dir.z(), -0.9, 0.9)) - 0.30;
      const Eigen::Vector3d knee =
          hip + p_.Thigh() * (std::cos(el) * dir_h + std::sin(el) * Eigen::Vector3d::UnitZ());
      s1.left_ankle_m = knee + p_.Shank() * (-Eigen::Vector3d::UnitZ() + 0.25 * dir_h).normalized();
      const Eigen::Vector3d d = (s1.left_ankle_m - hip).normalized();
      s1.left_knee_pole = (knee - hip) - (knee - hip).dot(d) * d;
    }
    s1.right_knee_pole = Facing(s1.pelvis_yaw_rad);
    HandsAtChest(&s1, true);
    {
      // Hands separating: the glove starts toward the plate.
      const Eigen::Vector3d chest_glove = s1.left_wrist_m;
      BodyTargets g = s1;
      GloveTowardPlate(&g, 0.55, 0.10);
      s1.left_wrist_m = 0.5 * (chest_glove + g.left_wrist_m);
      // Elbow out to the side: halfway between hanging (set) and up (plant).
      s1.left_elbow_pole = -RightOf(s1.trunk_yaw_rad) + 0.2 * Eigen::Vector3d::UnitZ();
    }
    LookHome(&s1);
    keys_.push_back({peak_nominal_ + 0.45 * (heel_lift_ - peak_nominal_), s1});
  }

  // ---- Late stride (at the heel lift): the stride leg reaches out low just
  // short of its landing, the pivot ankle still on the rubber.
  void LateStrideKey(const BodyTargets& peak, const BodyTargets& plant) {
    BodyTargets s2 = Blend(peak, plant, 0.75);
    s2.pelvis_yaw_rad = kSideOn;
    s2.trunk_yaw_rad = kSideOn + 0.10;
    s2.trunk_pitch_rad = 0.0;
    s2.right_ankle_m = pivot_;
    OverPivot(peak, plant, &s2, 0.8,
              peak.pelvis_m.z() + 0.85 * (plant.pelvis_m.z() - peak.pelvis_m.z()), 0.97);
    s2.left_ankle_m = Eigen::Vector3d(front_.x() + 0.03, front_.y() + 0.16, front_.z() + 0.06);
    s2.left_ankle_m = Reachable(s2, -1, s2.left_ankle_m, 0.985);
    s2.left_knee_pole = Facing(s2.pelvis_yaw_rad) + 0.4 * Eigen::Vector3d::UnitZ();
    s2.right_knee_pole = Facing(s2.pelvis_yaw_rad);
    GloveTowardPlate(&s2, 0.75, 0.12);
    LookHome(&s2);
    keys_.push_back({heel_lift_, s2});
  }

  // ---- Arm acceleration: maximum external rotation (hips square, shoulders
  // turning hard), then the early rotation between the plant and MER (hips
  // fire first, shoulders follow; added after MER's key).
  void AccelerationKeys(const BodyTargets& plant, const BodyTargets& rel) {
    BodyTargets mer = Blend(plant, rel, 0.85);
    {
      mer.pelvis_yaw_rad = kPi + 0.12;
      mer.trunk_yaw_rad = kPi + 0.28;
      mer.trunk_pitch_rad = 0.75 * pitch_r_;
      mer.trunk_roll_rad = 0.6 * roll_r_;
      mer.left_ankle_m = front_;
      const Eigen::Vector2d xy = mer.pelvis_m.head<2>();
      mer.pelvis_m.z() =
          std::min(mer.pelvis_m.z(), PelvisZFor(xy, mer.pelvis_yaw_rad, {{-1, front_}}, 0.95));
      mer.right_ankle_m = Reachable(mer, 1, pivot_ + Eigen::Vector3d(0.02, -0.12, 0.07), 0.975);
      KneesForward(&mer);
      mer.left_knee_pole = Facing(mer.pelvis_yaw_rad) + 0.3 * Eigen::Vector3d::UnitZ();
      mer.right_knee_pole = Facing(mer.pelvis_yaw_rad) - 0.4 * Eigen::Vector3d::UnitZ();
      GloveTucked(&mer, 0.13, 0.04, -0.02);
      LookHome(&mer);
    }
    keys_.push_back({mer_s_, mer});
    {
      // Early rotation after the plant: hips fire first, shoulders follow.
      BodyTargets e = Blend(plant, mer, 0.6);
      e.pelvis_yaw_rad = plant.pelvis_yaw_rad - 0.45;
      e.trunk_yaw_rad = plant.trunk_yaw_rad - 0.45;
      e.left_ankle_m = front_;
      const Eigen::Vector2d xy = e.pelvis_m.head<2>();
      e.pelvis_m.z() =
          std::min(e.pelvis_m.z(), PelvisZFor(xy, e.pelvis_yaw_rad, {{-1, front_}}, 0.95));
      e.right_ankle_m = Reachable(e, 1, 0.5 * (plant.right_ankle_m + mer.right_ankle_m), 0.975);
      LookHome(&e);
      keys_.push_back({foot_plant_s_ + 0.5 * (mer_s_ - foot_plant_s_), e});
    }
  }

  // ---- Release key: the back ankle dragged off the rubber, glove tucked.
  void ReleaseKey(BodyTargets* rel_key) {
    BodyTargets& rel = *rel_key;
    rel.right_ankle_m = Reachable(
        rel, 1, Eigen::Vector3d(pivot_.x() + 0.06, pivot_.y() - 0.30, top_z_ + ankle_ + 0.10),
        0.975);
    rel.right_knee_pole = Facing(rel.pelvis_yaw_rad) - 0.3 * Eigen::Vector3d::UnitZ();
    GloveTucked(&rel, 0.10, 0.12, 0.02);
    LookHome(&rel);
    keys_.push_back({release_s_, rel});
  }

  // The right (back) leg from hip flexion (thigh from straight down toward the
  // pelvis's facing, radians), knee flexion and outward abduction, folded
  // further until the foot clears the mound by 6 cm.
  void SwingLeg(BodyTargets* t, double hip_flex, double knee_flex, double abduct) const {
    const Eigen::Vector3d f = Facing(t->pelvis_yaw_rad), r = RightOf(t->pelvis_yaw_rad);
    const Eigen::Vector3d hip = t->pelvis_m + half_hip_ * r;
    auto dir = [&](double th) {
      return Eigen::Vector3d(std::cos(th) * std::cos(abduct) * -Eigen::Vector3d::UnitZ() +
                             std::sin(th) * f + std::cos(th) * std::sin(abduct) * r)
          .normalized();
    };
    // Fold the leg further until the foot clears the mound by 6 cm.
    Eigen::Vector3d knee, foot;
    for (int i = 0; i < 30; ++i) {
      knee = hip + p_.Thigh() * dir(hip_flex);
      foot = knee + p_.Shank() * dir(hip_flex - knee_flex);
      if (foot.z() >= MoundGeometry::HeightAt(foot.x(), foot.y()) + ankle_ + 0.06) break;
      hip_flex += 2 * kDeg;
      knee_flex += 4 * kDeg;
    }
    t->right_ankle_m = foot;
    const Eigen::Vector3d d = (foot - hip).normalized();
    t->right_knee_pole = (knee - hip) - (knee - hip).dot(d) * d;
  }

  // ---- Follow-through: the trunk keeps flexing over the braced front leg, the
  // back leg comes off the rubber and swings through to land beside the stride
  // foot, on the throwing-arm side, a little closer to the plate.
  void FollowThroughKeys(const BodyTargets& rel) {
    const Eigen::Vector3d landing = AtGround(front_.x() - 0.20 * h_, front_.y() - 0.08);
    BodyTargets f1 = rel;
    f1.pelvis_yaw_rad = kPi - 0.45;
    f1.trunk_yaw_rad = kPi - 0.60;
    f1.trunk_pitch_rad = std::min(pitch_r_ + 0.2, 0.95);
    f1.trunk_roll_rad = 0.5 * roll_r_;
    Eigen::Vector2d xy = rel.pelvis_m.head<2>() + Eigen::Vector2d(0.06, -0.16);
    f1.pelvis_m << xy,
        std::min(rel.pelvis_m.z() - 0.05, PelvisZFor(xy, f1.pelvis_yaw_rad, {{-1, front_}}, 0.95));
    // Back leg off the rubber: thigh 35° behind, knee bent 80°, foot up behind.
    SwingLeg(&f1, -35 * kDeg, 80 * kDeg, 0.0);
    f1.left_knee_pole = Facing(f1.pelvis_yaw_rad) + 0.3 * Eigen::Vector3d::UnitZ();
    GloveTucked(&f1, 0.08, 0.22, 0.04);
    LookHome(&f1);
    keys_.push_back({release_s_ + 0.14, f1});

    BodyTargets f2 = f1;
    f2.pelvis_yaw_rad = kPi - 0.40;
    f2.trunk_yaw_rad = kPi - 0.45;
    f2.trunk_pitch_rad = std::min(pitch_r_ + 0.1, 0.85);
    f2.trunk_roll_rad = 0;
    xy = f1.pelvis_m.head<2>() + Eigen::Vector2d(0.10, -0.06);
    f2.pelvis_m << xy,
        std::min(f1.pelvis_m.z(), PelvisZFor(xy, f2.pelvis_yaw_rad, {{-1, front_}}, 0.94));
    // Swinging through: thigh 40° forward, knee bent 65°, drifting outward.
    SwingLeg(&f2, 40 * kDeg, 65 * kDeg, 12 * kDeg);
    GloveTucked(&f2, 0.12, 0.18, 0.02);
    LookHome(&f2);
    keys_.push_back({release_s_ + 0.34, f2});

    // Landing and finish: both feet down, squared up to the plate.
    BodyTargets f3 = f2;
    f3.pelvis_yaw_rad = kPi - 0.20;
    f3.trunk_yaw_rad = kPi - 0.15;
    f3.trunk_pitch_rad = 0.45;
    f3.right_ankle_m = landing;
    xy = 0.5 * (front_ + landing).head<2>() + Eigen::Vector2d(0, 0.06);
    f3.pelvis_m << xy, PelvisZFor(xy, f3.pelvis_yaw_rad, {{-1, front_}, {1, landing}}, 0.90);
    KneesForward(&f3);
    GloveTucked(&f3, 0.20, 0.10, 0.02);
    LookHome(&f3);
    keys_.push_back({release_s_ + 0.52, f3});

    BodyTargets f4 = f3;
    f4.trunk_pitch_rad = 0.30;
    f4.pelvis_m.z() = PelvisZFor(xy, f4.pelvis_yaw_rad, {{-1, front_}, {1, landing}}, 0.92);
    GloveTucked(&f4, 0.22, 0.06, 0.0);
    LookHome(&f4);
    keys_.push_back({release_s_ + 0.90, f4});
  }

  static constexpr double kSideOn = 1.5 * kPi;  // facing -x: glove shoulder toward home

  const PitcherSpec& spec_;
  const PitcherStyle& style_;
  const BodyProportions& p_;
  const DeliveryDraws d_;
  const double hold_;
  // Body sizes.
  const double h_ = p_.height_m;
  const double leg_ = p_.Thigh() + p_.Shank();
  const double ankle_ = p_.AnkleHeight();
  const double half_hip_ = 0.5 * p_.HipWidth();
  const bool windup_ = spec_.position == PitchingPosition::kWindup;
  const TypeArm type_ = TypeArmFor(spec_.pitch_type);
  // Timeline (right-handed frame; tempo scales the pre-plant phases).
  const double te_ = style_.tempo * d_.tempo_jitter;
  const double t0_ = spec_.first_movement_time_s;
  const double peak_nominal_ = t0_ + (windup_ ? 0.68 : 0.40) * te_;
  const double foot_plant_s_ = t0_ + (windup_ ? 1.05 : 0.74) * te_;
  const double arm_te_ = std::pow(style_.tempo, 0.3);
  const double release_s_ = foot_plant_s_ + 0.15 * arm_te_ + type_.release_shift_s;
  const double mer_s_ = release_s_ - kAccelerationS / type_.arm_speed;
  const double heel_lift_ = foot_plant_s_ - 0.14 * te_;
  const double hand_break_ = peak_nominal_ + 0.05 * te_;
  // Places.
  const double rubber_y_ = MoundGeometry::kRubberFrontYM;
  const double top_z_ = MoundGeometry::kRubberTopZM;
  const Eigen::Vector3d pivot_{d_.rubber_x_m, rubber_y_ - 0.05, top_z_ + ankle_};
  const double ball_y_ =
      rubber_y_ - (style_.release_extension_m + type_.extension_m + d_.extension_jitter_m);
  // The ball leaves 0.05–0.45 m in front of the stride ankle: a stride that
  // disagrees with the extension is moved into that range.
  const double stride_y_ =
      std::clamp(pivot_.y() - style_.stride_length * h_, ball_y_ + 0.05, ball_y_ + 0.45);
  // The stride ankle at the plant; the release solve may lengthen the stride.
  Eigen::Vector3d front_{
      d_.rubber_x_m + d_.stride_x_m, stride_y_,
      MoundGeometry::HeightAt(d_.rubber_x_m + d_.stride_x_m, stride_y_) + ankle_};
  // Release arm: slot, trunk roll and yaw; shoulders ~10° short of square at
  // release; the upper arm ~10° behind their plane for high slots, up to 20°
  // in front of it for sidearm (a low arm reaches forward by horizontal
  // adduction).
  const double slot_ = (style_.arm_slot_deg + type_.slot_deg) * kDeg;
  const double roll_r_ = -(0.10 + 0.45 * slot_);
  const double yaw_r_ = kPi + 0.18;
  const double slot01_ = std::clamp((slot_ / kDeg - 25) / 50, 0.0, 1.0);
  const double hor_r_ = (-20 + 30 * slot01_) * kDeg, flex_r_ = (32 + type_.flexion_deg) * kDeg;
  const double ball_z_ = style_.release_height_m + d_.height_jitter_m;
  // Set by SolveRelease.
  double abd_r_ = 95 * kDeg, rot_r_ = 120 * kDeg, pitch_r_ = 0;

  std::vector<std::pair<double, BodyTargets>> keys_;
};

}  // namespace

void PitcherStyle::Check() const {
  const OptionCheck check("PitcherStyle");
  check.Range("tempo", tempo, 0.5, 2.0);
  check.Range("leg_lift_height", leg_lift_height, 0.3, 0.75);
  check.Range("stride_length", stride_length, 0.5, 1.0);
  check.Range("arm_slot_deg", arm_slot_deg, 0.0, 90.0);
  check.Range("release_extension_m", release_extension_m, 1.2, 2.6);
  check.Range("release_height_m", release_height_m, 1.0, 2.4);
}

PitcherStyle DrawPitcherStyle(uint64_t seed, int pitcher_id) {
  pcg32 rng = Stream(seed, kStylePurpose, pitcher_id);
  PitcherStyle s;
  s.tempo = Uniform(rng, 0.85, 1.2);
  s.leg_lift_height = Uniform(rng, 0.5, 0.66);
  s.stride_length = Uniform(rng, 0.72, 0.88);
  s.arm_slot_deg = Uniform(rng, 25, 75);
  // Higher slots release higher and a little further out: the slot explains
  // about half of the height spread and a third of the extension spread.
  const double slot01 = (s.arm_slot_deg - 25) / 50;
  s.release_extension_m = 1.75 + 0.4 * (0.35 * slot01 + 0.65 * Uniform(rng, 0, 1));
  s.release_height_m =
      std::clamp(1.6 + 0.35 * (0.5 * slot01 + 0.5 * Uniform(rng, 0, 1)), 1.6, 1.95);
  return s;
}

void PitcherSpec::Check() const {
  const OptionCheck check("PitcherSpec");
  check(pitcher_id >= 0, "pitcher_id", ">= 0");
  check.Range("height_m", height_m, 1.5, 2.2);
  check.Finite("first_movement_time_s", first_movement_time_s);
  check.Expect(!pitch_type.empty(), "pitch_type", "must not be empty");
}

void PitcherDelivery::Curve::AddKey(double t, double v, double slope) {
  t_.push_back(t);
  v_.push_back(v);
  slope_.push_back(slope);
}

double PitcherDelivery::Curve::Tangent(size_t i) const {
  if (std::isfinite(slope_[i])) return slope_[i];
  if (i == 0 || i + 1 >= t_.size()) return 0;
  const double h0 = t_[i] - t_[i - 1], h1 = t_[i + 1] - t_[i];
  return MonotoneTangent((v_[i] - v_[i - 1]) / h0, (v_[i + 1] - v_[i]) / h1, h0, h1);
}

double PitcherDelivery::Curve::At(double t) const {
  if (t_.empty()) return 0;
  if (!(t > t_.front())) return v_.front();
  if (!(t < t_.back())) return v_.back();
  const size_t i = std::upper_bound(t_.begin(), t_.end(), t) - t_.begin() - 1;
  const double h = t_[i + 1] - t_[i];
  const double s = (t - t_[i]) / h;
  const double m0 = Tangent(i), m1 = Tangent(i + 1);
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * v_[i] + (s3 - 2 * s2 + s) * h * m0 +
         (-2 * s3 + 3 * s2) * v_[i + 1] + (s3 - s2) * h * m1;
}

PitcherDelivery::PitcherDelivery(const PitcherSpec& spec, const PitcherStyle& style, uint64_t seed)
    : spec_(spec), style_(style) {
  spec.Check();
  style.Check();
  proportions_.height_m = spec.height_m;
  mirror_ = spec.hand == Hand::kLeft;
  {
    // Per pitcher (a function of the id alone, so stable over his pitches and
    // scenes): where he stands on the rubber and where his stride lands.
    pcg32 rng = Stream(0, kDeliveryPurpose, spec.pitcher_id);
    rubber_x_m_ = Uniform(rng, -0.15, 0.10);
    stride_x_m_ = Uniform(rng, -0.10, 0.08);
  }
  {
    // Per pitch: small timing and release variations.
    pcg32 rng = Stream(seed, kDeliveryPurpose ^ 0x1u, spec.pitcher_id);
    tempo_jitter_ = 1 + 0.02 * Normal(rng);
    extension_jitter_m_ = 0.012 * Normal(rng);
    height_jitter_m_ = 0.012 * Normal(rng);
  }
  // The ball in the hand leaves at the nominal hand speed toward the middle
  // of the plate, launched 2° above the straight line there (gravity takes it
  // back). Its velocity at release is affine in the arm's rates there
  // (internal rotation, abduction, horizontal abduction): a regularised,
  // weighted least-squares fit keeps the rates near plausible values, and a
  // smooth correction of the wrist path that vanishes at release and outside
  // [MER, release + 40 ms] supplies the small rest exactly (fixed-point
  // iterations: the ball moves almost rigidly with the wrist).
  Build();
  const TypeArm type = TypeArmFor(spec.pitch_type);
  const double target_speed = kHandSpeedMps * type.arm_speed;
  const Eigen::Vector3d aim(0.0, 0.4318, 0.75);
  BuildArm(-100, 0, -8);
  const Eigen::Vector3d release = ReleasePoint();
  Eigen::Vector3d dir = (aim - release).normalized();
  const double elevation = std::asin(std::clamp(dir.z(), -1.0, 1.0)) + 2 * kDeg;
  const double horiz = std::hypot(dir.x(), dir.y());
  dir = Eigen::Vector3d(dir.x() / horiz * std::cos(elevation),
                        dir.y() / horiz * std::cos(elevation), std::sin(elevation));
  Eigen::Vector3d wanted = target_speed * dir;
  if (mirror_) wanted = Mx(wanted);  // everything below is in the right-handed frame
  auto velocity = [&](const Eigen::Vector3d& r) {
    BuildArm(r[0], r[1], r[2]);
    const Eigen::Vector3d v = HandVelocityAtRelease();
    return mirror_ ? Mx(v) : v;
  };
  const Eigen::Vector3d r0(-100.0 * type.arm_speed, 0.0, -8.0 * type.arm_speed);
  const Eigen::Vector3d scale(40.0, 10.0, 10.0);
  const Eigen::Vector3d v0 = velocity(r0);
  Eigen::Matrix3d jac;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d r = r0;
    r[k] += 1.0;
    jac.col(k) = velocity(r) - v0;
  }
  const Eigen::DiagonalMatrix<double, 3> w(0.3, 1.0, 1.0);
  const Eigen::Matrix3d reg =
      0.05 * Eigen::Vector3d(1 / (scale[0] * scale[0]), 1 / (scale[1] * scale[1]),
                             1 / (scale[2] * scale[2]))
                 .asDiagonal();
  const Eigen::Matrix3d jtw = jac.transpose() * w;
  Eigen::Vector3d rates = r0 + (jtw * jac + reg).ldlt().solve(jtw * (wanted - v0));
  // Monotone internal rotation from MER (zero rate) to release needs
  // |rate| <= 3·layback/duration.
  const double max_ir = 3 * kMerLaybackDeg * kDeg / (release_s_ - mer_s_);
  rates[0] = std::clamp(rates[0], -max_ir, -40.0);
  rates[1] = std::clamp(rates[1], -15.0, 15.0);
  rates[2] = std::clamp(rates[2], -20.0, 5.0);
  release_correction_.setZero();
  for (int iter = 0; iter < 10; ++iter) {
    const Eigen::Vector3d miss = wanted - velocity(rates);
    if (miss.norm() < 1e-4) break;
    release_correction_ += miss;
  }
  release_rates_ = rates;

  // The leg peak is where the stride knee is highest (as a tracker sees it).
  const int knee = CocoIndex(mirror_ ? CocoJoint::kRightKnee : CocoJoint::kLeftKnee);
  auto knee_z = [&](double t) { return PoseAt(t)[knee].z(); };
  double best_z = -1e9;
  for (double t = first_movement_s_; t <= foot_plant_s_; t += 2e-3) {
    if (knee_z(t) > best_z) best_z = knee_z(t), leg_peak_s_ = t;
  }
  const double coarse = leg_peak_s_;
  for (double t = coarse - 2e-3; t <= coarse + 2e-3; t += 1e-4) {
    if (t > first_movement_s_ && knee_z(t) > best_z) best_z = knee_z(t), leg_peak_s_ = t;
  }
}

void PitcherDelivery::Build() {
  DeliveryKeyer keyer(
      spec_, style_, proportions_,
      {rubber_x_m_, stride_x_m_, tempo_jitter_, extension_jitter_m_, height_jitter_m_},
      BallHoldDistance());
  first_movement_s_ = keyer.FirstMovementTime();
  foot_plant_s_ = keyer.FootPlantTime();
  release_s_ = keyer.ReleaseTime();
  mer_s_ = keyer.MerTime();

  std::vector<std::pair<double, BodyTargets>> keys = keyer.BuildKeys();
  std::sort(keys.begin(), keys.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  body_ = KeyframedBody();
  for (const auto& [t, k] : keys) body_.AddKey(t, k);

  // ---- Throwing arm angles (relative to the trunk) from the hand break on.
  arm_blend_start_s_ = keyer.HandBreakTime();
  arm_blend_end_s_ = keyer.HandBreakTime() + 0.12 * keyer.Tempo();
  arm_release_ = keyer.ArmRelease();
}

void PitcherDelivery::BuildArm(double rot_rate, double abd_rate, double hor_rate) {
  abduction_ = horizontal_ = flexion_ = rotation_ = Curve();
  auto arm_key = [&](double t, double abd, double hor, double flex, double rot) {
    abduction_.AddKey(t, abd * kDeg);
    horizontal_.AddKey(t, hor * kDeg);
    flexion_.AddKey(t, flex * kDeg);
    rotation_.AddKey(t, rot * kDeg);
  };
  const double hb = arm_blend_start_s_;
  arm_key(hb, 20, -35, 95, -50);
  arm_key(hb + 0.45 * (foot_plant_s_ - hb), 42, 40, 30, -60);
  arm_key(foot_plant_s_, 88, 25, 95, 60);
  // Maximum external rotation: laid back kMerLaybackDeg beyond the release
  // rotation, so that the internal-rotation whip stays monotone.
  arm_key(mer_s_, 92, 12, 95, arm_release_[3] / kDeg + kMerLaybackDeg);
  // Release with the arm still whipping (rates in rad/s).
  abduction_.AddKey(release_s_, arm_release_[0], abd_rate);
  horizontal_.AddKey(release_s_, arm_release_[1], hor_rate);
  flexion_.AddKey(release_s_, arm_release_[2], kReleaseFlexionRate);
  rotation_.AddKey(release_s_, arm_release_[3], rot_rate);
  arm_key(release_s_ + 0.04, arm_release_[0] / kDeg - 8, -32, 12, 15);
  arm_key(release_s_ + 0.15, 62, -85, 35, -10);
  arm_key(release_s_ + 0.50, 35, -60, 60, 0);
  arm_key(release_s_ + 0.90, 25, -35, 85, -30);
}

BodyTargets PitcherDelivery::RightHandedTargetsAt(double t) const {
  BodyTargets targets = body_.TargetsAt(t);
  const double w = SmoothStep((t - arm_blend_start_s_) / (arm_blend_end_s_ - arm_blend_start_s_));
  if (w > 0) {
    const TrunkFrame fr = FrameOf(SolvePose(proportions_, targets), targets.pelvis_m);
    const ArmPoint a =
        ArmFromAngles(fr, proportions_.UpperArm(), proportions_.Forearm(), BallHoldDistance(),
                      abduction_.At(t), horizontal_.At(t), flexion_.At(t), rotation_.At(t));
    targets.right_wrist_m += w * (a.wrist - targets.right_wrist_m);
    const double tb0 = mer_s_, tb1 = release_s_ + kCorrectionAfterS;
    if (t > tb0 && t < tb1) {
      const double phi = t < release_s_ ? SmoothStep((t - tb0) / (release_s_ - tb0))
                                        : SmoothStep((tb1 - t) / (tb1 - release_s_));
      targets.right_wrist_m += phi * (t - release_s_) * release_correction_;
    }
    targets.right_elbow_pole += w * (a.pole - targets.right_elbow_pole);
  }
  return targets;
}

Pose3d PitcherDelivery::PoseAt(double t) const {
  BodyTargets targets = RightHandedTargetsAt(t);
  // Limbs never snap straight: an ankle target beyond 0.975 of the leg's reach
  // is drawn in smoothly (it approaches full reach only asymptotically), so
  // the knee's speed stays bounded. Planted feet stay inside that range.
  const double leg = proportions_.Thigh() + proportions_.Shank();
  const Eigen::Vector3d r = 0.5 * proportions_.HipWidth() * RightOf(targets.pelvis_yaw_rad);
  SoftReach(targets.pelvis_m + r, leg, &targets.right_ankle_m);
  SoftReach(targets.pelvis_m - r, leg, &targets.left_ankle_m);
  // The same for the arms (the throwing arm is at ~0.96 of its reach at
  // release, so release is unaffected; it matters just after).
  {
    const Pose3d trunk = SolvePose(proportions_, targets);
    const double arm = proportions_.UpperArm() + proportions_.Forearm();
    SoftReach(trunk[CocoIndex(CocoJoint::kRightShoulder)], arm, &targets.right_wrist_m);
    SoftReach(trunk[CocoIndex(CocoJoint::kLeftShoulder)], arm, &targets.left_wrist_m);
  }
  return SolvePose(proportions_, mirror_ ? MirrorTargetsAcrossX0(targets) : targets);
}

double PitcherDelivery::BallHoldDistance() const { return 0.045 * proportions_.height_m; }

Eigen::Vector3d PitcherDelivery::BallInHand(double t) const {
  const Pose3d pose = PoseAt(t);
  const Eigen::Vector3d wrist =
      pose[CocoIndex(mirror_ ? CocoJoint::kLeftWrist : CocoJoint::kRightWrist)];
  const Eigen::Vector3d elbow =
      pose[CocoIndex(mirror_ ? CocoJoint::kLeftElbow : CocoJoint::kRightElbow)];
  return wrist + BallHoldDistance() * (wrist - elbow).normalized();
}

Eigen::Vector3d PitcherDelivery::ReleasePoint() const { return BallInHand(release_s_); }

Eigen::Vector3d PitcherDelivery::HandVelocityAtRelease() const {
  constexpr double kDt = 1e-4;
  return (BallInHand(release_s_ + kDt) - BallInHand(release_s_ - kDt)) / (2 * kDt);
}

}  // namespace lego
