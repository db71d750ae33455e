#pragma once
// The physical pitch fit: Alan Nathan's flight model (gravity, drag, Magnus
// lift from a constant spin; ../shared/REFERENCE.md "Pitch flight") fitted to
// the multi-block pixel observations, giving the spin the path shows.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "tracker/core/camera.h"
#include "tracker/core/pitchfx_model.h"
#include "tracker/core/units.h"
#include "tracker/fit3d/pitchfx_fit.h"

namespace lego {

// Which spin components the physical fit frees (NathanFitOptions::spin_model).
enum class NathanSpinModel { kTransverse, kFull };

struct NathanFitOptions {
  // Fit the physical model after the nine-parameter fit (it costs about
  // 20 ms a pitch on one core).
  bool enabled = true;
  // Air density, kg/m³. `run` passes its scene's weather (REFERENCE's air
  // density formula); real footage should give the game's, which moves the
  // fitted spin rate by the same fraction (Magnus and drag scale with it).
  // Default: 70 °F, 29.92 inHg, 50 % RH, 15 ft above sea level.
  double air_density_kg_m3 = 1.194;
  // The official ball: 5.125 oz, 9.125 in around.
  double ball_mass_kg = 5.125 * 0.028349523125;
  double ball_radius_m = 9.125 * kMetersPerInch / (2 * kPi);
  // RK4 step, seconds: 2 ms keeps the integration error below 1 µm over a
  // pitch; larger steps are faster and less exact.
  double time_step_s = 0.002;
  // Which spin the fit frees. "transverse": the two components across the
  // velocity, the gyro part (along it) held at 0 — it adds no Magnus force in
  // real air. "full": all three; in the flight model the total spin also
  // sets the drag coefficient (Cd grows 0.0292 per 1000 rpm) and the lift's
  // saturation (CL of S = r|ω|/|v|), so a track precise enough to measure
  // the drag separates the gyro part from the transverse one (its sign
  // stays unknown: the fit reports |gyro|).
  NathanSpinModel spin_model = NathanSpinModel::kFull;
  // Robust loss scale, pixels, and iteration cap, as in the nine-parameter fit.
  double huber_px = 2.0;
  int max_iterations = 100;

  // Throws InputError naming the field: air density in (0, 5], mass and
  // radius > 0, time_step_s in (0, 0.05], huber_px > 0, max_iterations >= 1.
  void Check() const;
};

// Nathan's acceleration (m/s²) of a ball at velocity v with spin vector
// omega (rad/s, right-hand rule) in air of density rho:
//   a = −K Cd |v| v + K CL |v|² (ω̂ × v̂) − g ẑ,  K = ρ A / (2 m),
//   Cd = 0.3008 + 0.0292 · rpm / 1000,  CL = 1.120 S / (0.583 + 2.333 S),
//   S = r |ω| / |v|.
// The lift is written as K · 1.120 r (ω × v) / (0.583 + 2.333 S), which is
// the same and smooth at ω = 0. Templated for Ceres' automatic derivatives.
template <typename T>
void NathanAcceleration(const T* v, const T* omega, const NathanFitOptions& o, T* a) {
  using std::sqrt;
  const double area = kPi * o.ball_radius_m * o.ball_radius_m;
  const double k = o.air_density_kg_m3 * area / (2 * o.ball_mass_kg);
  const T speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + 1e-300);
  const T spin = sqrt(omega[0] * omega[0] + omega[1] * omega[1] + omega[2] * omega[2] + 1e-300);
  const T rpm = spin * (60.0 / (2 * kPi));
  const T cd = 0.3008 + 0.0292 * rpm / 1000.0;
  const T s = o.ball_radius_m * spin / speed;
  const T lift = k * 1.120 * o.ball_radius_m / (0.583 + 2.333 * s);
  const T cross[3] = {omega[1] * v[2] - omega[2] * v[1], omega[2] * v[0] - omega[0] * v[2],
                      omega[0] * v[1] - omega[1] * v[0]};
  for (int i = 0; i < 3; ++i) a[i] = -k * cd * speed * v[i] + lift * cross[i];
  a[2] -= kStandardGravity;
}

