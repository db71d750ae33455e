#include "sim/scene/render_options.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "tracker/core/input_error.h"

namespace lego {

void RenderOptions::Check() const {
  if (spatial_samples_per_axis < 1 || spatial_samples_per_axis > 8) {
    throw InputError("RenderOptions.spatial_samples_per_axis",
                     fmt::format("must be in [1, 8], got {}", spatial_samples_per_axis));
  }
  if (time_samples < 1 || time_samples > 64) {
    throw InputError("RenderOptions.time_samples",
                     fmt::format("must be in [1, 64], got {}", time_samples));
  }
  if (!(std::isfinite(motion_px_per_time_sample) && motion_px_per_time_sample >= 0)) {
    throw InputError(
        "RenderOptions.motion_px_per_time_sample",
        fmt::format("must be a finite number >= 0, got {:f}", motion_px_per_time_sample));
  }
  if (num_threads != -1 && num_threads < 1) {
    throw InputError("RenderOptions.num_threads",
                     fmt::format("must be -1 (all cores) or >= 1, got {}", num_threads));
  }
}

void JitterOptions::Check() const {
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(std_deg[i]) && std_deg[i] >= 0)) {
      throw InputError("jitter.std_deg", "expected finite angles >= 0 degrees");
    }
  }
  if (!(std::isfinite(correlation_time_s) && correlation_time_s > 0)) {
    throw InputError(
        "jitter.correlation_time_s",
        fmt::format("expected a correlation time > 0 s, got {:f}", correlation_time_s));
  }
}

void SensorOptions::Check() const {
  if (!(std::isfinite(full_well_e) && full_well_e > 0)) {
    throw InputError("sensor.full_well_e", "expected a full well > 0 electrons");
  }
  if (!(std::isfinite(read_noise_e) && read_noise_e >= 0)) {
    throw InputError("sensor.read_noise_e", "expected a read noise >= 0 electrons");
  }
  if (!(std::isfinite(exposure_gain) && exposure_gain > 0)) {
    throw InputError("sensor.exposure_gain", "expected a gain > 0");
  }
  for (int c = 0; c < 3; ++c) {
    if (!(std::isfinite(white_balance[c]) && white_balance[c] > 0)) {
      throw InputError("white_balance", "expected three gains > 0 [r, g, b]");
    }
  }
  if (!(gamma == 0 || (std::isfinite(gamma) && gamma >= 0.2 && gamma <= 5))) {
    throw InputError("gamma",
                     fmt::format("expected 0 (sRGB) or a power in [0.2, 5], got {:f}", gamma));
  }
}

bool SensorOptions::IsIdentity() const {
  return !noise && exposure_gain == 1 && white_balance == Eigen::Vector3d::Ones() && gamma == 0;
}

void CameraEffects::Check() const {
  if (jitter) jitter->Check();
  if (sensor) sensor->Check();
}

void VideoEncodingOptions::Check() const {
  if (crf < 0 || crf > 51) throw InputError("video.crf", "expected an integer in [0, 51]");
}

}  // namespace lego
