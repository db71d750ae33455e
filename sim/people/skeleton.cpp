#include "sim/people/skeleton.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

// Segment fractions of standing height. Lengths after Winter (2009), Fig. 4.1
// (Drillis & Contini): shoulder height 0.818 H, hip joint 0.530 H, knee 0.285 H,
// ankle 0.039 H, upper arm 0.186 H, forearm 0.146 H. Joint-centre widths (hips
// 0.10 H, shoulders 0.20 H) are inset from Winter's skin widths (0.191 H and
// 0.259 H) by the soft tissue outside the joint centres.
constexpr double kUpperArm = 0.186;
constexpr double kForearm = 0.146;
constexpr double kThigh = 0.530 - 0.285;
constexpr double kShank = 0.285 - 0.039;
constexpr double kHipWidth = 0.10;
constexpr double kShoulderWidth = 0.20;
constexpr double kTrunk = 0.818 - 0.530;
constexpr double kAnkle = 0.039;

// Head geometry relative to the neck, in the head frame (fractions of H):
// up along the head's axis, forward along its facing, right across it.
constexpr double kHeadCentreUp = 0.105;
constexpr double kHeadCentreForward = 0.012;
constexpr double kNoseUp = 0.093;
constexpr double kNoseForward = 0.060;
constexpr double kEyeUp = 0.110;
constexpr double kEyeForward = 0.048;
constexpr double kEyeHalfSpacing = 0.0175;
constexpr double kEarUp = 0.103;
constexpr double kEarForward = 0.0;
constexpr double kEarHalfSpacing = 0.040;

// Capsule radii as fractions of H.
constexpr double kTorsoSideRadius = 0.045;
constexpr double kTorsoCoreRadius = 0.062;
constexpr double kNeckRadius = 0.030;
constexpr double kHeadRadius = 0.052;
constexpr double kUpperArmRadius = 0.025;
constexpr double kForearmRadius = 0.020;
constexpr double kThighRadius = 0.045;
constexpr double kShankRadius = 0.030;
constexpr double kFootRadius = 0.020;
constexpr double kFootBack = 0.035;     // ankle to heel end point
constexpr double kFootForward = 0.077;  // ankle to toe end point

