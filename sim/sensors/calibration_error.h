#pragma once

#include <cstdint>

#include "tracker/core/camera.h"

namespace lego {

// A calibration error of one camera block: what `render` writes to
// cameras.json (the tracker's view) is the true camera perturbed by
// independent zero-mean Gaussian errors with these standard deviations;
// truth keeps the exact camera. All 0 = a perfect calibration.
struct CalibrationError {
  // Focal length, pixels: fx gets fx + σ·n and fy keeps the aspect ratio fy/fx.
  double focal_px = 0;
  // Principal point, pixels, cx and cy independently.
  double principal_point_px = 0;
  // Orientation, degrees: a rotation of the camera about its centre by a
  // rotation vector whose camera-frame components each have this std.
  double rotation_deg = 0;
  // Position of the camera centre, metres, per world axis.
  double translation_m = 0;
  // Clock offset, frames of this block: the reported clock_offset_s is off by
  // a uniform draw in [-clock_offset_frames, +clock_offset_frames] / fps (an
  // unsynchronised recorder started at an unknown moment).
  double clock_offset_frames = 0;
  // False: cameras.json says the block's clock offset is not known
  // ("clock_offset_known": false), so the tracker estimates it.
  bool clock_offset_known = true;

  // Throws lego::InputError naming the field unless every value is finite and >= 0.
  void Check() const;
  bool IsZero() const {
    return focal_px == 0 && principal_point_px == 0 && rotation_deg == 0 && translation_m == 0 &&
           clock_offset_frames == 0 && clock_offset_known;
  }
};

// The camera as a calibration with `error` would report it; deterministic
// from (seed, camera.name). Returns the camera unchanged when error.IsZero().
Camera PerturbCalibration(const Camera& camera, const CalibrationError& error, uint64_t seed);

}  // namespace lego
