#pragma once

// The release frame from the pitcher's throwing arm (the paper's overview:
// "the time point of pitch release can in principle be determined analyzing
// when the pitcher's arm is moving the fastest"): the frame of the fastest
// wrist, and the throwing arm as the wrist that moves fastest. The paper also
// warns that the blurred arm is often not found at release, so the answer is
// given only when the wrist was found around its speed peak; otherwise the
// ball track (GBCV) must give the release.

#include <array>
#include <optional>

#include "tracker/players/body_joint_series.h"

namespace lego {

// Parameters of the arm-based release estimate. The paper gives no numbers;
// these are this project's, with frame counts at 30 fps.
struct ReleaseFromArmOptions {
  // Half-width (>= 1 frame at reference_fps) of the window around a wrist's
  // speed peak in which its samples must be found. The peak of a 90 mph arm
  // lasts a few frames at 30 fps; a wider window also checks the approach
  // and follow-through, a narrower one accepts a peak framed by gaps.
  int reliability_half_window = 3;
  // Fraction (in (0, 1]) of the 2 * half_window + 1 samples around the peak
  // that must be found (samples outside the series count as missing). With
  // the default 0.8 and 7 samples, at most one may be missing: a gap of two
  // may hide the true, faster peak.
  double min_found_fraction = 0.8;
  // A peak counts only when the wrist moves at least this many forearm
  // lengths (the arm's median elbow-wrist distance in the series) per second
  // (>= 0; 0 disables). Makes "fastest" mean a throw, not pose jitter of a
  // still arm, whatever the resolution and frame rate: a pitcher's hand
  // reaches ~20 m/s, ~70 forearms/s; jitter and the glove arm's windup motion
  // stay well under 10. Higher rejects slow, soft-tossed or foreshortened
  // throws (an arm moving toward the camera).
  double min_peak_speed_forearms_per_s = 10;
  // Frame rate (> 0) at which reliability_half_window is given.
  double reference_fps = kPaperFps;

  // Throws lego::InputError naming the field and the broken constraint.
  void Check() const;
};

// Which arm of the person (COCO's right/left: the person's own sides).
enum class BodySide { kRight, kLeft };

// One wrist's fastest moment.
struct WristSpeedPeak {
  // Frame of the largest central-difference speed |p(t+1) - p(t-1)| / 2,
  // defined where both neighbours are found (p(t) itself may be missing).
  int frame = 0;
  // The peak refined by a parabola through the speeds at frame - 1, frame,
  // frame + 1 (when all three are defined; else = frame), within +-0.5.
  double refined_frame = 0;
  // Peak speed in pixels per second.
  double speed_px_per_s = 0;
  // Fraction of found samples in the window around the peak.
  double found_fraction = 0;
  // The arm's median elbow-wrist distance in pixels; 0 when never measured.
  double forearm_px = 0;
  // found_fraction >= min_found_fraction, the speed is at least
  // min_peak_speed_forearms_per_s forearms per second (a forearm must have been
  // measured unless that check is off), and the peak is a local maximum:
  // neither neighbour's speed (looked up even beyond the search range) is
  // higher, so a range cutting the arm's acceleration gives no release.
  bool reliable = false;
};

// The estimate and its diagnostics.
struct ReleaseFromArm {
  // Per wrist: [0] right, [1] left; nullopt when the wrist has no speed in
  // the search range.
  std::array<std::optional<WristSpeedPeak>, 2> wrists;
  // The throwing arm and the release, set together, only when the faster
  // wrist's peak is reliable.
  std::optional<BodySide> throwing_arm;
  std::optional<int> release_frame;
  std::optional<double> release_frame_refined;
};

// Finds each wrist's speed peak among frames [search_first, search_last]
// (default: the whole series), e.g. from the first movement to a second after
// it. The faster wrist throws; its peak is the release when reliable. Cost:
// O(frames). Throws lego::InputError on bad options or a bad series.
ReleaseFromArm EstimateReleaseFromArm(const BodyJointSeries& pitcher,
                                      const ReleaseFromArmOptions& options,
                                      std::optional<int> search_first = std::nullopt,
                                      std::optional<int> search_last = std::nullopt);

}  // namespace lego