double WrapAngle(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

// A unit vector perpendicular to unit `d`, preferring the part of `pole`
// perpendicular to d; falls back to a fixed perpendicular when pole ∥ d.
Eigen::Vector3d PerpendicularToward(const Eigen::Vector3d& d, const Eigen::Vector3d& pole) {
  Eigen::Vector3d n = pole - pole.dot(d) * d;
  if (n.norm() > 1e-9 * std::max(1.0, pole.norm())) return n.normalized();
  Eigen::Vector3d alt = std::abs(d.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
  n = alt - alt.dot(d) * d;
  return n.normalized();
}

// Two-bone IK from `root` toward `target` with bone lengths a then b. Writes the
// middle joint and the end joint; the end is the target when reachable, else
// the closest reachable point along root->target.
void SolveTwoBone(const Eigen::Vector3d& root, const Eigen::Vector3d& target, double a, double b,
                  const Eigen::Vector3d& pole, Eigen::Vector3d* mid, Eigen::Vector3d* end) {
  Eigen::Vector3d d = target - root;
  double dist = d.norm();
  Eigen::Vector3d dir;
  if (dist > 1e-12) {
    dir = d / dist;
  } else {
    // Degenerate: fold the limb back along the pole's opposite.
    dir = pole.norm() > 1e-12 ? Eigen::Vector3d(-pole.normalized()) : Eigen::Vector3d(0, 0, -1);
  }
  const double max_reach = a + b;
  const double min_reach = std::abs(a - b);
  double reach = std::clamp(dist, min_reach, max_reach);
  Eigen::Vector3d n = PerpendicularToward(dir, pole);
  double cos_root = (a * a + reach * reach - b * b) / (2 * a * std::max(reach, 1e-12));
  cos_root = std::clamp(cos_root, -1.0, 1.0);
  double sin_root = std::sqrt(std::max(0.0, 1 - cos_root * cos_root));
  *mid = root + a * (cos_root * dir + sin_root * n);
  if (reach == dist) {
    *end = target;
  } else {
    // Place the end exactly b from the middle joint (reach-clamped point).
    Eigen::Vector3d p = root + reach * dir;
    *end = *mid + b * (p - *mid).normalized();
  }
}

// Orthonormal frame (right, forward, up) of a body part facing `yaw` (from +y
// toward +x), leaning `pitch` toward the facing, rolled `roll` (positive lowers
// the right side).
Eigen::Matrix3d PartFrame(double yaw, double pitch, double roll) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d f(std::sin(yaw), std::cos(yaw), 0);
  Eigen::Vector3d r = f.cross(z);
  Eigen::Vector3d up1 = std::cos(pitch) * z + std::sin(pitch) * f;
  Eigen::Vector3d f1 = std::cos(pitch) * f - std::sin(pitch) * z;
  Eigen::Vector3d r2 = std::cos(roll) * r - std::sin(roll) * up1;
  Eigen::Vector3d up2 = std::cos(roll) * up1 + std::sin(roll) * r;
  Eigen::Matrix3d m;
  m.col(0) = r2;
  m.col(1) = f1;
  m.col(2) = up2;
  return m;
}

struct CapsuleDef {
  CocoJoint a, b;
  double radius;  // fraction of H
};

// The capsules that span COCO joints directly (trunk core, head and feet are
// built separately in BodyCapsules).
constexpr CapsuleDef kLimbCapsules[] = {
    {CocoJoint::kRightHip, CocoJoint::kRightShoulder, kTorsoSideRadius},
    {CocoJoint::kLeftHip, CocoJoint::kLeftShoulder, kTorsoSideRadius},
    {CocoJoint::kRightShoulder, CocoJoint::kRightElbow, kUpperArmRadius},
    {CocoJoint::kRightElbow, CocoJoint::kRightWrist, kForearmRadius},
    {CocoJoint::kLeftShoulder, CocoJoint::kLeftElbow, kUpperArmRadius},
    {CocoJoint::kLeftElbow, CocoJoint::kLeftWrist, kForearmRadius},
    {CocoJoint::kRightHip, CocoJoint::kRightKnee, kThighRadius},
    {CocoJoint::kRightKnee, CocoJoint::kRightAnkle, kShankRadius},
    {CocoJoint::kLeftHip, CocoJoint::kLeftKnee, kThighRadius},
    {CocoJoint::kLeftKnee, CocoJoint::kLeftAnkle, kShankRadius},
};

}  // namespace

double BodyProportions::UpperArm() const { return kUpperArm * height_m; }
double BodyProportions::Forearm() const { return kForearm * height_m; }
double BodyProportions::Thigh() const { return kThigh * height_m; }
double BodyProportions::Shank() const { return kShank * height_m; }
double BodyProportions::HipWidth() const { return kHipWidth * height_m; }
double BodyProportions::ShoulderWidth() const { return kShoulderWidth * height_m; }
double BodyProportions::TrunkLength() const { return kTrunk * height_m; }
double BodyProportions::AnkleHeight() const { return kAnkle * height_m; }

void BodyProportions::Check() const {
  if (!(std::isfinite(height_m) && height_m >= 0.5 && height_m <= 2.6)) {
    throw InputError("BodyProportions.height_m",
                     fmt::format("must be finite and in [0.5, 2.6] m (got {:g})", height_m));
  }
}

