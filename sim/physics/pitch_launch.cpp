#include "sim/physics/pitch_launch.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <optional>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

// Unit launch direction toward the plate (−y) for horizontal angle `yaw`
// (positive toward +x) and vertical angle `pitch` (positive up), radians.
Eigen::Vector3d LaunchDirection(double yaw, double pitch) {
  return {std::cos(pitch) * std::sin(yaw), -std::cos(pitch) * std::cos(yaw), std::sin(pitch)};
}

struct Shot {
  BallFlight flight;
  std::optional<Eigen::Vector2d> miss;  // (x, z) at the plate minus target; none if never there.
};

}  // namespace

void PitchSpec::Check() const {
  const OptionCheck check("PitchSpec");
  check.Expect(!type.empty(), "type", "must not be empty");
  check.Finite("release_time_s", release_time_s);
  for (int i = 0; i < 3; ++i) check.Finite("release_m", release_m[i]);
  if (!(release_m.y() > kPlateFrontYM)) {
    check.Fail("release_m",
               fmt::format("release_m.y must be > {:g} m (in front of the plate, got {:g})",
                           kPlateFrontYM, release_m.y()));
  }
  check.Expect(release_m.z() > 0.0, "release_m", "release_m.z must be > 0 (above the ground)");
  if (!(std::isfinite(release_speed_mph) && release_speed_mph > 0.0 &&
        release_speed_mph <= 200.0)) {
    check.Fail("release_speed_mph",
               fmt::format("must be finite and in (0, 200] mph (got {:g})", release_speed_mph));
  }
  check.NonNegative("spin_rpm", spin_rpm);
  check.Finite("spin_tilt_deg", spin_tilt_deg);
  if (!(std::isfinite(spin_efficiency) && spin_efficiency >= 0.0 && spin_efficiency <= 1.0)) {
    check.Fail("spin_efficiency", fmt::format("must be in [0, 1] (got {:g})", spin_efficiency));
  }
  check.Finite("plate_target_m", plate_target_m.x());
  check.Finite("plate_target_m", plate_target_m.y());
}

Eigen::Vector3d PitchSpinVector(const Eigen::Vector3d& velocity, double spin_rpm,
                                double spin_tilt_deg, double spin_efficiency) {
  const double speed = velocity.norm();
  if (!(speed > 0.0) || !velocity.allFinite()) {
    throw InputError("PitchSpinVector velocity", "must be finite and non-zero");
  }
  const Eigen::Vector3d v_hat = velocity / speed;
  const Eigen::Vector3d z_world = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d z_perp = z_world - z_world.dot(v_hat) * v_hat;
  if (z_perp.norm() < 1e-9) {
    throw InputError("PitchSpinVector velocity", "must not be vertical (spin tilt undefined)");
  }
  z_perp.normalize();
  const Eigen::Vector3d x_perp = z_perp.cross(v_hat);  // unit, world x for v along −y.
  const double tilt = spin_tilt_deg * kPi / 180.0;
  const Eigen::Vector3d m = std::cos(tilt) * z_perp + std::sin(tilt) * x_perp;
  const Eigen::Vector3d omega_t_hat = v_hat.cross(m);  // ω_T × v̂ = m.
  const double e = spin_efficiency;
  const double omega = spin_rpm * 2.0 * kPi / 60.0;
  return omega * (e * omega_t_hat + std::sqrt(std::max(0.0, 1.0 - e * e)) * v_hat);
}

namespace {

constexpr double kPlateY = PitchSpec::kPlateFrontYM;

// Shots of one pitch at the plate target, aimed by launch angles.
struct PitchAimer {
  const PitchSpec& spec;
  double air_density;
  const BallFlightOptions& options;
  const OptionCheck& check;
  double speed;  // m/s
  Eigen::Vector2d target;

  // The flight launched at (yaw, pitch) and its miss at the plate.
  Shot Shoot(double yaw, double pitch) const {
    const Eigen::Vector3d v0 = speed * LaunchDirection(yaw, pitch);
    const Eigen::Vector3d spin =
        PitchSpinVector(v0, spec.spin_rpm, spec.spin_tilt_deg, spec.spin_efficiency);
    Shot shot{
        BallFlight::Integrate(spec.release_time_s, spec.release_m, v0, spin, air_density, options),
        std::nullopt};
    if (const auto t = shot.flight.TimeAtY(kPlateY)) {
      const Eigen::Vector3d p = shot.flight.PositionAt(*t);
      shot.miss = Eigen::Vector2d(p.x() - target.x(), p.z() - target.y());
    }
    return shot;
  }

