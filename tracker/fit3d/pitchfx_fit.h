#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tracker/core/camera.h"
#include "tracker/core/pitchfx_model.h"
#include "tracker/fit3d/block_observation.h"

namespace lego {

// Loss applied to each observation's pixel residual norm.
enum class PitchFxLoss {
  kSquared,  // plain least squares
  kHuber,    // quadratic up to huber_px, linear beyond
  kCauchy,   // log(1 + (r / huber_px)^2): stronger down-weighting of gross outliers
};

struct PitchFxFitOptions {
  // Scale of the robust loss, pixels: residuals below it count as in plain
  // least squares.
  double huber_px = 2.0;
  PitchFxLoss loss = PitchFxLoss::kHuber;
  int max_iterations = 100;
  // Reference distance of the reported PitchFx9 (PITCHf/x: 50 ft).
  double y0_m = kPitchFxY0;
  // Release distance used for release_speed_mps when no release time is given
  // (54 ft: about 6.5 ft of extension in front of the rubber).
  double release_y_m = 54.0 * kMetersPerFoot;
  // Initial guess: a block's pixel is interpolated at another block's
  // observation time only between two of its observations at most this far
  // apart in time (no extrapolation).
  double max_pair_gap_s = 0.05;
  // Initial guess: pairs of rays closer to parallel than this are not triangulated.
  double min_triangulation_angle_deg = 1.5;
  // Blocks whose clock offset is not known (Camera::clock_offset_known
  // false): the coarse search tries every whole frame of the block in
  // [-clock_search_frames, +clock_search_frames] around the given offset, one
  // two-block fit each, before the joint fit refines it. Wider finds larger
  // errors at 2 fits per frame more. The true offset must lie within
  // +-(clock_search_frames - 0.5) frames: a best frame on the edge of the
  // search refuses the fit (ok false, the reason says to widen it).
  int clock_search_frames = 4;
  // `track` fits when at least this many calibrated blocks have a ball
  // track. 1 lets one block fit alone (its depth then comes from the model
  // and the plane start only: far less accurate, for studies).
  int min_blocks = 2;
  // Compute the covariance of the fitted trajectory (PitchFxFitResult::
  // covariance; about as costly as the fit itself).
  bool compute_covariance = true;

  // Plausibility of a converged fit; outside these it is refused (ok false,
  // with the reason) rather than reported. The release speed in [min, max]
  // mph (the slowest eephus and fastest pitch ever thrown lie inside); the
  // share of a block's observations that are outliers (residual over
  // 3 huber_px) at most max_outlier_share (a fit through a wrong track fits
  // few of them; the robust loss alone tolerates many); the ball at the
  // release within max_release_side_m of the plate's centre line and at a
  // height in [min, max]_release_height_m (every arm slot, sidearm to over
  // the top). Tighter limits refuse more bad fits and risk refusing good
  // ones from noisy rigs.
  double min_release_speed_mph = 35;
  double max_release_speed_mph = 110;
  double max_outlier_share = 0.5;
  double max_release_side_m = 3.0;
  double min_release_height_m = 0.3;
  double max_release_height_m = 3.2;

