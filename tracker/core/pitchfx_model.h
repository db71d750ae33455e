#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "tracker/core/json_reader.h"
#include "tracker/core/units.h"

namespace lego {

// PITCHf/x reference distances along y (world frame, metres).
// y0 of the nine-parameter fit: 50 ft from the rear point of the plate.
inline constexpr double kPitchFxY0 = 50.0 * kMetersPerFoot;
// Start of the pfx movement interval: 40 ft.
inline constexpr double kPitchFxPfxStartY = 40.0 * kMetersPerFoot;
// Front edge of the plate, 17/12 ft = 17 in: where end speed and px, pz are taken.
inline constexpr double kPitchFxPlateY = 17.0 * kMetersPerInch;

// The PITCHf/x nine-parameter constant-acceleration pitch model, in SI and the
// world frame (x to the catcher's right, y toward the pitcher, z up):
//   p(t) = p0 + v0 (t - t0) + 1/2 a (t - t0)^2.
// p0_m.y() is the reference distance y0 (normally kPitchFxY0) and t0_s the
// scene time at which the ball is there.
struct PitchFx9 {
  double t0_s = 0;                                   // scene time at which y = y0
  Eigen::Vector3d p0_m = Eigen::Vector3d::Zero();    // position at t0; y0 = 15.24 m
  Eigen::Vector3d v0_m_s = Eigen::Vector3d::Zero();  // velocity at t0
  Eigen::Vector3d a_m_s2 = Eigen::Vector3d::Zero();  // constant acceleration

  // Position at scene time t (exact polynomial, any t).
  Eigen::Vector3d PositionAt(double t) const;
  // Velocity at scene time t.
  Eigen::Vector3d VelocityAt(double t) const;
  // Scene time at which the ball is at distance y, on the monotone branch of
  // y(t) through t0 (the ball keeps the sign of vy between t0 and the answer).
  // nullopt when y(t) never takes that value on that branch or vy0 = 0.
  std::optional<double> TimeAtY(double y) const;
  // The same trajectory re-expressed with its reference at distance y (t0, p0,
  // v0 moved; a unchanged); nullopt when TimeAtY(y) is.
  std::optional<PitchFx9> ReferencedAtY(double y) const;

  // |v| at t0 (PITCHf/x start_speed when p0.y = 50 ft), m/s.
  double StartSpeed() const;
  // |v| where the ball reaches the front of the plate (y = 17/12 ft), m/s; NaN
  // when it never does.
  double EndSpeed() const;
  // PITCHf/x movement in inches: pfx_x = 1/2 ax T^2, pfx_z = 1/2 (az + g) T^2,
  // T the flight time from y = 40 ft to y = 17/12 ft, g = kStandardGravity.
  // NaN components when either distance is never reached.
  Eigen::Vector2d PfxInches() const;
  // (x, z) in metres where the ball reaches y = 17/12 ft; NaN when it never does.
  Eigen::Vector2d PlateCrossing() const;

  // Every parameter and derived quantity, each key carrying its unit: t0_s,
  // x0_m, y0_m, z0_m, vx0_m_s, vy0_m_s, vz0_m_s, ax_m_s2, ay_m_s2, az_m_s2,
  // start_speed_mph, end_speed_mph, pfx_x_in, pfx_z_in, px_m, pz_m. Undefined
  // derived values (NaN) are written as null.
  nlohmann::json ToJson() const;
  // Reads the ten parameters written by ToJson (derived keys are ignored).
  // Throws InputError naming the file and key when one is missing or not finite.
  static PitchFx9 FromJson(const JsonView& view);
};

// Least-squares fit of the constant-acceleration model to 3D samples
// (independently per axis, exact for samples of such a trajectory), re-expressed
// so that p0.y() = y0 and t0_s is the time the fitted trajectory is there.
// If the fitted y(t) never reaches y0 (degenerate data), the reference stays at
// the mean sample time and p0.y() != y0: callers who need y0 must check it.
// Throws InputError when the sizes differ, there are fewer than 3 samples, the
// times do not span at least three distinct values, or a value is not finite.
PitchFx9 FitPitchFxToPositions(const std::vector<double>& times,
                               const std::vector<Eigen::Vector3d>& positions,
                               double y0 = kPitchFxY0);

}  // namespace lego
