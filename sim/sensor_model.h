#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "tracker/core/parallel.h"

namespace lego {

// How a camera turns linear scene radiance into 8-bit pixel values (the
// renderer's "sensor" effect). The pipeline, per pixel and channel c:
//   1. signal electrons  λ = exposure_gain · L_c · full_well_e  (L: linear
//      radiance as the renderer computes it; L = 1 fills the well at gain 1);
//   2. electrons e = Poisson(λ) + Normal(0, read_noise_e²) when `noise`
//      (Poisson drawn exactly for λ < 32; above, the sum is drawn as one
//      Normal(λ, λ + read_noise_e²)), else e = λ;
//   3. raw value v = clamp(e / full_well_e, 0, 1)   (saturation at the full well);
//   4. white balance: v = min(1, white_balance_c · v);
//   5. transfer: sRGB when gamma == 0, else v^(1/gamma);
//   6. quantization to 8 bits (round to nearest).
// Channels are independent (no Bayer mosaic, no demosaicing). With the
// default options and noise off, the bytes equal the renderer's plain sRGB
// encoding exactly.
struct SensorOptions {
  bool noise = true;
  // Electrons at L = 1 (the full well). Shot noise's relative std at value v
  // is 1 / sqrt(v · full_well_e).
  double full_well_e = 10000;
  // Read noise, electrons (Gaussian std, per pixel and channel).
  double read_noise_e = 5;
  // Multiplies L before the well (exposure / ISO); 1 leaves brightness as is.
  double exposure_gain = 1;
  // Per-channel gains [r, g, b] after the well (a camera's white balance).
  Eigen::Vector3d white_balance = Eigen::Vector3d::Ones();
  // Display transfer: 0 = sRGB (the renderer's default), else a power law
  // v^(1/gamma) (e.g. 2.2; 1 = linear).
  double gamma = 0;

  // Throws lego::InputError naming the field: full_well_e > 0, read_noise_e
  // >= 0, exposure_gain > 0, white_balance > 0, gamma == 0 or in [0.2, 5].
  void Check() const;
  // True when the model gives exactly the plain sRGB bytes (no noise, unit
  // gains, sRGB).
  bool IsIdentity() const;
};

// Applies the model to one linear colour (r, g, b): the noisy raw values after
// steps 1-4 (in [0, 1]). `rng_key` and `pixel` pick the random stream, so a
// pixel's noise depends on (key, pixel) only.
Eigen::Vector3f SensorRaw(const SensorOptions& options, const Eigen::Vector3f& linear_rgb,
                          uint64_t rng_key, uint64_t pixel);
// Step 5 and 6 of one raw value.
uint8_t SensorEncode8(const SensorOptions& options, float raw);

// The random-stream key of (renderer seed, camera name, frame).
uint64_t SensorNoiseKey(uint64_t seed, const std::string& camera_name, int frame);

// The whole image: CV_32FC3 linear RGB (channel order r, g, b) → CV_8UC3 BGR,
// pixel (x, y) on stream y·width + x. Parallel over rows on `runner`; the
// bytes do not depend on its thread count.
cv::Mat ApplySensor(const SensorOptions& options, const cv::Mat& linear_rgb, uint64_t rng_key,
                    const ParallelRunner& runner);

}  // namespace lego
