#include "sim/people/crowd.h"

#include <cmath>
#include <memory>
#include <pcg_random.hpp>

#include "tracker/core/random_streams.h"

namespace lego {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

double Uniform(pcg32& rng, double lo, double hi) { return lo + (hi - lo) * Uniform01(rng); }

}  // namespace

// Speed bound (kMaxPointSpeedMps) of the capsule end points: sway turns the
// trunk about the hips by at most 0.07 rad at <= 0.8 Hz, moving points within
// 0.8 m of the hips by <= 0.28 m/s; the nod adds <= 0.03 m at 1.5 Hz
// (0.28 m/s) to the head; the hands add at most 0.155 m at 2 Hz (kWave,
// 1.95 m/s), 0.04 m at 3 Hz (kClap, 0.76 m/s), a 0.35 m reach at 0.4 Hz
// (kDrink, 0.44 m/s) or 0.03 m at 1 Hz (kRest). Worst case 2.3 m/s < 2.6.
std::vector<CapsuleSegment> MovingSpectator::SegmentsAt(double t) const {
  const double sc = look.scale;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d& f = seat.toward_field;
  const Eigen::Vector3d& a = seat.along_row;
  const Eigen::Vector3d& hip = seat.hip_m;
  const double sway = sway_amplitude_rad * std::sin(kTwoPi * sway_hz * t + sway_phase);
  const Eigen::Vector3d trunk_up = std::cos(sway) * up + std::sin(sway) * a;
  const Eigen::Vector3d trunk_side = std::cos(sway) * a - std::sin(sway) * up;
  const Eigen::Vector3d neck = hip + 0.04 * f + 0.56 * sc * trunk_up;
  const double nod = nod_amplitude_m * std::sin(kTwoPi * nod_hz * t + nod_phase);
  const Eigen::Vector3d head = neck + 0.16 * sc * trunk_up + nod * f;
  const Eigen::Vector3d shoulder_l = neck - 0.07 * sc * trunk_up - 0.19 * sc * trunk_side;
  const Eigen::Vector3d shoulder_r = neck - 0.07 * sc * trunk_up + 0.19 * sc * trunk_side;
  const double phase = kTwoPi * arm_hz * t + arm_phase;
  const double s = std::sin(phase);
  // Hands resting on the lap by default.
  Eigen::Vector3d hand_l = hip + 0.30 * sc * f - 0.14 * sc * a + 0.08 * up;
  Eigen::Vector3d hand_r = hip + 0.30 * sc * f + 0.14 * sc * a + 0.08 * up;
  switch (action) {
    case Action::kRest:
      hand_l += arm_amplitude_m * s * f;
      hand_r += arm_amplitude_m * std::sin(phase + 1.3) * a;
      break;
    case Action::kClap: {
      const Eigen::Vector3d mid = neck - 0.22 * sc * trunk_up + 0.32 * sc * f;
      const double half = 0.035 + arm_amplitude_m * (0.5 + 0.5 * s);
      hand_l = mid - half * trunk_side;
      hand_r = mid + half * trunk_side;
      break;
    }
    case Action::kWave:
      hand_r = shoulder_r + 0.5 * sc * up + 0.08 * f + arm_amplitude_m * s * a;
      break;
    case Action::kDrink: {
      const Eigen::Vector3d mouth = head + 0.14 * f - 0.06 * up;
      const double w = 0.5 - 0.5 * std::cos(phase);  // 0 on the lap, 1 at the mouth
      hand_r = hand_r + w * (arm_amplitude_m / 0.5) * (mouth - hand_r);
      break;
    }
  }
  std::vector<CapsuleSegment> out(4);
  out[0] = {hip + 0.04 * f + 0.12 * sc * trunk_up, neck - 0.08 * sc * trunk_up, 0.17 * sc,
            0.15 * sc};
  out[1] = {head, head, 0.105 * sc, 0.105 * sc};
  out[2] = {shoulder_l, hand_l, 0.055 * sc, 0.045 * sc};
  out[3] = {shoulder_r, hand_r, 0.055 * sc, 0.045 * sc};
  return out;
}