// The state (position, velocity) of the model ball at time t, integrated
// with RK4 from (p, v) at t_ref in equal steps of at most options.time_step_s.
template <typename T>
void NathanStateAt(const T* p_ref, const T* v_ref, const T* omega, double tau,
                   const NathanFitOptions& o, T* p, T* v) {
  for (int i = 0; i < 3; ++i) {
    p[i] = p_ref[i];
    v[i] = v_ref[i];
  }
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(tau) / o.time_step_s)));
  const double h = tau / steps;
  for (int n = 0; n < steps; ++n) {
    T k1v[3], k2v[3], k3v[3], k4v[3], v2[3], v3[3], v4[3];
    NathanAcceleration(v, omega, o, k1v);
    for (int i = 0; i < 3; ++i) v2[i] = v[i] + 0.5 * h * k1v[i];
    NathanAcceleration(v2, omega, o, k2v);
    for (int i = 0; i < 3; ++i) v3[i] = v[i] + 0.5 * h * k2v[i];
    NathanAcceleration(v3, omega, o, k3v);
    for (int i = 0; i < 3; ++i) v4[i] = v[i] + h * k3v[i];
    NathanAcceleration(v4, omega, o, k4v);
    for (int i = 0; i < 3; ++i) {
      // Position derivative is the velocity at each RK4 stage.
      p[i] += h / 6.0 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
      v[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
  }
}

struct NathanFitResult {
  bool ok = false;
  std::string reason;
  // The fitted state at t_ref_s (the mean observation time) and the spin.
  double t_ref_s = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
  // The fitted spin vector, rad/s (world frame). Its transverse and gyro
  // parts below are split against the velocity at the first observation
  // (nearest the release, as Statcast reports them). In real air the gyro
  // part adds no Magnus force, so the path does not show it; in this flight
  // model it leaves a weak mark through the drag and the lift's saturation,
  // which spin_model "full" uses (see NathanFitOptions::spin_model).
  Eigen::Vector3d spin_rad_s = Eigen::Vector3d::Zero();
  // |gyro spin| (rpm) and its sd with spin_model "full"; NaN otherwise.
  double spin_rate_gyro_rpm = std::numeric_limits<double>::quiet_NaN();
  double spin_rate_gyro_sd_rpm = std::numeric_limits<double>::quiet_NaN();
  double spin_rate_transverse_rpm = std::numeric_limits<double>::quiet_NaN();
  double spin_rate_transverse_sd_rpm = std::numeric_limits<double>::quiet_NaN();
  // Statcast's spin_axis (degrees, 180 = pure backspin, 0 = pure topspin,
  // clock face seen from behind the pitcher) and its standard deviation.
  double spin_axis_deg = std::numeric_limits<double>::quiet_NaN();
  double spin_axis_sd_deg = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> rms_px;  // per block, NaN without observations
  int iterations = 0;
  double final_cost = 0;

  // (x, z) where the fitted flight reaches y (default: the front of the
  // plate, 17 in), by bisection on t in [t_ref - 1 s, t_ref + 1 s]; NaN when
  // it does not get there in that time.
  Eigen::Vector2d CrossingAtY(const NathanFitOptions& options, double y = kPitchFxPlateY) const;
  // Position and velocity of the fitted flight at scene time t.
  Eigen::Vector3d PositionAt(double t, const NathanFitOptions& options) const;
  Eigen::Vector3d VelocityAt(double t, const NathanFitOptions& options) const;
};

// Fits the initial state and the two transverse spin components to the
// observations (times on one clock: apply the nine-parameter fit's clock
// corrections first), starting from the nine-parameter fit `start` with no
// spin. Observations behind their camera at the start are not used.
// Throws InputError for invalid options or observations.
NathanFitResult FitNathan(const std::vector<BlockObservation>& observations,
                          const std::vector<Camera>& cameras, const PitchFx9& start,
                          const NathanFitOptions& options = {});

}  // namespace lego
