#include "sim/physics/batted_ball.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

// The two interior probes of a golden-section search for a minimum of f on
// [a, b], after at most max_iterations steps or once b - a <= tolerance, or as
// soon as a probe's value is <= stop_at_or_below.
struct GoldenProbes {
  double c, d, fc, fd;
};
template <class F>
GoldenProbes GoldenSectionMinimum(const F& f, double a, double b, double tolerance,
                                  int max_iterations, double stop_at_or_below) {
  constexpr double kInvPhi = 0.6180339887498949;
  double c = b - kInvPhi * (b - a), d = a + kInvPhi * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < max_iterations && b - a > tolerance; ++i) {
    if (fc <= stop_at_or_below || fd <= stop_at_or_below) break;
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - kInvPhi * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + kInvPhi * (b - a);
      fd = f(d);
    }
  }
  return {c, d, fc, fd};
}

constexpr double kRadToDeg = 180.0 / kPi;

}  // namespace

BallBatGap BallBatGapAt(const Eigen::Vector3d& ball_m, double ball_radius_m, const BatState& bat) {
  const Eigen::Vector3d axis = bat.tip_m - bat.knob_m;
  const double len2 = axis.squaredNorm();
  double s = len2 > 0 ? (ball_m - bat.knob_m).dot(axis) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  BallBatGap g;
  g.s = s;
  g.distance_m = (ball_m - bat.PointAt(s)).norm();
  g.gap_m = g.distance_m - (ball_radius_m + bat.RadiusAt(s));
  return g;
}

void ContactSearchOptions::Check() const {
  const OptionCheck check("ContactSearchOptions");
  check.RangeAbove("scan_step_s", scan_step_s, 0, 0.01);
  check.Expect(
      std::isfinite(time_tolerance_s) && time_tolerance_s > 0 && time_tolerance_s <= scan_step_s,
      "time_tolerance_s", "must be finite and in (0, scan_step_s]", time_tolerance_s);
  check.Positive("max_closing_speed_m_s", max_closing_speed_m_s);
}

std::optional<BatBallContact> FindBatBallContact(const BallFlight& pitch, const BatMotionFn& bat,
                                                 double t_begin, double t_end,
                                                 const ContactSearchOptions& options) {
  options.Check();
  const double r_ball = pitch.options().ball_radius_m;
  const double lo_t = std::max(t_begin, pitch.StartTime());
  const double hi_t = std::min(t_end, pitch.EndTime());
  if (!(hi_t >= lo_t)) return std::nullopt;
  auto gap = [&](double t) { return BallBatGapAt(pitch.PositionAt(t), r_ball, bat(t)).gap_m; };

  // Returns the first time in (a, b] with gap <= 0, given gap(a) > 0 >= gap(b).
  auto bisect = [&](double a, double b) {
    for (int i = 0; i < 200 && b - a > options.time_tolerance_s; ++i) {
      const double mid = 0.5 * (a + b);
      (gap(mid) > 0 ? a : b) = mid;
    }
    return b;
  };

  std::optional<double> t_contact;
  double prev_t = lo_t;
  double prev_gap = gap(lo_t);
  if (prev_gap <= 0) t_contact = lo_t;
  const double h = options.scan_step_s;
  const double near = options.max_closing_speed_m_s * h;
  const int n = static_cast<int>(std::ceil((hi_t - lo_t) / h));
  for (int k = 1; k <= n && !t_contact; ++k) {
    const double t = std::min(hi_t, lo_t + k * h);
    const double g = gap(t);
    if (g <= 0) {
      t_contact = bisect(prev_t, t);
    } else if (std::min(prev_gap, g) < near) {
      // Search the gap's minimum inside (prev_t, t): a graze between samples.
      const GoldenProbes p = GoldenSectionMinimum(gap, prev_t, t, options.time_tolerance_s, 60,
                                                  /*stop_at_or_below=*/0.0);
      if (p.fc <= 0 || p.fd <= 0) t_contact = bisect(prev_t, p.fc <= 0 ? p.c : p.d);
    }
    prev_t = t;
    prev_gap = g;
  }
  if (!t_contact) return std::nullopt;

  BatBallContact c;
  c.time_s = *t_contact;
  c.ball_m = pitch.PositionAt(c.time_s);
  c.ball_velocity_m_s = pitch.VelocityAt(c.time_s);
  const BatState b = bat(c.time_s);
  const BallBatGap g = BallBatGapAt(c.ball_m, r_ball, b);
  c.s = g.s;
  c.bat_radius_m = b.RadiusAt(g.s);
  c.axis_point_m = b.PointAt(g.s);
  const Eigen::Vector3d off = c.ball_m - c.axis_point_m;
  if (off.norm() > 1e-12) {
    c.normal = off.normalized();
  } else {
    // Ball centre on the axis (only when the search started inside the bat):
    // push against the ball's motion relative to the bat.
    c.normal = -c.ball_velocity_m_s.normalized();
  }
  constexpr double kDt = 1e-6;
  c.bat_velocity_m_s =
      (bat(c.time_s + kDt).PointAt(g.s) - bat(c.time_s - kDt).PointAt(g.s)) / (2 * kDt);
  return c;
}

