#pragma once

#include <Eigen/Core>
#include <string>

#include "sim/physics/ball_flight.h"

namespace lego {

// One pitch as a pitcher throws it: where and when it leaves the hand, how fast,
// with what spin, and where it crosses the front plane of home plate.
struct PitchSpec {
  // y of the front edge of home plate (17 in from its rear point), m.
  static constexpr double kPlateFrontYM = 0.4318;

  std::string type = "FF";  // Statcast pitch code (FF, SI, FC, SL, CU, CH, ...).
  double release_time_s = 0.3;
  Eigen::Vector3d release_m{-0.5, 16.76, 1.80};
  double release_speed_mph = 94.0;
  double spin_rpm = 2280;
  // Direction of the Magnus movement seen from the catcher: 0 = straight up
  // (pure backspin), 90 = toward +x, 180 = down (topspin).
  double spin_tilt_deg = 0;
  // Transverse share of the spin; the rest is gyro spin along the velocity.
  double spin_efficiency = 1.0;
  // x and z where the ball crosses the plane y = kPlateFrontYM.
  Eigen::Vector2d plate_target_m{0.0, 0.75};

  // Throws InputError naming the field when: type is empty; a number is not
  // finite; release_m.y() <= kPlateFrontYM; release_m.z() <= 0;
  // release_speed_mph <= 0 or > 200; spin_rpm < 0; spin_efficiency outside [0, 1].
  void Check() const;
};

// Spin vector (rad/s, world) for a ball launched along `velocity`: magnitude
// spin_rpm·2π/60, transverse part e·ω̂_T with ω̂_T = v̂ × m, where
// m = cos(tilt)·ẑ' + sin(tilt)·x̂' is the Magnus direction in the plane
// perpendicular to v̂ (ẑ' = world z projected onto that plane, x̂' = ẑ' × v̂,
// world x for a pitch toward −y), and gyro part sqrt(1 − e²)·v̂. So ω × v points
// along m. Requires a velocity that is not vertical.
Eigen::Vector3d PitchSpinVector(const Eigen::Vector3d& velocity, double spin_rpm,
                                double spin_tilt_deg, double spin_efficiency);

// Simulates `spec`: starts at release_m at release_time_s with speed exactly
// release_speed_mph and solves the two launch angles (Newton iterations with a
// finite-difference Jacobian, the spin rebuilt from the current direction each
// time) so that the flight crosses y = kPlateFrontYM within 1e-6 m of
// plate_target_m. The returned flight is the one integrated with the final
// launch direction and spin. Throws InputError when spec or options are invalid
// (Check()), when options.stop_below_y_m is not below the plate, or when the
// target cannot be reached (e.g. too slow, target below the ball's radius).
BallFlight SimulatePitch(const PitchSpec& spec, double air_density,
                         const BallFlightOptions& options);

}  // namespace lego
