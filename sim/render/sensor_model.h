#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "sim/scene/render_options.h"
#include "tracker/core/parallel.h"

namespace lego {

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
