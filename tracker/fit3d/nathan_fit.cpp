#include "tracker/fit3d/nathan_fit.h"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"
#include "tracker/fit3d/camera_projection.h"
#include "tracker/fit3d/fit_support.h"
#include "tracker/fit3d/statcast_pitch.h"

namespace lego {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadPerSToRpm = 60.0 / (2 * kPi);

// Two unit vectors perpendicular to v and to each other: the transverse
// spin's basis (e1 horizontal when v is not vertical).
std::pair<Eigen::Vector3d, Eigen::Vector3d> TransverseBasis(const Eigen::Vector3d& v) {
  const Eigen::Vector3d v_hat = v.normalized();
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitZ().cross(v_hat);
  if (e1.norm() < 1e-9) e1 = Eigen::Vector3d::UnitX().cross(v_hat);
  e1.normalize();
  return {e1, v_hat.cross(e1)};
}

// Pixel residual of the Nathan flight from state (p, v) at t_ref with spin
// s1 e1 + s2 e2 + s3 e3 (e3 along the velocity at t_ref), at time offset tau.
class NathanReprojectionCost {
 public:
  NathanReprojectionCost(const Camera& camera, double tau, const Eigen::Vector2d& pixel,
                         const Eigen::Matrix3d& basis, const NathanFitOptions& options)
      : projection_(camera), tau_(tau), pixel_(pixel), basis_(basis), options_(options) {}

  template <typename T>
  bool operator()(const T* const state, const T* const spin, T* residual) const {
    T omega[3];
    for (int i = 0; i < 3; ++i) {
      omega[i] = spin[0] * basis_(i, 0) + spin[1] * basis_(i, 1) + spin[2] * basis_(i, 2);
    }
    T p[3], v[3];
    NathanStateAt(state, state + 3, omega, tau_, options_, p, v);
    T pixel[2];
    if (!projection_(p, pixel)) return false;
    residual[0] = pixel[0] - pixel_.x();
    residual[1] = pixel[1] - pixel_.y();
    return true;
  }

 private:
  CameraProjection projection_;
  double tau_;
  Eigen::Vector2d pixel_;
  Eigen::Matrix3d basis_;  // columns e1, e2 (across the velocity), e3 (along it)
  NathanFitOptions options_;
};

// Spin rates and axis, with their standard deviations, from the spin
// components s in `basis` and their 3x3 covariance (NaN: not computed),
// split against the velocity `v_release` at the first observation: like
// Statcast's, at the release. (The velocity turns by several degrees over the
// flight, and with it the split of a constant spin into transverse and gyro
// parts: 5 degrees move 9 % of a 1600 rpm gyro spin across.)
void SetSpinReport(const Eigen::Vector3d& s, const Eigen::Matrix3d& covariance,
                   const Eigen::Matrix3d& basis, bool full, const Eigen::Vector3d& v_release,
                   NathanFitResult* r) {
  const Eigen::Vector3d omega = basis * s;
  r->spin_rad_s = omega;
  const Eigen::Vector3d v_hat = v_release.normalized();
  const Eigen::Vector3d transverse = omega - omega.dot(v_hat) * v_hat;
  const double rate = transverse.norm();
  r->spin_rate_transverse_rpm = rate * kRadPerSToRpm;
  if (rate > 0) r->spin_axis_deg = StatcastSpinAxisDeg(transverse.cross(v_release));
  if (full) r->spin_rate_gyro_rpm = std::abs(omega.dot(v_hat)) * kRadPerSToRpm;
  if (!covariance.allFinite() || !(rate > 0)) return;
  const Eigen::Matrix3d world = basis * covariance * basis.transpose();
  const Eigen::Vector3d along = transverse / rate;
  // Turning the spin about the velocity turns the Magnus direction, and so
  // the axis, by the same angle.
  const Eigen::Vector3d turn = v_hat.cross(along);
  r->spin_rate_transverse_sd_rpm = std::sqrt(along.dot(world * along)) * kRadPerSToRpm;
  r->spin_axis_sd_deg = std::sqrt(turn.dot(world * turn)) / rate * 180.0 / kPi;
  if (full) r->spin_rate_gyro_sd_rpm = std::sqrt(v_hat.dot(world * v_hat)) * kRadPerSToRpm;
}

}  // namespace

void NathanFitOptions::Check() const {
  const OptionCheck check("NathanFitOptions");
  check.RangeAbove("air_density_kg_m3", air_density_kg_m3, 0, 5);
  check.Positive("ball_mass_kg", ball_mass_kg);
  check.Positive("ball_radius_m", ball_radius_m);
  check.RangeAbove("time_step_s", time_step_s, 0, 0.05);
  check.Positive("huber_px", huber_px);
  check.Expect(max_iterations >= 1, "max_iterations", ">= 1", max_iterations);
}

Eigen::Vector3d NathanFitResult::PositionAt(double t, const NathanFitOptions& options) const {
  Eigen::Vector3d p, v;
  NathanStateAt(position_m.data(), velocity_m_s.data(), spin_rad_s.data(), t - t_ref_s, options,
                p.data(), v.data());
  return p;
}

