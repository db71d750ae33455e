#include "tracker/core/pitchfx_model.h"

#include <fmt/format.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// NaN -> null, so a derived value that does not exist is visibly absent.
nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace

Eigen::Vector3d PitchFx9::PositionAt(double t) const {
  const double tau = t - t0_s;
  return p0_m + tau * v0_m_s + (0.5 * tau * tau) * a_m_s2;
}

Eigen::Vector3d PitchFx9::VelocityAt(double t) const { return v0_m_s + (t - t0_s) * a_m_s2; }

std::optional<double> PitchFx9::TimeAtY(double y) const {
  // Solve 1/2 ay tau^2 + vy tau + (y0 - y) = 0 for the root where vy + ay tau
  // has the sign of vy, in the cancellation-free form
  //   tau = 2 (y - y0) / (vy + sign(vy) sqrt(vy^2 + 2 ay (y - y0))),
  // which also covers ay = 0.
  const double vy = v0_m_s.y(), ay = a_m_s2.y(), dy = y - p0_m.y();
  if (dy == 0) return t0_s;
  if (vy == 0 || !std::isfinite(vy) || !std::isfinite(ay) || !std::isfinite(dy)) {
    return std::nullopt;
  }
  const double disc = vy * vy + 2 * ay * dy;
  if (disc < 0) return std::nullopt;
  const double denom = vy + std::copysign(std::sqrt(disc), vy);
  return t0_s + 2 * dy / denom;
}

std::optional<PitchFx9> PitchFx9::ReferencedAtY(double y) const {
  const std::optional<double> t = TimeAtY(y);
  if (!t) return std::nullopt;
  PitchFx9 out = *this;
  out.t0_s = *t;
  out.p0_m = PositionAt(*t);
  out.p0_m.y() = y;  // exact by construction; remove rounding
  out.v0_m_s = VelocityAt(*t);
  return out;
}

double PitchFx9::StartSpeed() const { return v0_m_s.norm(); }

double PitchFx9::EndSpeed() const {
  const std::optional<double> t = TimeAtY(kPitchFxPlateY);
  return t ? VelocityAt(*t).norm() : kNaN;
}

Eigen::Vector2d PitchFx9::PfxInches() const {
  const std::optional<double> t40 = TimeAtY(kPitchFxPfxStartY);
  const std::optional<double> tp = TimeAtY(kPitchFxPlateY);
  if (!t40 || !tp) return {kNaN, kNaN};
  const double t = *tp - *t40;
  return {MetersToInches(0.5 * a_m_s2.x() * t * t),
          MetersToInches(0.5 * (a_m_s2.z() + kStandardGravity) * t * t)};
}

Eigen::Vector2d PitchFx9::PlateCrossing() const {
  const std::optional<double> t = TimeAtY(kPitchFxPlateY);
  if (!t) return {kNaN, kNaN};
  const Eigen::Vector3d p = PositionAt(*t);
  return {p.x(), p.z()};
}

nlohmann::json PitchFx9::ToJson() const {
  const Eigen::Vector2d pfx = PfxInches();
  const Eigen::Vector2d plate = PlateCrossing();
  nlohmann::json j;
  j["t0_s"] = t0_s;
  j["x0_m"] = p0_m.x();
  j["y0_m"] = p0_m.y();
  j["z0_m"] = p0_m.z();
  j["vx0_m_s"] = v0_m_s.x();
  j["vy0_m_s"] = v0_m_s.y();
  j["vz0_m_s"] = v0_m_s.z();
  j["ax_m_s2"] = a_m_s2.x();
  j["ay_m_s2"] = a_m_s2.y();
  j["az_m_s2"] = a_m_s2.z();
  j["start_speed_mph"] = NumberOrNull(MpsToMph(StartSpeed()));
  j["end_speed_mph"] = NumberOrNull(MpsToMph(EndSpeed()));
  j["pfx_x_in"] = NumberOrNull(pfx.x());
  j["pfx_z_in"] = NumberOrNull(pfx.y());
  j["px_m"] = NumberOrNull(plate.x());
  j["pz_m"] = NumberOrNull(plate.y());
  return j;
}

PitchFx9 PitchFx9::FromJson(const JsonView& view) {
  PitchFx9 f;
  f.t0_s = view.Double("t0_s");
  f.p0_m = {view.Double("x0_m"), view.Double("y0_m"), view.Double("z0_m")};
  f.v0_m_s = {view.Double("vx0_m_s"), view.Double("vy0_m_s"), view.Double("vz0_m_s")};
  f.a_m_s2 = {view.Double("ax_m_s2"), view.Double("ay_m_s2"), view.Double("az_m_s2")};
  return f;
}

PitchFx9 FitPitchFxToPositions(const std::vector<double>& times,
                               const std::vector<Eigen::Vector3d>& positions, double y0) {
  const char* kWhere = "FitPitchFxToPositions";
  if (times.size() != positions.size()) {
    throw InputError(kWhere, fmt::format("times ({}) and positions ({}) differ in size",
                                         times.size(), positions.size()));
  }
  const int n = static_cast<int>(times.size());
  if (n < 3) {
    throw InputError(kWhere, fmt::format("need at least 3 samples, got {}", n));
  }
  if (!std::isfinite(y0)) throw InputError(kWhere, "y0 must be finite");
  double t_mean = 0;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(times[i]) || !positions[i].allFinite()) {
      throw InputError(kWhere, fmt::format("sample {} is not finite", i));
    }
    t_mean += times[i];
  }
  t_mean /= n;
  // Centre and scale time for conditioning: columns 1, s, s^2/2 with s = tau / span.
  double span = 0;
  for (double t : times) span = std::max(span, std::abs(t - t_mean));
  if (span <= 0) throw InputError(kWhere, "sample times must span at least three values");
  Eigen::MatrixXd design(n, 3);
  Eigen::MatrixXd rhs(n, 3);
  for (int i = 0; i < n; ++i) {
    const double s = (times[i] - t_mean) / span;
    design(i, 0) = 1;
    design(i, 1) = s;
    design(i, 2) = 0.5 * s * s;
    rhs.row(i) = positions[i].transpose();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  qr.setThreshold(1e-10);
  if (qr.rank() < 3) {
    throw InputError(kWhere, "sample times must span at least three distinct values");
  }
  const Eigen::Matrix3d coef = qr.solve(rhs);  // rows: c0, c1 * span, c2 * span^2
  PitchFx9 fit;
  fit.t0_s = t_mean;
  fit.p0_m = coef.row(0).transpose();
  fit.v0_m_s = coef.row(1).transpose() / span;
  fit.a_m_s2 = coef.row(2).transpose() / (span * span);
  if (std::optional<PitchFx9> at_y0 = fit.ReferencedAtY(y0)) return *at_y0;
  return fit;
}

}  // namespace lego
