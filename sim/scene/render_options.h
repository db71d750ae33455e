#pragma once
// How a scene is rendered and encoded: plain value types that the scene file
// sets (docs/formats.md, "render", "effects", "video") and the renderer
// (sim/render/) reads. Each Check() throws lego::InputError naming the field.

#include <Eigen/Core>
#include <optional>

namespace lego {

// Sampling and parallelism of StadiumRenderer.
struct RenderOptions {
  // Stratified sub-pixel positions per pixel: the centres of an n × n grid.
  int spatial_samples_per_axis = 2;
  // Stratified ray times per spatial sample over the row's exposure; together
  // a pixel has spatial² × time_samples time strata, each jittered once.
  int time_samples = 8;
  // Adaptive time sampling of RenderFrame: a pixel casts only as many of the
  // time samples (an even, centred subset: a divisor of time_samples) as its
  // movers need for at most this many px of screen motion per sample during
  // the exposure; most of a player hardly moves within a short shutter, while
  // a thrown ball or a swung bat keeps all samples. Larger is faster and
  // grainier in the blur; 0 casts every sample, and then RenderFrame equals
  // RenderFrameReference byte for byte. RenderFrameReference always casts all.
  double motion_px_per_time_sample = 0.5;
  // With camera jitter, how RenderFrame gets a frame's static background.
  // false: the cached nominal background is resampled through each row's
  // rotation (a rotation about the centre is exactly a homography, so only
  // the resampling rounds: bilinear over the sub-pixel sample grid); only the
  // pixels near movers and those whose rays leave the cached view are cast,
  // ~7x less CPU at 960x540. true: every pixel is cast through its jittered
  // row each frame, and RenderFrame equals RenderFrameReference byte for
  // byte (with motion_px_per_time_sample = 0).
  bool exact_jitter_background = false;
  // Worker threads; -1 = all cores. The image never depends on it.
  int num_threads = -1;

  // Throws lego::InputError naming the field: spatial_samples_per_axis in
  // [1, 8], time_samples in [1, 64], motion_px_per_time_sample finite and
  // >= 0, num_threads == -1 or >= 1.
  void Check() const;
};

// A camera's vibration: a slow random rotation about its own centre, one
// stationary Ornstein-Uhlenbeck process per camera axis (pan about the
// camera's y axis, tilt about x, roll about the optical axis z).
struct JitterOptions {
  // Stationary standard deviation of each axis' angle, degrees: [pan, tilt,
  // roll]. 0 turns an axis off.
  Eigen::Vector3d std_deg = Eigen::Vector3d(0.02, 0.02, 0.0);
  // Correlation time θ (s): the autocorrelation at lag τ is exp(-τ / θ).
  double correlation_time_s = 0.2;

  // Throws lego::InputError naming the field: std_deg finite and >= 0,
  // correlation_time_s finite and > 0.
  void Check() const;
};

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

// Camera and sensor effects of one camera block; each is off when empty, and
// with all off the renderer's bytes are exactly those without effects.
struct CameraEffects {
  // A slow random rotation of the camera about its centre (sim/render/camera_jitter.h),
  // evaluated per row at the row's mid-exposure time (scene clock); the
  // rotation is held during a row's exposure. Seeded from the renderer's seed
  // and the camera's name.
  std::optional<JitterOptions> jitter;
  // Linear radiance -> 8 bits through shot and read noise, white balance and
  // gamma (sim/render/sensor_model.h) instead of plain sRGB. Noise is seeded from the
  // renderer's seed, the camera's name and the frame.
  std::optional<SensorOptions> sensor;

  bool Any() const { return jitter.has_value() || sensor.has_value(); }
  void Check() const;  // the Check() of each effect that is on
};

// How the rendered frames are compressed.
struct VideoEncodingOptions {
  // H.264 constant rate factor (libx264). 0 is lossless: the frames are then
  // coded as RGB (libx264rgb, High 4:4:4), so decoding gives back the exact
  // BGR bytes. 1..51 code 4:2:0 YUV (BT.601, limited range), which every player
  // reads: 17-18 is visually lossless, 23 is x264's default. Lower keeps the
  // faint ball streak intact at the cost of size.
  int crf = 16;
  void Check() const;
};

}  // namespace lego
