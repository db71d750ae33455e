#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "tracker/core/units.h"

namespace lego {

// Settings of the ball-flight integrator and the ball itself. Defaults: an RK4
// step of 0.1 ms, the official ball (5.125 oz, 9.125 in circumference).
struct BallFlightOptions {
  double time_step_s = 1e-4;     // RK4 step; samples are stored at this spacing.
  double max_duration_s = 3.0;   // flight ends at most this long after launch.
  double stop_below_y_m = -3.0;  // flight ends when the ball passes below this y.
  bool drag = true;              // aerodynamic drag, Cd = 0.3008 + 0.0292·rpm/1000.
  bool magnus = true;            // Magnus lift, CL = 1.120·S/(0.583 + 2.333·S).
  double ball_mass_kg = 5.125 * 0.028349523125;       // 5.125 oz
  double ball_radius_m = 9.125 * 0.0254 / (2 * kPi);  // 9.125 in around

  // Throws InputError naming the field when a value is not finite or breaks:
  // time_step_s > 0, max_duration_s > 0, max_duration_s / time_step_s <= 1e7
  // (bounded memory), ball_mass_kg > 0, ball_radius_m > 0.
  void Check() const;
};

// One integrated ball flight (Alan Nathan's pitch model: gravity, drag, Magnus
// lift with a constant spin vector). Immutable once built; cheap to query at any
// time. Positions and velocities are in the world frame (m, m/s).
class BallFlight {
 public:
  // Why the integration ended.
  enum class StopReason { kMaxDuration, kBelowStopY, kGround };

  // One RK4 sample.
  struct Sample {
    double t_s;
    Eigen::Vector3d p_m;
    Eigen::Vector3d v_m_s;
  };

  // Standard gravity, m/s² (acts along −z).
  static constexpr double kGravityMPerS2 = kStandardGravity;

  // Acceleration (m/s²) of a ball moving at `v` with spin vector `spin_rad_s`
  // (right-hand rule, world frame) in air of density `air_density` (kg/m³):
  //   a = −(ρ A Cd/(2m))|v|v + (ρ A CL/(2m))|v|²(ω̂ × v̂) − g ẑ,
  // Cd = 0.3008 + 0.0292·rpm/1000, CL = 1.120·S/(0.583 + 2.333·S), S = r|ω|/|v|.
  // Drag/Magnus terms are dropped when disabled in `options` or when |v| or |ω|
  // is zero. The Magnus term is always perpendicular to v (does no work).
  static Eigen::Vector3d Acceleration(const Eigen::Vector3d& v, const Eigen::Vector3d& spin_rad_s,
                                      double air_density, const BallFlightOptions& options);

  // Integrates from (t0, p0, v0) with classical RK4 at options.time_step_s. The
  // flight ends at the first of: y < stop_below_y_m, z < ball_radius_m (the ball
  // touches the ground; no bounce is modelled), or t0 + max_duration_s. The last
  // sample sits on the stopping event (crossing solved on the interpolant and
  // re-stepped with RK4). If p0 already satisfies a stop condition the flight
  // has zero duration. Throws InputError on invalid options (options.Check()),
  // non-finite inputs or a negative / non-finite air density.
  static BallFlight Integrate(double t0, const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                              const Eigen::Vector3d& spin_rad_s, double air_density,
                              const BallFlightOptions& options);

  // Position at scene time t: cubic Hermite interpolation of the RK4 samples
  // (positions and velocities), error far below 1e-6 m at the default step.
  // Before StartTime() returns the launch point (ball held still), after
  // EndTime() the last position (ball stopped).
  Eigen::Vector3d PositionAt(double t) const;
  // Velocity at t: derivative of the same interpolant (continuous at samples,
  // equal to the RK4 velocity there). Zero outside [StartTime(), EndTime()].
  Eigen::Vector3d VelocityAt(double t) const;

  double StartTime() const { return samples_.front().t_s; }
  double EndTime() const { return samples_.back().t_s; }
  StopReason stop_reason() const { return stop_reason_; }

  // First time in [StartTime(), EndTime()] at which the ball's y equals `y`
  // (first sign change of y − `y` between samples, then bisection on the
  // interpolant to better than 1e-9 s); nullopt when it never gets there.
  std::optional<double> TimeAtY(double y) const;

  const Eigen::Vector3d& spin_rad_s() const { return spin_rad_s_; }
  double air_density() const { return air_density_; }
  const BallFlightOptions& options() const { return options_; }
  // The RK4 samples, strictly increasing in time; at least one.
  const std::vector<Sample>& samples() const { return samples_; }

 private:
  BallFlight() = default;
  // Index k with samples_[k].t_s <= t < samples_[k+1].t_s; t must lie inside.
  size_t SegmentAt(double t) const;

  std::vector<Sample> samples_;
  Eigen::Vector3d spin_rad_s_ = Eigen::Vector3d::Zero();
  double air_density_ = 0;
  BallFlightOptions options_;
  StopReason stop_reason_ = StopReason::kMaxDuration;
};

}  // namespace lego
