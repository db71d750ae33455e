#pragma once

// Joint trajectories (the paper's "Interpolation and filtering"): the target
// player's 12 body joints per frame, gaps filled by linear interpolation and
// the result smoothed by a zero-phase Butterworth low-pass (forward-backward
// filtering, as scipy.signal.filtfilt / sosfiltfilt).

#include <Eigen/Core>
#include <array>
#include <complex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tracker/core/pose_types.h"
#include "tracker/players/player_localization.h"

namespace lego {

// The low-pass applied to every joint coordinate.
struct JointFilterOptions {
  // Butterworth order per pass, in [0, 10]; 0 turns filtering off
  // (interpolation only). The paper's authors' code uses 5. Higher gives a
  // sharper transition (less noise just above the cutoff kept, less motion
  // just below it lost) but more ringing next to abrupt changes (e.g. the ends
  // of a long interpolated gap); 2 is the gentler classic.
  int order = 5;
  // -3 dB frequency of one pass (the forward-backward result is -6 dB there:
  // the gain is squared), in Hz, > 0 and below the Nyquist frequency fps / 2.
  // Human motion, even a pitcher's arm, has little energy above ~10-15 Hz,
  // while a pose estimator's frame-to-frame jitter is roughly white up to
  // fps / 2: a lower cutoff removes more jitter but rounds off and spreads
  // fast events (the step response of 10 Hz forward-backward rises from 10 %
  // to 90 % in ~50 ms: 6 frames at 120 fps, 1.5 at 30 fps; it overshoots by
  // 7.5 % with order 5, 3.6 % with order 2), a higher one keeps event timing
  // sharp but keeps more jitter. 10 Hz works from 30 fps
  // (Nyquist 15 Hz) to 240 fps; below ~21 fps it must be lowered.
  double cutoff_hz = 10;

  // Throws lego::InputError naming the field and the broken constraint.
  void Check() const;
  // The same, and also cutoff_hz < fps / 2 (and fps > 0 finite).
  void Check(double fps) const;
};

// One second-order section of a digital filter:
// H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2), a[0] == 1.
// A first-order section has b2 = a2 = 0.
struct SecondOrderSection {
  std::array<double, 3> b{{1, 0, 0}};
  std::array<double, 3> a{{1, 0, 0}};
};

// A digital Butterworth low-pass of `order` (>= 1) with its -3 dB point at
// cutoff_hz (0 < cutoff_hz < fps / 2): the analog prototype's poles, scaled
// to the prewarped cutoff 2 fps tan(pi cutoff / fps), mapped by the bilinear
// transform, its zeros at z = -1; as ceil(order / 2) sections (the same
// filter as scipy.signal.butter(order, cutoff_hz, fs=fps, output="sos")),
// each with unit gain at DC. Throws InputError on bad arguments.
std::vector<SecondOrderSection> DesignButterworthLowPass(int order, double cutoff_hz, double fps);

// The cascade's frequency response H(e^{i 2 pi f / fps}).
std::complex<double> FrequencyResponse(const std::vector<SecondOrderSection>& sections, double f_hz,
                                       double fps);

// One causal pass from a zero state (scipy.signal.sosfilt).
std::vector<double> FilterOnce(const std::vector<SecondOrderSection>& sections,
                               const std::vector<double>& x);

// Zero-phase forward-backward filtering like scipy.signal.sosfiltfilt with its
// defaults: odd extension ("point reflection" 2 x[0] - x[k]) by
// padlen = 3 * (order + 1) samples at both ends (= filtfilt's 3 * max(len(a),
// len(b))), each pass started in the steady state of its first sample, the
// padding cut off again. The gain is |H(f)|^2, the phase 0. A constant and a
// straight line (in the interior, away from the start-up transient) pass
// unchanged. Shorter signals use padlen = size - 1 (scipy would refuse them);
// one sample is returned as is.
std::vector<double> FilterForwardBackward(const std::vector<SecondOrderSection>& sections,
                                          const std::vector<double>& x);

// Fills invalid samples that lie between two valid ones by linear
// interpolation (in the sample index) and marks them valid. Samples before the
// first or after the last valid one stay invalid (no extrapolation). Returns
// the number of samples filled. `values` and `valid` have the same size.
int InterpolateGaps(std::vector<double>& values, std::vector<bool>& valid);

// The 12 body joints (kBodyJoints order) of one player per frame.
struct JointTrajectory {
  double fps = 0;
  int first_frame = 0;
  // Index i is frame first_frame + i.
  std::vector<std::array<Eigen::Vector2d, 12>> px;
  // Inside the joint's interpolated span (from the first frame it was found
  // to the last); px of an invalid entry is meaningless (0, 0).
  std::vector<std::array<bool, 12>> valid;

  int NumFrames() const { return static_cast<int>(px.size()); }
};

// From a localized track: per body joint, the samples of the frames where the
// target was found and that joint was found, linearly interpolated over gaps
// (missing frames and missing joints alike), then each joint's span filtered
// forward-backward (x and y separately). The trajectory covers the frames
// from the first to the last with any valid joint (empty when none);
// first_frame is the first of them. fps is the video's frame rate; `options`
// must pass Check(fps) (InputError otherwise). Microseconds per frame.
JointTrajectory BuildJointTrajectory(const LocalizedTrack& track, double fps,
                                     const JointFilterOptions& options = {});

// {"format": "legotracker.joint_trajectory/1", "fps", "first_frame",
//  "joints": [12 names], "frames": [{"frame": n, "joints_px": {"right_shoulder":
//  [x, y] or null (invalid), ...}}, ...]}.
nlohmann::json JointTrajectoryToJson(const JointTrajectory& trajectory);

// CSV, one row per frame: "frame,right_shoulder_x,right_shoulder_y,...,
// left_ankle_y" (kCocoJointNames of kBodyJoints), pixels with three decimals,
// empty cells for invalid joints. Written atomically.
void WriteJointTrajectoryCsv(const std::string& path, const JointTrajectory& trajectory);

}  // namespace lego