  // Refuses the target, saying `why`.
  void Unreachable(const std::string& why) const {
    const Eigen::Vector3d& r0 = spec.release_m;
    check.Fail("plate_target_m",
               fmt::format("target (x {:g}, z {:g}) m at y = {:g} m cannot be reached from "
                           "release_m ({:g}, {:g}, {:g}) at {:g} mph: {}",
                           target.x(), target.y(), kPlateY, r0.x(), r0.y(), r0.z(),
                           spec.release_speed_mph, why));
  }
};

// First aim: straight at the target, then raised (and turned) by the drop
// that the launch acceleration (gravity, Magnus) perpendicular to the line of
// sight would cause over the flight time.
Eigen::Vector2d FirstAim(const PitchAimer& aimer) {
  const PitchSpec& spec = aimer.spec;
  const double speed = aimer.speed;
  const Eigen::Vector3d& r0 = spec.release_m;
  const Eigen::Vector3d to_target =
      Eigen::Vector3d(aimer.target.x(), kPlateY, aimer.target.y()) - r0;
  auto angles_toward = [](const Eigen::Vector3d& d) {
    return Eigen::Vector2d(std::atan2(d.x(), -d.y()), std::atan2(d.z(), std::hypot(d.x(), d.y())));
  };
  const Eigen::Vector2d angles = angles_toward(to_target);
  const Eigen::Vector3d v0 = speed * LaunchDirection(angles[0], angles[1]);
  const Eigen::Vector3d spin =
      PitchSpinVector(v0, spec.spin_rpm, spec.spin_tilt_deg, spec.spin_efficiency);
  const Eigen::Vector3d a0 = BallFlight::Acceleration(v0, spin, aimer.air_density, aimer.options);
  const Eigen::Vector3d u = to_target.normalized();
  const Eigen::Vector3d a_perp = a0 - a0.dot(u) * u;
  // Drag slows the ball: estimate the flight time from the launch deceleration.
  const double decel = std::max(0.0, -a0.dot(u));
  const double dist = to_target.norm();
  const double t_guess = dist / std::max(0.5 * speed, speed - 0.5 * decel * dist / speed);
  return angles_toward(to_target - 0.5 * a_perp * t_guess * t_guess);
}

// Damped Newton on the two angles until the miss is below kTolM (or stalls);
// `best` is the shot at `angles` on entry and the best shot on return.
void RefineAim(const PitchAimer& aimer, Eigen::Vector2d* angles, Shot* best) {
  constexpr double kTolM = 1e-6;
  constexpr double kDelta = 1e-6;  // finite-difference step on the angles, rad.
  constexpr int kMaxIterations = 30;
  for (int iter = 0; iter < kMaxIterations && best->miss->norm() > kTolM; ++iter) {
    Eigen::Matrix2d jac;
    for (int j = 0; j < 2; ++j) {
      Eigen::Vector2d probe = *angles;
      probe[j] += kDelta;
      const Shot s = aimer.Shoot(probe[0], probe[1]);
      if (!s.miss) aimer.Unreachable("the flight leaves the plate region while aiming");
      jac.col(j) = (*s.miss - *best->miss) / kDelta;
    }
    if (std::abs(jac.determinant()) < 1e-12) {
      aimer.Unreachable("the aim has no effect on the crossing");
    }
    const Eigen::Vector2d step = -jac.partialPivLu().solve(*best->miss);
    // Damped Newton: halve the step until the miss shrinks.
    bool improved = false;
    for (double scale = 1.0; scale > 1e-4; scale *= 0.5) {
      const Eigen::Vector2d trial = *angles + scale * step;
      Shot s = aimer.Shoot(trial[0], trial[1]);
      if (s.miss && s.miss->norm() < best->miss->norm()) {
        *angles = trial;
        *best = std::move(s);
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  if (best->miss->norm() > kTolM) {
    aimer.Unreachable(
        fmt::format("the aim solve stalled {:g} m from the target", best->miss->norm()));
  }
}

}  // namespace

BallFlight SimulatePitch(const PitchSpec& spec, double air_density,
                         const BallFlightOptions& options) {
  spec.Check();
  options.Check();
  if (!(options.stop_below_y_m < kPlateY)) {
    throw InputError("BallFlightOptions.stop_below_y_m",
                     fmt::format("must be < {:g} m so the flight reaches the plate (got {:g})",
                                 kPlateY, options.stop_below_y_m));
  }
  const OptionCheck check("PitchSpec");
  if (!(spec.plate_target_m.y() > options.ball_radius_m)) {
    check.Fail("plate_target_m",
               fmt::format("z = {:g} m cannot be reached: the ball touches the ground below "
                           "z = {:g} m and bounces are not modelled",
                           spec.plate_target_m.y(), options.ball_radius_m));
  }

  const PitchAimer aimer{
      spec, air_density, options, check, MphToMps(spec.release_speed_mph), spec.plate_target_m};
  Eigen::Vector2d angles = FirstAim(aimer);
  // If that flight lands (or times out) before the plate, aim higher.
  Shot best = aimer.Shoot(angles[0], angles[1]);
  for (int i = 0; i < 40 && !best.miss && angles[1] < 1.2; ++i) {
    angles[1] += 2.0 * kPi / 180.0;
    best = aimer.Shoot(angles[0], angles[1]);
  }
  if (!best.miss) {
    aimer.Unreachable("every aim lands or times out before the plate (too slow?)");
  }
  RefineAim(aimer, &angles, &best);
  return std::move(best.flight);
}

}  // namespace lego
