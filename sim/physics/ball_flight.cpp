#include "sim/physics/ball_flight.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

using Sample = BallFlight::Sample;

// Cubic Hermite interpolant between two samples at fraction s of the interval.
Eigen::Vector3d HermitePosition(const Sample& a, const Sample& b, double s) {
  const double h = b.t_s - a.t_s;
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * a.p_m + (s3 - 2 * s2 + s) * h * a.v_m_s +
         (-2 * s3 + 3 * s2) * b.p_m + (s3 - s2) * h * b.v_m_s;
}

Eigen::Vector3d HermiteVelocity(const Sample& a, const Sample& b, double s) {
  const double h = b.t_s - a.t_s;
  const double s2 = s * s;
  return ((6 * s2 - 6 * s) * a.p_m + (-6 * s2 + 6 * s) * b.p_m) / h +
         (3 * s2 - 4 * s + 1) * a.v_m_s + (3 * s2 - 2 * s) * b.v_m_s;
}

// Smallest s in (0, 1] found by bisection where f(s) < 0, given f(0) >= 0 and
// f(1) < 0; returns the bracket's midpoint once it is narrower than `tol`.
template <typename F>
double BisectSignChange(F f, double tol) {
  double lo = 0.0, hi = 1.0;
  const double flo = f(lo);
  for (int i = 0; i < 200 && hi - lo > tol; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double fm = f(mid);
    if ((fm >= 0.0) == (flo >= 0.0)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

bool IsFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

void BallFlightOptions::Check() const {
  const OptionCheck check("BallFlightOptions");
  check.Positive("time_step_s", time_step_s);
  check.Positive("max_duration_s", max_duration_s);
  if (max_duration_s / time_step_s > 1e7) {
    check.Fail("time_step_s",
               fmt::format("max_duration_s / time_step_s must be <= 1e7 samples (got {:g} / {:g})",
                           max_duration_s, time_step_s));
  }
  check.Finite("stop_below_y_m", stop_below_y_m);
  check.Positive("ball_mass_kg", ball_mass_kg);
  check.Positive("ball_radius_m", ball_radius_m);
}

Eigen::Vector3d BallFlight::Acceleration(const Eigen::Vector3d& v,
                                         const Eigen::Vector3d& spin_rad_s, double air_density,
                                         const BallFlightOptions& options) {
  Eigen::Vector3d a(0.0, 0.0, -kGravityMPerS2);
  const double speed = v.norm();
  if (speed <= 0.0 || air_density <= 0.0) return a;
  const double r = options.ball_radius_m;
  // ρ A / (2 m), 1/m.
  const double k = air_density * kPi * r * r / (2.0 * options.ball_mass_kg);
  const double omega = spin_rad_s.norm();
  if (options.drag) {
    const double rpm = omega * 60.0 / (2.0 * kPi);
    const double cd = 0.3008 + 0.0292 * rpm / 1000.0;
    a -= k * cd * speed * v;
  }
  if (options.magnus && omega > 0.0) {
    const double s = r * omega / speed;
    const double cl = 1.120 * s / (0.583 + 2.333 * s);
    // |v|² (ω̂ × v̂) = |v| (ω × v) / |ω|.
    a += k * cl * speed / omega * spin_rad_s.cross(v);
  }
  return a;
}

BallFlight BallFlight::Integrate(double t0, const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                 const Eigen::Vector3d& spin_rad_s, double air_density,
                                 const BallFlightOptions& options) {
  options.Check();
  if (!std::isfinite(t0)) throw InputError("BallFlight::Integrate t0", "must be finite");
  if (!IsFinite(p0)) throw InputError("BallFlight::Integrate p0", "must be finite");
  if (!IsFinite(v0)) throw InputError("BallFlight::Integrate v0", "must be finite");
  if (!IsFinite(spin_rad_s)) {
    throw InputError("BallFlight::Integrate spin_rad_s", "must be finite");
  }
  if (!(std::isfinite(air_density) && air_density >= 0.0)) {
    throw InputError("BallFlight::Integrate air_density",
                     fmt::format("must be finite and >= 0 kg/m^3 (got {:g})", air_density));
  }

  BallFlight flight;
  flight.spin_rad_s_ = spin_rad_s;
  flight.air_density_ = air_density;
  flight.options_ = options;
  const double radius = options.ball_radius_m;
  const double stop_y = options.stop_below_y_m;
  // >= 0 while the flight goes on; < 0 once a stop condition holds.
  auto margin = [&](const Eigen::Vector3d& p) { return std::min(p.y() - stop_y, p.z() - radius); };
  auto reason_at = [&](const Eigen::Vector3d& p) {
    return p.y() < stop_y ? StopReason::kBelowStopY : StopReason::kGround;
  };
  auto accel = [&](const Eigen::Vector3d& v) {
    return Acceleration(v, spin_rad_s, air_density, options);
  };
  auto rk4 = [&](const Sample& s, double h) {
    const Eigen::Vector3d& p = s.p_m;
    const Eigen::Vector3d& v = s.v_m_s;
    const Eigen::Vector3d a1 = accel(v);
    const Eigen::Vector3d v2 = v + 0.5 * h * a1;
    const Eigen::Vector3d a2 = accel(v2);
    const Eigen::Vector3d v3 = v + 0.5 * h * a2;
    const Eigen::Vector3d a3 = accel(v3);
    const Eigen::Vector3d v4 = v + h * a3;
    const Eigen::Vector3d a4 = accel(v4);
    Sample out;
    out.t_s = s.t_s + h;
    out.p_m = p + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4);
    out.v_m_s = v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    return out;
  };

  std::vector<Sample>& samples = flight.samples_;
  const double dt = options.time_step_s;
  const double t_end = t0 + options.max_duration_s;
  const auto num_steps = static_cast<long>(std::ceil(options.max_duration_s / dt - 1e-9));
  samples.reserve(static_cast<size_t>(std::min(num_steps, 100000L)) + 2);
  samples.push_back({t0, p0, v0});
  if (margin(p0) < 0.0) {
    flight.stop_reason_ = reason_at(p0);
    return flight;
  }
  flight.stop_reason_ = StopReason::kMaxDuration;
  for (long k = 0; k < num_steps; ++k) {
    const Sample& prev = samples.back();
    const double t_next = (k + 1 == num_steps) ? t_end : t0 + static_cast<double>(k + 1) * dt;
    const double h = t_next - prev.t_s;
    if (!(h > 0.0)) break;
    Sample next = rk4(prev, h);
    if (margin(next.p_m) >= 0.0) {
      samples.push_back(next);
      continue;
    }
    // A stop condition is met inside this step: end the flight on it.
    const Sample a = prev;
    const double s =
        BisectSignChange([&](double u) { return margin(HermitePosition(a, next, u)); }, 1e-13);
    flight.stop_reason_ = reason_at(next.p_m);
    const double h_stop = s * h;
    if (h_stop > 1e-12) samples.push_back(rk4(a, h_stop));
    break;
  }
  return flight;
}

size_t BallFlight::SegmentAt(double t) const {
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                             [](double value, const Sample& s) { return value < s.t_s; });
  const auto k = static_cast<size_t>(it - samples_.begin());
  // samples_[k-1].t_s <= t < samples_[k].t_s; clamp to a valid segment.
  return std::min(k == 0 ? 0 : k - 1, samples_.size() - 2);
}

Eigen::Vector3d BallFlight::PositionAt(double t) const {
  if (samples_.size() < 2 || t <= StartTime()) return samples_.front().p_m;
  if (t >= EndTime()) return samples_.back().p_m;
  const size_t k = SegmentAt(t);
  const Sample& a = samples_[k];
  const Sample& b = samples_[k + 1];
  return HermitePosition(a, b, (t - a.t_s) / (b.t_s - a.t_s));
}

Eigen::Vector3d BallFlight::VelocityAt(double t) const {
  if (samples_.size() < 2 || t < StartTime() || t > EndTime()) return Eigen::Vector3d::Zero();
  if (t == EndTime()) return samples_.back().v_m_s;
  const size_t k = SegmentAt(t);
  const Sample& a = samples_[k];
  const Sample& b = samples_[k + 1];
  return HermiteVelocity(a, b, (t - a.t_s) / (b.t_s - a.t_s));
}

std::optional<double> BallFlight::TimeAtY(double y) const {
  if (!std::isfinite(y)) return std::nullopt;
  if (samples_.front().p_m.y() == y) return samples_.front().t_s;
  for (size_t k = 0; k + 1 < samples_.size(); ++k) {
    const Sample& a = samples_[k];
    const Sample& b = samples_[k + 1];
    const double fa = a.p_m.y() - y;
    const double fb = b.p_m.y() - y;
    if (fb == 0.0) return b.t_s;
    if ((fa > 0.0) == (fb > 0.0)) continue;
    const double h = b.t_s - a.t_s;
    // Bisection on the interpolant; sign of (y(s) - y) relative to its start.
    double lo = 0.0, hi = 1.0;
    const bool start_above = fa > 0.0;
    while ((hi - lo) * h > 1e-12) {
      const double mid = 0.5 * (lo + hi);
      const double fm = HermitePosition(a, b, mid).y() - y;
      if ((fm > 0.0) == start_above && fm != 0.0) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return a.t_s + h * 0.5 * (lo + hi);
  }
  return std::nullopt;
}

}  // namespace lego