Eigen::Vector3d NathanFitResult::VelocityAt(double t, const NathanFitOptions& options) const {
  Eigen::Vector3d p, v;
  NathanStateAt(position_m.data(), velocity_m_s.data(), spin_rad_s.data(), t - t_ref_s, options,
                p.data(), v.data());
  return v;
}

Eigen::Vector2d NathanFitResult::CrossingAtY(const NathanFitOptions& options, double y) const {
  // The ball moves toward -y: y(t) decreases through the flight.
  double lo = t_ref_s - 1.0, hi = t_ref_s + 1.0;
  if (!(PositionAt(lo, options).y() > y && PositionAt(hi, options).y() < y)) {
    return Eigen::Vector2d::Constant(kNaN);
  }
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (PositionAt(mid, options).y() > y ? lo : hi) = mid;
  }
  const Eigen::Vector3d p = PositionAt(0.5 * (lo + hi), options);
  return {p.x(), p.z()};
}

NathanFitResult FitNathan(const std::vector<BlockObservation>& observations,
                          const std::vector<Camera>& cameras, const PitchFx9& start,
                          const NathanFitOptions& options) {
  options.Check();
  NathanFitResult result;
  result.rms_px.assign(cameras.size(), kNaN);
  CheckBlockObservations(observations, cameras);
  if (observations.size() < 8) {
    result.reason = fmt::format("need at least 8 observations, got {}", observations.size());
    return result;
  }
  const double t_ref = MeanObservationTime(observations);
  result.t_ref_s = t_ref;
  double state[6];
  Eigen::Map<Eigen::Vector3d>{state} = start.PositionAt(t_ref);
  Eigen::Map<Eigen::Vector3d>{state + 3} = start.VelocityAt(t_ref);
  const auto [e1, e2] = TransverseBasis(start.VelocityAt(t_ref));
  Eigen::Matrix3d basis;
  basis << e1, e2, start.VelocityAt(t_ref).normalized();
  const bool full = options.spin_model == NathanSpinModel::kFull;
  // The gyro part starts off zero: at zero the cost is flat in it (it enters
  // through |ω| only), so the solver would never leave.
  double spin[3] = {0, 0, full ? 100.0 : 0.0};

  ceres::Problem problem;
  std::vector<const BlockObservation*> used;
  for (const BlockObservation& o : observations) {
    if (!cameras[o.block].ProjectToPixel(start.PositionAt(o.time_s))) continue;
    auto* cost = new ceres::AutoDiffCostFunction<NathanReprojectionCost, 2, 6, 3>(
        new NathanReprojectionCost(cameras[o.block], o.time_s - t_ref, o.pixel, basis, options));
    problem.AddResidualBlock(cost, new ceres::HuberLoss(options.huber_px), state, spin);
    used.push_back(&o);
  }
  if (used.size() < 8) {
    result.reason = "fewer than 8 observations in front of their cameras at the start";
    return result;
  }
  if (!full) problem.SetManifold(spin, new ceres::SubsetManifold(3, {2}));
  const ceres::Solver::Summary summary = SolveQuietly(&problem, options.max_iterations);
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.final_cost = summary.final_cost;
  if (!summary.IsSolutionUsable()) {
    result.reason = "Ceres: " + summary.message;
    return result;
  }
  result.position_m = Eigen::Map<Eigen::Vector3d>(state);
  result.velocity_m_s = Eigen::Map<Eigen::Vector3d>(state + 3);

  Eigen::Matrix3d spin_covariance = Eigen::Matrix3d::Constant(kNaN);
  if (const auto c = ScaledCovariances(&problem, {{spin, 3}}, summary.final_cost,
                                       2 * static_cast<int>(used.size()), full ? 9 : 8)) {
    spin_covariance = (*c)[0];
  }
  double first_time = std::numeric_limits<double>::infinity();
  for (const BlockObservation* o : used) first_time = std::min(first_time, o->time_s);
  // The velocity at the first observation of the fitted flight, spin included.
  result.spin_rad_s = basis * Eigen::Vector3d(spin[0], spin[1], spin[2]);
  SetSpinReport(Eigen::Vector3d(spin[0], spin[1], spin[2]), spin_covariance, basis, full,
                result.VelocityAt(first_time, options), &result);

  std::vector<double> sum_sq(cameras.size(), 0.0);
  std::vector<int> count(cameras.size(), 0);
  for (const BlockObservation* o : used) {
    const auto px = cameras[o->block].ProjectToPixel(result.PositionAt(o->time_s, options));
    const double err = px ? (*px - o->pixel).norm() : std::numeric_limits<double>::infinity();
    sum_sq[o->block] += err * err;
    ++count[o->block];
  }
  for (size_t b = 0; b < cameras.size(); ++b) {
    if (count[b] > 0) result.rms_px[b] = std::sqrt(sum_sq[b] / count[b]);
  }
  result.ok = true;
  return result;
}

}  // namespace lego