double MinimumBallBatGap(const BallFlight& pitch, const BatMotionFn& bat, double t_begin,
                         double t_end, const ContactSearchOptions& options, double* time_s) {
  options.Check();
  const double r_ball = pitch.options().ball_radius_m;
  const double lo_t = std::max(t_begin, pitch.StartTime());
  const double hi_t = std::min(t_end, pitch.EndTime());
  if (time_s) *time_s = lo_t;
  if (!(hi_t >= lo_t)) return std::numeric_limits<double>::infinity();
  auto gap = [&](double t) { return BallBatGapAt(pitch.PositionAt(t), r_ball, bat(t)).gap_m; };
  const double h = options.scan_step_s;
  const int n = std::max(1, static_cast<int>(std::ceil((hi_t - lo_t) / h)));
  auto t_at = [&](int k) { return std::min(hi_t, lo_t + k * h); };
  std::vector<double> g(n + 1);
  for (int k = 0; k <= n; ++k) g[k] = gap(t_at(k));
  double best = g[0], best_t = lo_t;
  for (int k = 0; k <= n; ++k) {
    if (g[k] < best) best = g[k], best_t = t_at(k);
    const bool local_min = (k == 0 || g[k] <= g[k - 1]) && (k == n || g[k] <= g[k + 1]);
    if (!local_min) continue;
    // Refine on [t_{k-1}, t_{k+1}].
    const GoldenProbes p = GoldenSectionMinimum(gap, t_at(std::max(0, k - 1)),
                                                t_at(std::min(n, k + 1)), options.time_tolerance_s,
                                                80, -std::numeric_limits<double>::infinity());
    if (p.fc < best) best = p.fc, best_t = p.c;
    if (p.fd < best) best = p.fd, best_t = p.d;
  }
  if (time_s) *time_s = best_t;
  return best;
}

void BattedBallOptions::Check() const {
  const OptionCheck check("BattedBallOptions");
  check.Range("sweet_spot_efficiency", sweet_spot_efficiency, 0, 1);
  check.Expect(std::isfinite(min_efficiency) && min_efficiency >= 0 &&
                   min_efficiency <= sweet_spot_efficiency,
               "min_efficiency", "must be finite and in [0, sweet_spot_efficiency]",
               min_efficiency);
  check.NonNegative("efficiency_falloff_per_m2", efficiency_falloff_per_m2);
  check.Range("friction_share", friction_share, 0, 1);
  check.RangeAbove("flight_time_step_s", flight_time_step_s, 0, 0.01);
  check.RangeAbove("flight_max_duration_s", flight_max_duration_s, 0, 60);
  check.Expect(std::isfinite(flight_stop_below_y_m), "flight_stop_below_y_m", "must be finite",
               flight_stop_below_y_m);
}

double CollisionEfficiencyAt(double s, const BattedBallOptions& options) {
  const double off = (std::clamp(s, 0.0, 1.0) - BatState::kSweetSpotS) * BatState::kLengthM;
  return std::max(options.min_efficiency,
                  options.sweet_spot_efficiency - options.efficiency_falloff_per_m2 * off * off);
}

double ExitSpeedAlongNormal(double bat_speed_m_s, double ball_speed_m_s, double q) {
  return bat_speed_m_s + q * (bat_speed_m_s - ball_speed_m_s);
}

BatBallExit ComputeBatBallExit(const BatBallContact& contact,
                               const Eigen::Vector3d& pitch_spin_rad_s, double ball_radius_m,
                               const BattedBallOptions& options) {
  options.Check();
  BatBallExit out;
  const Eigen::Vector3d& n = contact.normal;
  const Eigen::Vector3d& v_bat = contact.bat_velocity_m_s;
  const Eigen::Vector3d u = contact.ball_velocity_m_s - v_bat;  // ball relative to the bat point
  const double u_n = u.dot(n);
  const Eigen::Vector3d u_t = u - u_n * n;
  out.efficiency = CollisionEfficiencyAt(contact.s, options);
  // Normal: the 1D collision in the bat point's frame (v_bat + q (v_bat - v_ball)).
  const double u_n_out =
      u_n < 0
          ? ExitSpeedAlongNormal(v_bat.dot(n), contact.ball_velocity_m_s.dot(n), out.efficiency) -
                v_bat.dot(n)
          : u_n;
  // Tangential: slip of the ball's surface at the contact point (which sits at
  // -r n from the ball's centre) over the bat's surface.
  const Eigen::Vector3d slip = u_t - ball_radius_m * pitch_spin_rad_s.cross(n);
  const Eigen::Vector3d slip_t = slip - slip.dot(n) * n;
  const double k = u_n < 0 ? options.friction_share : 0.0;
  const Eigen::Vector3d dv_t = -k * (2.0 / 7.0) * slip_t;
  const Eigen::Vector3d dw = k * (5.0 / 7.0) * n.cross(slip_t) / ball_radius_m;
  out.velocity_m_s = v_bat + u_n_out * n + u_t + dv_t;
  out.spin_rad_s = pitch_spin_rad_s + dw;
  const Eigen::Vector3d& v = out.velocity_m_s;
  out.exit_speed_mph = MpsToMph(v.norm());
  const double horizontal = std::hypot(v.x(), v.y());
  out.launch_angle_deg = std::atan2(v.z(), horizontal) * kRadToDeg;
  out.spray_angle_deg = std::atan2(v.x(), v.y()) * kRadToDeg;
  out.fair = horizontal > 0 && std::abs(out.spray_angle_deg) <= 45.0;
  return out;
}

BattedBall HitBall(const BatBallContact& contact, const BallFlight& pitch,
                   const BattedBallOptions& options) {
  options.Check();
  const BatBallExit exit =
      ComputeBatBallExit(contact, pitch.spin_rad_s(), pitch.options().ball_radius_m, options);
  BallFlightOptions flight_options = pitch.options();
  flight_options.time_step_s = options.flight_time_step_s;
  flight_options.max_duration_s = options.flight_max_duration_s;
  flight_options.stop_below_y_m = options.flight_stop_below_y_m;
  return BattedBall{contact, exit,
                    BallFlight::Integrate(contact.time_s, contact.ball_m, exit.velocity_m_s,
                                          exit.spin_rad_s, pitch.air_density(), flight_options)};
}

}  // namespace lego