std::vector<MovingSpectator> MovingSpectators(const StadiumOptions& options, uint64_t seed) {
  std::vector<MovingSpectator> out;
  const std::vector<SpectatorSeat> seats = StadiumSeats(options);
  for (size_t i = 0; i < seats.size(); ++i) {
    if (!seats[i].moving) continue;
    pcg32 rng(SplitMix64(seed ^ Fnv1a64("moving_spectator")), SplitMix64(i));
    MovingSpectator m;
    m.seat = seats[i];
    m.look = SpectatorLookFor(seats[i].colour_key);
    m.sway_amplitude_rad = Uniform(rng, 0.01, 0.07);
    m.sway_hz = Uniform(rng, 0.2, 0.8);
    m.sway_phase = Uniform(rng, 0, kTwoPi);
    m.nod_amplitude_m = Uniform(rng, 0.005, 0.03);
    m.nod_hz = Uniform(rng, 0.3, 1.5);
    m.nod_phase = Uniform(rng, 0, kTwoPi);
    const double u = Uniform01(rng);
    m.arm_phase = Uniform(rng, 0, kTwoPi);
    if (u < 0.35) {
      m.action = MovingSpectator::Action::kRest;
      m.arm_amplitude_m = Uniform(rng, 0.01, 0.03);
      m.arm_hz = Uniform(rng, 0.3, 1.0);
    } else if (u < 0.65) {
      m.action = MovingSpectator::Action::kClap;
      m.arm_amplitude_m = Uniform(rng, 0.03, 0.08);
      m.arm_hz = Uniform(rng, 1.5, 3.0);
    } else if (u < 0.85) {
      m.action = MovingSpectator::Action::kWave;
      m.arm_amplitude_m = Uniform(rng, 0.06, 0.155);
      m.arm_hz = Uniform(rng, 0.8, 2.0);
    } else {
      m.action = MovingSpectator::Action::kDrink;
      m.arm_amplitude_m = Uniform(rng, 0.10, 0.25);
      m.arm_hz = Uniform(rng, 0.15, 0.4);
    }
    out.push_back(m);
  }
  return out;
}

std::vector<MovingSpectator> SpectatorsInView(const std::vector<MovingSpectator>& spectators,
                                              const Camera& camera) {
  std::vector<MovingSpectator> out;
  for (const MovingSpectator& m : spectators) {
    const Eigen::Vector3d c = m.seat.hip_m + 0.4 * Eigen::Vector3d::UnitZ();
    constexpr double kRadius = 1.5;
    // Only spectators wholly in front of the camera: one that reaches behind
    // its image plane would make the renderer ray-cast the whole frame, and
    // near that plane the view holds next to nothing.
    const Eigen::Vector3d pc = camera.cam_from_world * c;
    if (pc.z() < kRadius + 0.1) continue;
    const auto px = camera.ProjectToPixel(c);
    if (!px) continue;
    // Pixel radius of the ball, doubled for lens distortion at the border.
    const double r = 2.0 * camera.fx * kRadius / pc.z() + 2.0;
    if (px->x() >= -r && px->x() <= camera.width - 1 + r && px->y() >= -r &&
        px->y() <= camera.height - 1 + r) {
      out.push_back(m);
    }
  }
  return out;
}

MovingBody CrowdBody(std::vector<MovingSpectator> spectators, int instance_id) {
  MovingBody body;
  body.instance_id = instance_id;
  body.albedo.clear();
  for (const MovingSpectator& m : spectators) {
    body.albedo.push_back(m.look.shirt);
    body.albedo.push_back(m.look.skin);
    body.albedo.push_back(m.look.shirt);
    body.albedo.push_back(m.look.shirt);
  }
  if (spectators.empty()) return body;
  auto shared = std::make_shared<const std::vector<MovingSpectator>>(std::move(spectators));
  body.segments_at = [shared](double t) {
    std::vector<CapsuleSegment> segs;
    segs.reserve(4 * shared->size());
    for (const MovingSpectator& m : *shared) {
      for (const CapsuleSegment& s : m.SegmentsAt(t)) segs.push_back(s);
    }
    return segs;
  };
  return body;
}

}  // namespace lego
