#include "eval/scoring/pitch_scoring.h"

#include <fmt/format.h>

#include <cmath>

#include "tracker/core/units.h"
#include "tracker/fit3d/statcast_pitch.h"

namespace lego {
namespace {

constexpr double kRadPerSToRpm = 60.0 / (2 * kPi);
// Rubber front edge to the rear point of the plate: 60 ft 6 in.
constexpr double kRubberYFt = 60.5;

nlohmann::json OrNull(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

double LiftCoefficient(double s) { return 1.120 * s / (0.583 + 2.333 * s); }

// The S with LiftCoefficient(S) = c (its inverse; c < 1.120 / 2.333).
double SpinFactorOfLift(double c) { return 0.583 * c / (1.120 - 2.333 * c); }

std::optional<double> Finite(double v) {
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

const BlockTruth* FindBlock(const Truth& truth, const std::string& name) {
  for (const BlockTruth& b : truth.blocks) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

double WrapDegrees(double d) { return d - 360.0 * std::floor((d + 180.0) / 360.0); }

void ScoreClocks(const Truth& truth, const MultiBlockTrack& multi, PitchScores* s) {
  const BlockClock* reference = nullptr;
  for (const BlockClock& c : multi.clocks) {
    if (c.block == multi.clock_reference) reference = &c;
  }
  const BlockTruth* reference_truth = reference ? FindBlock(truth, reference->block) : nullptr;
  if (!reference_truth) return;
  for (const BlockClock& c : multi.clocks) {
    if (!c.estimated) continue;
    const BlockTruth* t = FindBlock(truth, c.block);
    if (!t || !(t->fps > 0)) continue;
    const double estimated = c.offset_s - reference->offset_s;
    const double true_difference = t->clock_offset_s - reference_truth->clock_offset_s;
    s->clocks.push_back({c.block, (estimated - true_difference) * t->fps});
  }
}

void ScoreSpin(const Truth& truth, const MultiBlockTrack& multi, PitchScores* s) {
  if (!(truth.spin_rad_s.norm() > 0) || !(truth.release_velocity_m_s.norm() > 0)) return;
  const Eigen::Vector3d& v = truth.release_velocity_m_s;
  const double transverse = TransverseSpinRpm(truth.spin_rad_s, v);
  s->spin_rate_transverse_truth_rpm = transverse;
  // The lift law's S at the mean of the speeds at 50 ft and at the plate.
  const double speed = 0.5 * (truth.pitchfx.StartSpeed() + truth.pitchfx.EndSpeed());
  const double equivalent =
      LiftEquivalentTransverseSpinRpm(truth.spin_rad_s, v, speed, truth.ball_radius_m);
  s->spin_rate_equivalent_truth_rpm = equivalent;
  if (transverse > 0) s->spin_axis_truth_deg = StatcastSpinAxisDeg(truth.spin_rad_s.cross(v));
  if (!multi.physical || !multi.physical->ok) return;
  const double rpm = multi.physical->spin_rate_transverse_rpm;
  if (std::isfinite(rpm) && transverse > 0) {
    s->spin_rate_error_pct = 100 * (rpm - transverse) / transverse;
    s->spin_rate_equivalent_error_pct = 100 * (rpm - equivalent) / equivalent;
  }
  const double axis = multi.physical->spin_axis_deg;
  if (std::isfinite(axis) && s->spin_axis_truth_deg) {
    s->spin_axis_error_deg = WrapDegrees(axis - *s->spin_axis_truth_deg);
  }
}

}  // namespace

double TransverseSpinRpm(const Eigen::Vector3d& spin_rad_s, const Eigen::Vector3d& velocity) {
  const Eigen::Vector3d v_hat = velocity.normalized();
  return (spin_rad_s - spin_rad_s.dot(v_hat) * v_hat).norm() * kRadPerSToRpm;
}

double LiftEquivalentTransverseSpinRpm(const Eigen::Vector3d& spin_rad_s,
                                       const Eigen::Vector3d& velocity, double speed_m_s,
                                       double ball_radius_m) {
  const double total = spin_rad_s.norm();
  if (!(total > 0) || !(speed_m_s > 0)) return 0;
  const double share = TransverseSpinRpm(spin_rad_s, velocity) / (total * kRadPerSToRpm);
  const double lift = LiftCoefficient(ball_radius_m * total / speed_m_s) * share;
  return SpinFactorOfLift(lift) * speed_m_s / ball_radius_m * kRadPerSToRpm;
}

PitchScores ScorePitch(const Truth& truth, const MultiBlockTrack& multi) {
  PitchScores s;
  ScoreClocks(truth, multi, &s);
  if (!multi.statcast) {
    ScoreSpin(truth, multi, &s);
    return s;
  }
  const std::optional<double> plate_x = Finite(multi.statcast->plate_x);
  const std::optional<double> plate_z = Finite(multi.statcast->plate_z);
  if (plate_x && plate_z && truth.plate_crossing_m.allFinite()) {
    s.plate_x_error_in = (*plate_x * kMetersPerFoot - truth.plate_crossing_m.x()) / kMetersPerInch;
    s.plate_z_error_in = (*plate_z * kMetersPerFoot - truth.plate_crossing_m.y()) / kMetersPerInch;
    s.plate_error_in = std::hypot(*s.plate_x_error_in, *s.plate_z_error_in);
  }
  if (const auto extension = Finite(multi.statcast->release_extension)) {
    const double truth_ft = kRubberYFt - truth.release_m.y() / kMetersPerFoot;
    s.release_extension_error_ft = *extension - truth_ft;
  }
  ScoreSpin(truth, multi, &s);
  return s;
}

std::string FormatPitchScores(const PitchScores& s) {
  auto num = [](const std::optional<double>& v, const char* spec) {
    return v ? fmt::format(fmt::runtime(spec), *v) : std::string("-");
  };
  std::string out;
  for (const ClockScore& c : s.clocks) {
    out += fmt::format("multi-block clock of {}: estimated, error {:+.3f} frames\n", c.block,
                       c.error_frames);
  }
  out += fmt::format(
      "multi-block pitch: plate error {} in (x {}, z {}), extension error {} ft; transverse spin "
      "{} rpm true, error {} %; spin axis {} deg true, error {} deg\n",
      num(s.plate_error_in, "{:.2f}"), num(s.plate_x_error_in, "{:+.2f}"),
      num(s.plate_z_error_in, "{:+.2f}"), num(s.release_extension_error_ft, "{:+.2f}"),
      num(s.spin_rate_transverse_truth_rpm, "{:.0f}"), num(s.spin_rate_error_pct, "{:+.1f}"),
      num(s.spin_axis_truth_deg, "{:.1f}"), num(s.spin_axis_error_deg, "{:+.1f}"));
  return out;
}

nlohmann::json PitchScores::ToJson() const {
  nlohmann::json clock_errors = nlohmann::json::object();
  for (const ClockScore& c : clocks) clock_errors[c.block] = c.error_frames;
  return {{"clock_offset_error_frames", clock_errors},
          {"plate_x_error_in", OrNull(plate_x_error_in)},
          {"plate_z_error_in", OrNull(plate_z_error_in)},
          {"plate_error_in", OrNull(plate_error_in)},
          {"release_extension_error_ft", OrNull(release_extension_error_ft)},
          {"spin_rate_transverse_truth_rpm", OrNull(spin_rate_transverse_truth_rpm)},
          {"spin_rate_equivalent_truth_rpm", OrNull(spin_rate_equivalent_truth_rpm)},
          {"spin_rate_error_pct", OrNull(spin_rate_error_pct)},
          {"spin_rate_equivalent_error_pct", OrNull(spin_rate_equivalent_error_pct)},
          {"spin_axis_truth_deg", OrNull(spin_axis_truth_deg)},
          {"spin_axis_error_deg", OrNull(spin_axis_error_deg)}};
}

}  // namespace lego