  // Throws InputError naming the field: huber_px > 0, max_iterations >= 1,
  // max_pair_gap_s > 0, min_triangulation_angle_deg in [0, 90), y0_m and
  // release_y_m finite, 0 < min_release_speed_mph < max_release_speed_mph,
  // max_outlier_share in (0, 1], max_release_side_m > 0, min < max release
  // height.
  void Check() const;
};

// What the fit found for one block's clock.
struct ClockOffsetEstimate {
  // True when the offset was estimated (the block's clock_offset_known was
  // false and it is not the reference); otherwise the block's clock was used
  // as given and correction_s is 0.
  bool estimated = false;
  // Seconds to add to the block's clock_offset_s (and so to every
  // observation time of the block) to put it on the reference block's clock.
  double correction_s = 0;
  // Standard deviation of correction_s from the joint fit's covariance
  // (scaled by the residuals' variance); NaN when not estimated.
  double sd_s = std::numeric_limits<double>::quiet_NaN();
  // The whole-frame offset the coarse search chose.
  int coarse_frames = 0;
};

// Where the initial guess of the fit came from.
enum class PitchFxInitialSource {
  kGiven,          // passed in by the caller
  kTriangulation,  // rays of two blocks at (interpolated) equal times, then FitPitchFxToPositions
  kPlane,          // rays intersected with the vertical plane x = 0 (one usable block)
};

struct PitchFxInitialGuess {
  PitchFx9 pitchfx;
  PitchFxInitialSource source = PitchFxInitialSource::kTriangulation;
  int points = 0;  // 3D points the guess was fitted to (after outlier trimming)
};

struct PitchFxFitResult {
  // True when the fit converged to a usable trajectory; otherwise `reason`.
  bool ok = false;
  std::string reason;
  // The fitted trajectory, referenced at options.y0_m (p0.y() = y0_m).
  PitchFx9 pitchfx;
  // The starting point of the optimization.
  PitchFxInitialGuess initial;
  // Per block (indexed like `cameras`): RMS pixel reprojection error of all
  // its observations at the fit (outliers included), NaN for blocks without
  // observations; and the number of observations used.
  std::vector<double> rms_px;
  std::vector<int> observations_per_block;
  // Observations whose residual exceeds 3 * huber_px at the fit.
  int outliers = 0;
  // |v| of the fit at release_time_s; release_time_s is the given release
  // time, else the time the fit reaches options.release_y_m, else (the fit
  // never gets there) the first observation's time, as release_method says:
  // "given", "release_y" or "first_observation".
  double release_time_s = 0;
  double release_speed_mps = 0;
  std::string release_method;
  int iterations = 0;
  double final_cost = 0;  // Ceres cost (1/2 sum of loss), px^2
  // Covariance of (p0, v0, a) of `pitchfx` (SI) with its t0 held fixed,
  // scaled by the residuals' variance; zero when not computed or the problem
  // is rank-deficient.
  Eigen::Matrix<double, 9, 9> covariance = Eigen::Matrix<double, 9, 9>::Zero();
  // Per block (indexed like `cameras`); the block whose clock the others are
  // put on (-1 without observations).
  std::vector<ClockOffsetEstimate> clock_offsets;
  int clock_reference = -1;
};

// Initial trajectory for FitPitchFx: triangulates each observation of one block
// with the pixel of each other block linearly interpolated at its time (rays
// under min_triangulation_angle_deg, behind a camera, or with no bracketing
// observations within max_pair_gap_s are skipped), trims points far from a
// first fit and fits FitPitchFxToPositions; with fewer than 3 such points,
// uses the rays' intersections with the plane x = 0 instead. nullopt when
// neither gives 3 points at distinct times. Throws InputError for an
// observation whose block is out of range or which is not finite.
std::optional<PitchFxInitialGuess> InitialPitchFxGuess(
    const std::vector<BlockObservation>& observations, const std::vector<Camera>& cameras,
    const PitchFxFitOptions& options = {});

// Multi-block nine-parameter fit: minimizes the (robust) pixel reprojection
// error of PitchFx9 positions at each observation's time through its block's
// camera (Ceres, automatic derivatives). Internally the position is a
// quadratic polynomial in (t - t_ref), t_ref the mean observation time, with
// all nine coefficients free; the result is re-expressed at options.y0_m.
// Exact data of a constant-acceleration trajectory are reproduced to solver
// precision. Observations behind their camera at the initial guess are not
// used. Throws InputError when options are invalid, a block index is out of
// range or an input is not finite.
// Blocks whose camera says clock_offset_known = false (other than the
// reference, ClockReference below) get their clock estimated: a coarse search
// over whole frames against the reference block alone, then a joint fit of
// the trajectory and every such block's clock correction (Ceres), then the
// fit above on the corrected times. Observation times must include the
// rolling-shutter row delay (Camera::PixelMidTime), so the correction is one
// number per block. The reference is the first observed block with a known
// offset, else the first observed block.
PitchFxFitResult FitPitchFx(const std::vector<BlockObservation>& observations,
                            const std::vector<Camera>& cameras,
                            const PitchFxFitOptions& options = {},
                            std::optional<double> release_time_s = std::nullopt,
                            const std::optional<PitchFx9>& initial_guess = std::nullopt);

// "given", "triangulation", "plane".
const char* PitchFxInitialSourceName(PitchFxInitialSource source);

}  // namespace lego
