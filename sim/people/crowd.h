#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/people/body_primitives.h"
#include "sim/scene/stadium_geometry.h"
#include "tracker/core/camera.h"

namespace lego {

// One moving spectator (StadiumOptions::moving_spectators): seated in a seat
// the static mesh leaves empty, made of four capsules (torso, head, two
// arms) that sway, nod and clap, wave, drink or fidget. Every motion is a sum
// of sinusoids whose amplitudes, frequencies and phases are drawn per
// spectator from the scene seed, so a spectator's motion depends only on
// (seed, seat).
struct MovingSpectator {
  enum class Action : uint8_t { kRest, kClap, kWave, kDrink };
  SpectatorSeat seat;
  SpectatorLook look;
  Action action = Action::kRest;
  double sway_amplitude_rad = 0, sway_hz = 0, sway_phase = 0;
  double nod_amplitude_m = 0, nod_hz = 0, nod_phase = 0;
  double arm_amplitude_m = 0, arm_hz = 0, arm_phase = 0;

  // The four capsules at scene time t: torso, head (a sphere), left arm,
  // right arm (shoulder to hand).
  std::vector<CapsuleSegment> SegmentsAt(double t_s) const;

  // No point of any capsule moves faster than this (m/s): the bound of the
  // drawn amplitudes × 2π × frequencies, summed over the motions that move
  // a point.
  static constexpr double kMaxPointSpeedMps = 2.6;
};

// The moving spectators of `options` (StadiumSeats' moving seats, in seat
// order), their motions drawn from `seed`.
std::vector<MovingSpectator> MovingSpectators(const StadiumOptions& options, uint64_t seed);

// Those of `spectators` that camera may see (a 1.5 m ball around each seat
// lies wholly in front of the camera and projects into the image), so
// per-frame work stays with what a block sees. Spectators within 1.6 m of the
// camera's image plane are left out.
std::vector<MovingSpectator> SpectatorsInView(const std::vector<MovingSpectator>& spectators,
                                              const Camera& camera);

// All of `spectators` as one MovingBody (4 segments each, shirt on torso and
// arms, skin on the head); empty segments_at when there are none.
MovingBody CrowdBody(std::vector<MovingSpectator> spectators, int instance_id);

}  // namespace lego
