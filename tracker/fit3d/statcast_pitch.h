#pragma once

// A pitch in Statcast's (Baseball Savant's) terms: the columns of its CSV
// downloads, computed from the tracker's nine-parameter fit, each with a
// standard deviation propagated from the fit's covariance. Statcast's units
// and frame: feet, ft/s, ft/s^2, mph, rpm, degrees; catcher's view, x to the
// catcher's right (first-base side), y toward the pitcher, z up, origin at the
// rear point of home plate on the ground (the world frame, in feet).

#include <Eigen/Core>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tracker/core/json_reader.h"
#include "tracker/core/pitchfx_model.h"

namespace lego {

// What the multi-block fit knows about one pitch.
struct PitchEstimate {
  // Nine-parameter fit, normally referenced at y0 = 50 ft (p0.y = 50 ft);
  // another reference is re-expressed at 50 ft where a column needs it.
  PitchFx9 pitchfx;
  // Covariance of (p0 x, y, z, v0 x, y, z, a x, y, z) of `pitchfx` with
  // pitchfx.t0_s held fixed (SI units). All zero = unknown: every _sd derived
  // from it (all but the spin columns') is then NaN.
  Eigen::Matrix<double, 9, 9> covariance = Eigen::Matrix<double, 9, 9>::Zero();
  // Scene time of the release; NaN: not known (the release columns are NaN).
  double release_time_s = std::numeric_limits<double>::quiet_NaN();
  // Standard deviation of release_time_s, independent of the fit; adds
  // (d column / dt * release_time_sd_s)^2 to the release columns' variance.
  double release_time_sd_s = 0;
  // From the physical (Nathan) fit when there is one; NaN otherwise.
  double spin_rate_transverse_rpm = std::numeric_limits<double>::quiet_NaN();
  double spin_rate_transverse_sd_rpm = std::numeric_limits<double>::quiet_NaN();
  double spin_axis_deg = std::numeric_limits<double>::quiet_NaN();
  double spin_axis_sd_deg = std::numeric_limits<double>::quiet_NaN();
};

// One pitch's Statcast columns, named as in Statcast's CSV (spin_rate_transverse
// is not one of them: Statcast's release_spin_rate is the total spin, a
// trajectory fit sees only the transverse part). NaN = not known. Each value
// has its standard deviation `<column>_sd` (NaN when not known).
struct StatcastPitch {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // At the release time: |v| (mph), position (ft), and 60.5 ft - y (ft in
  // front of the rubber, whose front edge is 60 ft 6 in from the rear point of
  // the plate). NaN when the release time is not known.
  double release_speed = kNaN, release_speed_sd = kNaN;
  double release_pos_x = kNaN, release_pos_x_sd = kNaN;
  double release_pos_z = kNaN, release_pos_z_sd = kNaN;
  double release_extension = kNaN, release_extension_sd = kNaN;
  // (x, z) where the ball crosses the front of the plate, y = 17/12 ft (ft).
  double plate_x = kNaN, plate_x_sd = kNaN;
  double plate_z = kNaN, plate_z_sd = kNaN;
  // PITCHf/x movement from y = 40 ft to the plate vs a spinless pitch, in
  // FEET (PitchFx9::PfxInches() / 12).
  double pfx_x = kNaN, pfx_x_sd = kNaN;
  double pfx_z = kNaN, pfx_z_sd = kNaN;
  // Velocity (ft/s) and acceleration (ft/s^2) of the fit at y = 50 ft.
  double vx0 = kNaN, vx0_sd = kNaN;
  double vy0 = kNaN, vy0_sd = kNaN;
  double vz0 = kNaN, vz0_sd = kNaN;
  double ax = kNaN, ax_sd = kNaN;
  double ay = kNaN, ay_sd = kNaN;
  double az = kNaN, az_sd = kNaN;
  // Copied from the estimate (rpm, degrees as StatcastSpinAxisDeg).
  double spin_rate_transverse = kNaN, spin_rate_transverse_sd = kNaN;
  double spin_axis = kNaN, spin_axis_sd = kNaN;
};

// The Statcast columns of `e`. Uncertainties are linear: J C J^T, J the
// central finite differences of each column with respect to the nine
// parameters (t0 fixed; step 1e-6 relative, at least 1e-6 SI units), plus the
// release time's term for the release columns. A column the trajectory cannot
// give (it never reaches y = 50 ft, 40 ft or the plate) is NaN, and so is its
// sd. Throws InputError naming the field when a parameter or covariance entry
// is not finite, a variance is negative, release_time_s is infinite or
// release_time_sd_s is negative or not finite.
StatcastPitch StatcastFromEstimate(const PitchEstimate& e);

// One key per column (the CSV column names, _sd ones included); NaN -> null.
nlohmann::json StatcastPitchToJson(const StatcastPitch& p);

// The inverse of StatcastPitchToJson: absent and null keys read as NaN;
// InputError (naming the file and key) for a value that is not a number.
StatcastPitch StatcastPitchFromJson(const JsonView& view);

// One row of pitches.csv.
struct PitchesCsvRow {
  std::string play_id;    // e.g. the play's name in its scene set; may be empty
  std::string block_set;  // the camera blocks the fit used, e.g. "home+first"; may be empty
  StatcastPitch pitch;
};

// Writes `rows` as CSV (RFC 4180, "\n" line ends): a header line, then one line
// per row. Columns: play_id, block_set (quoted when they hold a comma, a quote
// or a line break), the 16 Statcast columns in StatcastPitch's order, then
// their 16 _sd columns in the same order; rows in the given order. Numbers in
// the shortest form that reads back as the same double, always with a '.' or
// an exponent (so pandas types every number column float); NaN (any
// non-finite value) as an empty field, which pandas.read_csv reads as NaN (it
// reads an empty play_id or block_set as NaN too). Atomic (written to
// `path`.tmp<pid>, WriteTextFileAtomic, then renamed). Throws InputError
// naming `path` when its folder does not exist (it is not created) or the file
// cannot be written; no file is left behind then.
void WritePitchesCsv(const std::string& path, const std::vector<PitchesCsvRow>& rows);

// Statcast spin_axis in degrees, in [0, 360), of a spin whose Magnus
// acceleration points along `magnus_direction` (world frame; only x and z are
// used, any length): 180 = pure backspin (movement straight up), 0 = pure
// topspin (straight down), 270 = movement toward world -x (a right-hander's
// arm side), 90 = toward +x; a right-hander's four-seamer reads ~200-230 and a
// left-hander's ~130-160. spin_axis = (180 + atan2(-m_x, m_z) in degrees)
// mod 360: the movement read as a clock hand seen from behind the pitcher
// (his right, world -x, is the clock's right), 30 degrees an hour from
// 180 = 12:00, so 210 = 1:00. NaN when (m_x, m_z) is zero or not finite.
double StatcastSpinAxisDeg(const Eigen::Vector3d& magnus_direction);

}  // namespace lego
