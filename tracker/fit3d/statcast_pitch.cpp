#include "tracker/fit3d/statcast_pitch.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <optional>

#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The rubber's front edge from the rear point of the plate: 60 ft 6 in.
constexpr double kRubberFrontFt = 60.5;
constexpr double kInchesPerFoot = 12.0;
constexpr double kDegreesPerRadian = 180.0 / kPi;

// The columns in CSV order; the first kComputedColumns come from the
// trajectory, the last two (spin) are copied from the estimate.
struct Column {
  const char* name;
  double StatcastPitch::*value;
  double StatcastPitch::*sd;
};
constexpr int kComputedColumns = 14;
const std::array<Column, 16> kColumns = {{
    {"release_speed", &StatcastPitch::release_speed, &StatcastPitch::release_speed_sd},
    {"release_pos_x", &StatcastPitch::release_pos_x, &StatcastPitch::release_pos_x_sd},
    {"release_pos_z", &StatcastPitch::release_pos_z, &StatcastPitch::release_pos_z_sd},
    {"release_extension", &StatcastPitch::release_extension, &StatcastPitch::release_extension_sd},
    {"plate_x", &StatcastPitch::plate_x, &StatcastPitch::plate_x_sd},
    {"plate_z", &StatcastPitch::plate_z, &StatcastPitch::plate_z_sd},
    {"pfx_x", &StatcastPitch::pfx_x, &StatcastPitch::pfx_x_sd},
    {"pfx_z", &StatcastPitch::pfx_z, &StatcastPitch::pfx_z_sd},
    {"vx0", &StatcastPitch::vx0, &StatcastPitch::vx0_sd},
    {"vy0", &StatcastPitch::vy0, &StatcastPitch::vy0_sd},
    {"vz0", &StatcastPitch::vz0, &StatcastPitch::vz0_sd},
    {"ax", &StatcastPitch::ax, &StatcastPitch::ax_sd},
    {"ay", &StatcastPitch::ay, &StatcastPitch::ay_sd},
    {"az", &StatcastPitch::az, &StatcastPitch::az_sd},
    {"spin_rate_transverse", &StatcastPitch::spin_rate_transverse,
     &StatcastPitch::spin_rate_transverse_sd},
    {"spin_axis", &StatcastPitch::spin_axis, &StatcastPitch::spin_axis_sd},
}};

// The nine parameters (p0, v0, a) and, last, the release time relative to t0.
constexpr int kParams = 10;
using Params = Eigen::Matrix<double, kParams, 1>;
using Values = Eigen::Matrix<double, kComputedColumns, 1>;

double Feet(double meters) { return meters / kMetersPerFoot; }

void RequireFinite(bool ok, const char* field) {
  if (!ok) throw InputError(std::string("PitchEstimate.") + field, "expected finite values");
}

void CheckEstimate(const PitchEstimate& e) {
  RequireFinite(std::isfinite(e.pitchfx.t0_s), "pitchfx.t0_s");
  RequireFinite(e.pitchfx.p0_m.allFinite(), "pitchfx.p0_m");
  RequireFinite(e.pitchfx.v0_m_s.allFinite(), "pitchfx.v0_m_s");
  RequireFinite(e.pitchfx.a_m_s2.allFinite(), "pitchfx.a_m_s2");
  RequireFinite(e.covariance.allFinite(), "covariance");
  if ((e.covariance.diagonal().array() < 0).any()) {
    throw InputError("PitchEstimate.covariance", "expected variances (the diagonal) >= 0");
  }
  if (std::isinf(e.release_time_s)) {
    throw InputError("PitchEstimate.release_time_s", "expected a finite time or NaN (unknown)");
  }
  if (!std::isfinite(e.release_time_sd_s) || e.release_time_sd_s < 0) {
    throw InputError("PitchEstimate.release_time_sd_s", "expected a finite value >= 0");
  }
}

// The Statcast columns as a function of the parameters, t0 fixed.
Values ColumnsOf(const Params& q, double t0) {
  PitchFx9 f;
  f.t0_s = t0;
  f.p0_m = q.segment<3>(0);
  f.v0_m_s = q.segment<3>(3);
  f.a_m_s2 = q.segment<3>(6);
  Values c = Values::Constant(kNaN);
  if (std::isfinite(q(9))) {
    const Eigen::Vector3d p = f.PositionAt(t0 + q(9));
    c(0) = MpsToMph(f.VelocityAt(t0 + q(9)).norm());
    c(1) = Feet(p.x());
    c(2) = Feet(p.z());
    c(3) = kRubberFrontFt - Feet(p.y());
  }
  const Eigen::Vector2d plate = f.PlateCrossing();
  c(4) = Feet(plate.x());
  c(5) = Feet(plate.y());
  const Eigen::Vector2d pfx = f.PfxInches() / kInchesPerFoot;
  c(6) = pfx.x();
  c(7) = pfx.y();
  if (const std::optional<PitchFx9> at_y0 = f.ReferencedAtY(kPitchFxY0)) {
    for (int k = 0; k < 3; ++k) c(8 + k) = Feet(at_y0->v0_m_s(k));
  }
  for (int k = 0; k < 3; ++k) c(11 + k) = Feet(f.a_m_s2(k));
  return c;
}