Pose3d SolvePose(const BodyProportions& p, const BodyTargets& t) {
  Pose3d pose;
  const double h = p.height_m;
  const Eigen::Matrix3d pelvis = PartFrame(t.pelvis_yaw_rad, 0, 0);
  const Eigen::Vector3d hip_offset = 0.5 * p.HipWidth() * pelvis.col(0);
  pose[CocoIndex(CocoJoint::kRightHip)] = t.pelvis_m + hip_offset;
  pose[CocoIndex(CocoJoint::kLeftHip)] = t.pelvis_m - hip_offset;

  const Eigen::Matrix3d trunk = PartFrame(t.trunk_yaw_rad, t.trunk_pitch_rad, t.trunk_roll_rad);
  const Eigen::Vector3d neck = t.pelvis_m + p.TrunkLength() * trunk.col(2);
  pose[CocoIndex(CocoJoint::kNeck)] = neck;
  const Eigen::Vector3d shoulder_offset = 0.5 * p.ShoulderWidth() * trunk.col(0);
  pose[CocoIndex(CocoJoint::kRightShoulder)] = neck + shoulder_offset;
  pose[CocoIndex(CocoJoint::kLeftShoulder)] = neck - shoulder_offset;

  // Head: yaw about the trunk's axis, then nod about the head's right axis.
  const Eigen::Matrix3d head =
      trunk * Eigen::AngleAxisd(-t.head_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      Eigen::AngleAxisd(-t.head_pitch_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  auto head_point = [&](double right, double forward, double up) -> Eigen::Vector3d {
    return neck + h * (right * head.col(0) + forward * head.col(1) + up * head.col(2));
  };
  pose[CocoIndex(CocoJoint::kNose)] = head_point(0, kNoseForward, kNoseUp);
  pose[CocoIndex(CocoJoint::kRightEye)] = head_point(kEyeHalfSpacing, kEyeForward, kEyeUp);
  pose[CocoIndex(CocoJoint::kLeftEye)] = head_point(-kEyeHalfSpacing, kEyeForward, kEyeUp);
  pose[CocoIndex(CocoJoint::kRightEar)] = head_point(kEarHalfSpacing, kEarForward, kEarUp);
  pose[CocoIndex(CocoJoint::kLeftEar)] = head_point(-kEarHalfSpacing, kEarForward, kEarUp);

  SolveTwoBone(pose[CocoIndex(CocoJoint::kRightHip)], t.right_ankle_m, p.Thigh(), p.Shank(),
               t.right_knee_pole, &pose[CocoIndex(CocoJoint::kRightKnee)],
               &pose[CocoIndex(CocoJoint::kRightAnkle)]);
  SolveTwoBone(pose[CocoIndex(CocoJoint::kLeftHip)], t.left_ankle_m, p.Thigh(), p.Shank(),
               t.left_knee_pole, &pose[CocoIndex(CocoJoint::kLeftKnee)],
               &pose[CocoIndex(CocoJoint::kLeftAnkle)]);
  SolveTwoBone(pose[CocoIndex(CocoJoint::kRightShoulder)], t.right_wrist_m, p.UpperArm(),
               p.Forearm(), t.right_elbow_pole, &pose[CocoIndex(CocoJoint::kRightElbow)],
               &pose[CocoIndex(CocoJoint::kRightWrist)]);
  SolveTwoBone(pose[CocoIndex(CocoJoint::kLeftShoulder)], t.left_wrist_m, p.UpperArm(), p.Forearm(),
               t.left_elbow_pole, &pose[CocoIndex(CocoJoint::kLeftElbow)],
               &pose[CocoIndex(CocoJoint::kLeftWrist)]);
  return pose;
}

BodyTargets Blend(const BodyTargets& a, const BodyTargets& b, double w) {
  auto lerp = [w](const Eigen::Vector3d& x, const Eigen::Vector3d& y) -> Eigen::Vector3d {
    return x + w * (y - x);
  };
  auto angle = [w](double x, double y) { return x + w * WrapAngle(y - x); };
  BodyTargets r;
  r.pelvis_m = lerp(a.pelvis_m, b.pelvis_m);
  r.pelvis_yaw_rad = angle(a.pelvis_yaw_rad, b.pelvis_yaw_rad);
  r.trunk_yaw_rad = angle(a.trunk_yaw_rad, b.trunk_yaw_rad);
  r.trunk_pitch_rad = angle(a.trunk_pitch_rad, b.trunk_pitch_rad);
  r.trunk_roll_rad = angle(a.trunk_roll_rad, b.trunk_roll_rad);
  r.left_ankle_m = lerp(a.left_ankle_m, b.left_ankle_m);
  r.right_ankle_m = lerp(a.right_ankle_m, b.right_ankle_m);
  r.left_wrist_m = lerp(a.left_wrist_m, b.left_wrist_m);
  r.right_wrist_m = lerp(a.right_wrist_m, b.right_wrist_m);
  r.left_knee_pole = lerp(a.left_knee_pole, b.left_knee_pole);
  r.right_knee_pole = lerp(a.right_knee_pole, b.right_knee_pole);
  r.left_elbow_pole = lerp(a.left_elbow_pole, b.left_elbow_pole);
  r.right_elbow_pole = lerp(a.right_elbow_pole, b.right_elbow_pole);
  r.head_yaw_rad = angle(a.head_yaw_rad, b.head_yaw_rad);
  r.head_pitch_rad = angle(a.head_pitch_rad, b.head_pitch_rad);
  return r;
}

namespace {

// Number of scalar channels of BodyTargets and their packing; angle channels
// are flagged so keys can be unwrapped to the shortest arc.
constexpr int kNumChannels = 3 + 4 + 4 * 3 + 4 * 3 + 2;
using Channels = std::array<double, kNumChannels>;
constexpr int kAngleChannels[] = {3, 4, 5, 6, kNumChannels - 2, kNumChannels - 1};

Channels Pack(const BodyTargets& t) {
  Channels c{};
  int i = 0;
  auto put3 = [&](const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) c[i++] = v[k];
  };
  put3(t.pelvis_m);
  c[i++] = t.pelvis_yaw_rad;
  c[i++] = t.trunk_yaw_rad;
  c[i++] = t.trunk_pitch_rad;
  c[i++] = t.trunk_roll_rad;
  put3(t.left_ankle_m);
  put3(t.right_ankle_m);
  put3(t.left_wrist_m);
  put3(t.right_wrist_m);
  put3(t.left_knee_pole);
  put3(t.right_knee_pole);
  put3(t.left_elbow_pole);
  put3(t.right_elbow_pole);
  c[i++] = t.head_yaw_rad;
  c[i++] = t.head_pitch_rad;
  return c;
}

BodyTargets Unpack(const Channels& c) {
  BodyTargets t;
  int i = 0;
  auto get3 = [&]() {
    Eigen::Vector3d v(c[i], c[i + 1], c[i + 2]);
    i += 3;
    return v;
  };
  t.pelvis_m = get3();
  t.pelvis_yaw_rad = c[i++];
  t.trunk_yaw_rad = c[i++];
  t.trunk_pitch_rad = c[i++];
  t.trunk_roll_rad = c[i++];
  t.left_ankle_m = get3();
  t.right_ankle_m = get3();
  t.left_wrist_m = get3();
  t.right_wrist_m = get3();
  t.left_knee_pole = get3();
  t.right_knee_pole = get3();
  t.left_elbow_pole = get3();
  t.right_elbow_pole = get3();
  t.head_yaw_rad = c[i++];
  t.head_pitch_rad = c[i++];
  return t;
}

// Fritsch–Butland tangent at an interior key from the neighbouring secant
// slopes d0, d1 over spans h0, h1: zero at a local extremum or flat side (so a
// held value stays exactly constant and nothing overshoots), else a weighted
// harmonic mean. C1 and monotonicity-preserving.
double MonotoneTangent(double d0, double d1, double h0, double h1) {
  if (d0 * d1 <= 0) return 0;
  return 3 * (h0 + h1) / ((2 * h1 + h0) / d0 + (h1 + 2 * h0) / d1);
}

}  // namespace

void KeyframedBody::AddKey(double t_s, const BodyTargets& targets) {
  if (!std::isfinite(t_s) || (!times_.empty() && !(t_s > times_.back()))) {
    std::string got = fmt::format("{:g}", t_s);
    if (!times_.empty()) got += fmt::format(" after {:g}", times_.back());
    throw InputError("KeyframedBody.AddKey.t_s",
                     fmt::format("key times must be finite and strictly increasing (got {})", got));
  }
  BodyTargets key = targets;
  if (!keys_.empty()) {
    // Unwrap the angles so that consecutive keys differ by the shortest arc.
    Channels prev = Pack(keys_.back());
    Channels cur = Pack(key);
    for (int ch : kAngleChannels) cur[ch] = prev[ch] + WrapAngle(cur[ch] - prev[ch]);
    key = Unpack(cur);
  }
  times_.push_back(t_s);
  keys_.push_back(key);
}

BodyTargets KeyframedBody::TargetsAt(double t_s) const {
  if (keys_.empty()) return BodyTargets{};
  if (!(t_s > times_.front())) return keys_.front();
  if (!(t_s < times_.back())) return keys_.back();
  const size_t n = times_.size();
  size_t i = std::upper_bound(times_.begin(), times_.end(), t_s) - times_.begin() - 1;
  const double t0 = times_[i], t1 = times_[i + 1];
  const double h = t1 - t0;
  const double s = (t_s - t0) / h;
  const Channels p0 = Pack(keys_[i]), p1 = Pack(keys_[i + 1]);
  Channels pm{}, pp{};
  if (i > 0) pm = Pack(keys_[i - 1]);
  if (i + 2 < n) pp = Pack(keys_[i + 2]);
  const double h0 = i > 0 ? t0 - times_[i - 1] : 0;
  const double h2 = i + 2 < n ? times_[i + 2] - t1 : 0;
  // Cubic Hermite basis.
  const double s2 = s * s, s3 = s2 * s;
  const double b00 = 2 * s3 - 3 * s2 + 1, b10 = s3 - 2 * s2 + s;
  const double b01 = -2 * s3 + 3 * s2, b11 = s3 - s2;
  Channels out{};
  for (int c = 0; c < kNumChannels; ++c) {
    const double d = (p1[c] - p0[c]) / h;
    const double m0 = i > 0 ? MonotoneTangent((p0[c] - pm[c]) / h0, d, h0, h) : 0;
    const double m1 = i + 2 < n ? MonotoneTangent(d, (pp[c] - p1[c]) / h2, h, h2) : 0;
    out[c] = b00 * p0[c] + b10 * h * m0 + b01 * p1[c] + b11 * h * m1;
  }
  return Unpack(out);
}

Pose3d KeyframedBody::PoseAt(const BodyProportions& proportions, double t_s) const {
  return SolvePose(proportions, TargetsAt(t_s));
}

double KeyframedBody::FirstTime() const { return times_.empty() ? 0 : times_.front(); }
double KeyframedBody::LastTime() const { return times_.empty() ? 0 : times_.back(); }

std::vector<BodyCapsule> BodyCapsules(const BodyProportions& p, const Pose3d& pose) {
  const double h = p.height_m;
  std::vector<BodyCapsule> out;
  out.reserve(std::size(kLimbCapsules) + 6);
  for (const CapsuleDef& d : kLimbCapsules) {
    out.push_back(
        {CocoIndex(d.a), CocoIndex(d.b), d.radius * h, pose[CocoIndex(d.a)], pose[CocoIndex(d.b)]});
  }
  const Eigen::Vector3d pelvis =
      0.5 * (pose[CocoIndex(CocoJoint::kRightHip)] + pose[CocoIndex(CocoJoint::kLeftHip)]);
  const Eigen::Vector3d neck = pose[CocoIndex(CocoJoint::kNeck)];
  // Trunk core (chest and belly depth): mid-hip is not a COCO joint, so the
  // capsule is tagged with the neck at both ends.
  out.push_back({CocoIndex(CocoJoint::kNeck), CocoIndex(CocoJoint::kNeck), kTorsoCoreRadius * h,
                 pelvis + (neck - pelvis) * 0.15, neck - (neck - pelvis) * 0.12});
  // Head sphere: centre between the ears, nudged toward the nose.
  const Eigen::Vector3d ear_mid =
      0.5 * (pose[CocoIndex(CocoJoint::kRightEar)] + pose[CocoIndex(CocoJoint::kLeftEar)]);
  Eigen::Vector3d head_forward = pose[CocoIndex(CocoJoint::kNose)] - ear_mid;
  head_forward.normalize();
  const Eigen::Vector3d head_centre = ear_mid + kHeadCentreForward * h * head_forward +
                                      (kHeadCentreUp - kEarUp) * h * (ear_mid - neck).normalized();
  out.push_back({CocoIndex(CocoJoint::kNeck), CocoIndex(CocoJoint::kNose), kNeckRadius * h, neck,
                 head_centre});
  out.push_back({CocoIndex(CocoJoint::kNose), CocoIndex(CocoJoint::kNose), kHeadRadius * h,
                 head_centre, head_centre});
  // Feet: flat, pointing where the knee points (horizontally), falling back on
  // the pelvis's facing when the leg is straight.
  const Eigen::Vector3d right =
      pose[CocoIndex(CocoJoint::kRightHip)] - pose[CocoIndex(CocoJoint::kLeftHip)];
  Eigen::Vector3d pelvis_forward = Eigen::Vector3d::UnitZ().cross(right);
  pelvis_forward.z() = 0;
  if (pelvis_forward.norm() > 1e-12) pelvis_forward.normalize();
  const CocoJoint legs[2][3] = {
      {CocoJoint::kRightHip, CocoJoint::kRightKnee, CocoJoint::kRightAnkle},
      {CocoJoint::kLeftHip, CocoJoint::kLeftKnee, CocoJoint::kLeftAnkle}};
  for (const auto& leg : legs) {
    const Eigen::Vector3d hip = pose[CocoIndex(leg[0])], knee = pose[CocoIndex(leg[1])],
                          ankle = pose[CocoIndex(leg[2])];
    Eigen::Vector3d axis = ankle - hip;
    if (axis.norm() > 1e-12) axis.normalize();
    Eigen::Vector3d bend = (knee - hip) - (knee - hip).dot(axis) * axis;
    bend.z() = 0;
    Eigen::Vector3d dir = bend + 0.02 * h * pelvis_forward;
    if (dir.norm() < 1e-12) dir = Eigen::Vector3d::UnitY();
    dir.normalize();
    const Eigen::Vector3d sole =
        ankle - (p.AnkleHeight() - kFootRadius * h) * Eigen::Vector3d::UnitZ();
    out.push_back({CocoIndex(leg[2]), CocoIndex(leg[2]), kFootRadius * h,
                   sole - kFootBack * h * dir, sole + kFootForward * h * dir});
  }
  return out;
}

double JointRadius(const BodyProportions& p, int joint) {
  if (joint < 0 || joint >= kNumCocoJoints) return 0;
  const CocoJoint j = static_cast<CocoJoint>(joint);
  switch (j) {
    case CocoJoint::kNose:
    case CocoJoint::kRightEye:
    case CocoJoint::kLeftEye:
    case CocoJoint::kRightEar:
    case CocoJoint::kLeftEar:
      return kHeadRadius * p.height_m;
    case CocoJoint::kNeck:
      return std::max(kTorsoCoreRadius, kNeckRadius) * p.height_m;
    default:
      break;
  }
  double r = 0;
  for (const CapsuleDef& d : kLimbCapsules) {
    if (d.a == j || d.b == j) r = std::max(r, d.radius);
  }
  if (j == CocoJoint::kRightAnkle || j == CocoJoint::kLeftAnkle) r = std::max(r, kFootRadius);
  return r * p.height_m;
}

BodyTargets MirrorTargetsAcrossX0(const BodyTargets& t) {
  auto m = [](const Eigen::Vector3d& v) { return Eigen::Vector3d(-v.x(), v.y(), v.z()); };
  BodyTargets o = t;
  o.pelvis_m = m(t.pelvis_m);
  o.pelvis_yaw_rad = -t.pelvis_yaw_rad;
  o.trunk_yaw_rad = -t.trunk_yaw_rad;
  o.trunk_roll_rad = -t.trunk_roll_rad;
  o.left_ankle_m = m(t.right_ankle_m);
  o.right_ankle_m = m(t.left_ankle_m);
  o.left_wrist_m = m(t.right_wrist_m);
  o.right_wrist_m = m(t.left_wrist_m);
  o.left_knee_pole = m(t.right_knee_pole);
  o.right_knee_pole = m(t.left_knee_pole);
  o.left_elbow_pole = m(t.right_elbow_pole);
  o.right_elbow_pole = m(t.left_elbow_pole);
  o.head_yaw_rad = -t.head_yaw_rad;
  return o;
}

}  // namespace lego
