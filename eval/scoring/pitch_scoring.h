#pragma once
// Scores of the multi-block pitch beyond its speed: the estimated clocks,
// the plate location, the release extension and the spin, each against the
// rendered truth.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/truth/truth.h"
#include "tracker/pipeline/track_result.h"

namespace lego {

struct ClockScore {
  std::string block;
  // The block's estimated clock against the reference block's, minus the
  // true difference, in the block's frames.
  double error_frames = 0;
};

// Errors are estimate minus truth; absent when either side is unknown.
struct PitchScores {
  std::vector<ClockScore> clocks;  // estimated blocks only
  std::optional<double> plate_x_error_in, plate_z_error_in, plate_error_in;
  std::optional<double> release_extension_error_ft;
  // The true transverse spin at the release (rpm) and the transverse spin of
  // a gyro-free ball with the same Magnus lift in the flight model (rpm; the
  // model's lift grows with the total spin, so a ball with gyro spin lifts
  // like a gyro-free one of lower transverse spin), and the fit's errors
  // against both, in percent; the spin axis error in degrees (wrapped into
  // [-180, 180)).
  std::optional<double> spin_rate_transverse_truth_rpm, spin_rate_equivalent_truth_rpm;
  std::optional<double> spin_rate_error_pct, spin_rate_equivalent_error_pct;
  std::optional<double> spin_axis_truth_deg, spin_axis_error_deg;
  nlohmann::json ToJson() const;
};

// The truth's transverse spin (rpm) and its lift-equivalent gyro-free spin
// (rpm) at speed `speed_m_s` in the Nathan lift law CL = 1.120 S/(0.583 +
// 2.333 S): CL(S_eq) = CL(S_total) · ω_T / ω_total.
double TransverseSpinRpm(const Eigen::Vector3d& spin_rad_s, const Eigen::Vector3d& velocity);
double LiftEquivalentTransverseSpinRpm(const Eigen::Vector3d& spin_rad_s,
                                       const Eigen::Vector3d& velocity, double speed_m_s,
                                       double ball_radius_m);

PitchScores ScorePitch(const Truth& truth, const MultiBlockTrack& multi);

// Terminal lines: each estimated clock's error, the plate location and
// extension errors, the spin against the truth's ("-" where unknown).
std::string FormatPitchScores(const PitchScores& s);

}  // namespace lego
