#include "sim/render/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <pcg_random.hpp>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kExactPoissonBelow = 32.0;

// Standard normals two at a time (Box-Muller, both outputs: one log and one
// sincos per pair), from a pixel's own stream.
class NormalPairs {
 public:
  explicit NormalPairs(pcg32& rng) : rng_(rng) {}
  double Next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - Uniform01(rng_);  // (0, 1]
    const double u2 = Uniform01(rng_);
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * kPi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  pcg32& rng_;
  double spare_ = 0;
  bool has_spare_ = false;
};

// Signal electrons plus read noise: Poisson(lambda) by inversion of one
// uniform plus Normal(0, read²) for lambda < kExactPoissonBelow, else the sum
// as one Normal(lambda, lambda + read²) (the sum of the two independent
// Gaussians).
double Electrons(double lambda, double read_noise_e, pcg32& rng, NormalPairs& normal) {
  if (!(lambda > 0)) lambda = 0;
  if (lambda >= kExactPoissonBelow) {
    return lambda + std::sqrt(lambda + read_noise_e * read_noise_e) * normal.Next();
  }
  double e = 0;
  if (lambda > 0) {
    const double u = Uniform01(rng);
    double p = std::exp(-lambda), cdf = p;
    int k = 0;
    while (u > cdf && k < 1000) {
      ++k;
      p *= lambda / k;
      cdf += p;
    }
    e = k;
  }
  if (read_noise_e > 0) e += read_noise_e * normal.Next();
  return e;
}

}  // namespace

uint64_t SensorNoiseKey(uint64_t seed, const std::string& camera_name, int frame) {
  return SplitMix64(seed ^
                    SplitMix64(Fnv1a64("sensor/" + camera_name) ^
                               SplitMix64(static_cast<uint64_t>(static_cast<int64_t>(frame)))));
}

Eigen::Vector3f SensorRaw(const SensorOptions& o, const Eigen::Vector3f& linear_rgb,
                          uint64_t rng_key, uint64_t pixel) {
  Eigen::Vector3f out;
  if (!o.noise) {
    for (int c = 0; c < 3; ++c) {
      const double v = std::clamp(o.exposure_gain * linear_rgb[c], 0.0, 1.0);
      out[c] = static_cast<float>(std::min(1.0, o.white_balance[c] * v));
    }
    return out;
  }
  pcg32 rng(rng_key, pixel);
  NormalPairs normal(rng);
  for (int c = 0; c < 3; ++c) {
    const double l = static_cast<double>(linear_rgb[c]);
    const double lambda =
        o.exposure_gain * (std::isfinite(l) ? std::max(0.0, l) : 0.0) * o.full_well_e;
    const double e = Electrons(std::min(lambda, 1e12), o.read_noise_e, rng, normal);
    const double v = std::clamp(e / o.full_well_e, 0.0, 1.0);
    out[c] = static_cast<float>(std::min(1.0, o.white_balance[c] * v));
  }
  return out;
}

uint8_t SensorEncode8(const SensorOptions& o, float v) {
  if (!(v > 0.0f)) return 0;
  if (v >= 1.0f) return 255;
  float s;
  if (o.gamma == 0) {
    // The renderer's sRGB encoder, the same float arithmetic.
    s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
  } else {
    s = static_cast<float>(std::pow(static_cast<double>(v), 1.0 / o.gamma));
  }
  return static_cast<uint8_t>(std::min(255.0f, s * 255.0f + 0.5f));
}

cv::Mat ApplySensor(const SensorOptions& options, const cv::Mat& linear_rgb, uint64_t rng_key,
                    const ParallelRunner& runner) {
  CV_Assert(linear_rgb.type() == CV_32FC3);
  cv::Mat out(linear_rgb.size(), CV_8UC3);
  const int w = linear_rgb.cols;
  runner.For(0, linear_rgb.rows, [&](int y_begin, int y_end) {
    for (int y = y_begin; y < y_end; ++y) {
      const cv::Vec3f* in = linear_rgb.ptr<cv::Vec3f>(y);
      uint8_t* row = out.ptr<uint8_t>(y);
      for (int x = 0; x < w; ++x) {
        const Eigen::Vector3f raw = SensorRaw(
            options, Eigen::Vector3f(in[x][0], in[x][1], in[x][2]), rng_key,
            static_cast<uint64_t>(y) * static_cast<uint64_t>(w) + static_cast<uint64_t>(x));
        row[3 * x + 0] = SensorEncode8(options, raw.z());
        row[3 * x + 1] = SensorEncode8(options, raw.y());
        row[3 * x + 2] = SensorEncode8(options, raw.x());
      }
    }
  });
  return out;
}

}  // namespace lego