// d columns / d q(i) by central differences; zero when q(i) is unknown (NaN).
Values Derivative(const Params& q, double t0, int i) {
  if (!std::isfinite(q(i))) return Values::Zero();
  const double h = 1e-6 * std::max(std::abs(q(i)), 1.0);
  Params plus = q, minus = q;
  plus(i) += h;
  minus(i) -= h;
  return (ColumnsOf(plus, t0) - ColumnsOf(minus, t0)) / (plus(i) - minus(i));
}

// Standard deviation of each column: sqrt(J C J^T) on the diagonal; NaN
// where the column (or its variance) is not defined.
Values PropagatedSd(const Params& q, double t0, const Eigen::Matrix<double, kParams, kParams>& cov,
                    const Values& values) {
  Eigen::Matrix<double, kComputedColumns, kParams> jac;
  for (int i = 0; i < kParams; ++i) jac.col(i) = Derivative(q, t0, i);
  Values sd;
  for (int k = 0; k < kComputedColumns; ++k) {
    const double var = jac.row(k) * cov * jac.row(k).transpose();
    sd(k) = std::isfinite(values(k)) && var >= 0 ? std::sqrt(var) : kNaN;
  }
  return sd;
}

nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

// Shortest round-trip form, always with a '.' or an exponent so that pandas
// types the column float; empty when not finite.
std::string CsvNumber(double value) {
  if (!std::isfinite(value)) return "";
  std::string s = fmt::format("{}", value);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// RFC 4180: quoted (quotes doubled) when it holds a comma, quote or line break.
std::string CsvText(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

std::string CsvHeader() {
  std::string line = "play_id,block_set";
  for (const Column& c : kColumns) line += fmt::format(",{}", c.name);
  for (const Column& c : kColumns) line += fmt::format(",{}_sd", c.name);
  return line + "\n";
}

std::string CsvLine(const PitchesCsvRow& row) {
  std::string line = CsvText(row.play_id) + "," + CsvText(row.block_set);
  for (const Column& c : kColumns) line += "," + CsvNumber(row.pitch.*c.value);
  for (const Column& c : kColumns) line += "," + CsvNumber(row.pitch.*c.sd);
  return line + "\n";
}

}  // namespace

StatcastPitch StatcastFromEstimate(const PitchEstimate& e) {
  CheckEstimate(e);
  const double t0 = e.pitchfx.t0_s;
  Params q;
  q << e.pitchfx.p0_m, e.pitchfx.v0_m_s, e.pitchfx.a_m_s2, e.release_time_s - t0;
  Eigen::Matrix<double, kParams, kParams> cov = Eigen::Matrix<double, kParams, kParams>::Zero();
  cov.topLeftCorner<9, 9>() = e.covariance;
  cov(9, 9) = e.release_time_sd_s * e.release_time_sd_s;
  const Values values = ColumnsOf(q, t0);
  const Values sd =
      e.covariance.isZero(0) ? Values::Constant(kNaN) : PropagatedSd(q, t0, cov, values);
  StatcastPitch p;
  for (int k = 0; k < kComputedColumns; ++k) {
    p.*kColumns[k].value = values(k);
    p.*kColumns[k].sd = sd(k);
  }
  p.spin_rate_transverse = e.spin_rate_transverse_rpm;
  p.spin_rate_transverse_sd = e.spin_rate_transverse_sd_rpm;
  p.spin_axis = e.spin_axis_deg;
  p.spin_axis_sd = e.spin_axis_sd_deg;
  return p;
}

nlohmann::json StatcastPitchToJson(const StatcastPitch& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const Column& c : kColumns) {
    j[c.name] = NumberOrNull(p.*c.value);
    j[std::string(c.name) + "_sd"] = NumberOrNull(p.*c.sd);
  }
  return j;
}

StatcastPitch StatcastPitchFromJson(const JsonView& view) {
  StatcastPitch p;
  for (const Column& c : kColumns) {
    p.*c.value = view.DoubleOrNaN(c.name);
    p.*c.sd = view.DoubleOrNaN(std::string(c.name) + "_sd");
  }
  return p;
}

void WritePitchesCsv(const std::string& path, const std::vector<PitchesCsvRow>& rows) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!folder.empty() && !std::filesystem::is_directory(folder, ec)) {
    throw InputError(path, "folder " + folder.string() +
                               " does not exist; expected a path in an existing folder");
  }
  std::string text = CsvHeader();
  for (const PitchesCsvRow& row : rows) text += CsvLine(row);
  WriteTextFileAtomic(path, text);
}

double StatcastSpinAxisDeg(const Eigen::Vector3d& magnus_direction) {
  const double mx = magnus_direction.x(), mz = magnus_direction.z();
  if (!std::isfinite(mx) || !std::isfinite(mz) || (mx == 0 && mz == 0)) return kNaN;
  double deg = 180.0 + std::atan2(-mx, mz) * kDegreesPerRadian;
  // atan2 is in [-pi, pi]: only the ends (and their rounding) leave [0, 360).
  if (deg >= 360.0) deg -= 360.0;
  if (deg < 0.0) deg = 0.0;
  return deg;
}

}  // namespace lego
