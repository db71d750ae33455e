#pragma once

// Shared pieces of the simulated detectors (sim/sensors/pose_detector_model.h,
// sim/sensors/object_detector_model.h): their reproducible random streams, the
// platform-independent draws taken from them, the blur length of a tracked
// image point, and the JSON checks of their options. Internal to lego_sim.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <pcg_random.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/random_streams.h"

namespace lego {
namespace detector_internal {

using ::lego::StandardNormal;
using ::lego::Uniform01;

// The stream of one (seed, purpose, block, frame, entity) key: its draws
// depend on that key alone, so the result does not depend on which other
// frames or entities are simulated, in which order or on which thread.
inline pcg32 Stream(uint64_t seed, uint64_t purpose, std::string_view block, int64_t frame,
                    uint64_t entity) {
  uint64_t key = SplitMix64(seed ^ purpose);
  key = SplitMix64(key ^ Fnv1a64(block));
  key = SplitMix64(key ^ static_cast<uint64_t>(frame));
  key = SplitMix64(key ^ entity);
  return pcg32(key, SplitMix64(key ^ purpose));
}

inline double Uniform(pcg32& rng, double a, double b) { return a + (b - a) * Uniform01(rng); }

// Uniform integer in [0, n), n >= 1 (pcg's unbiased bounded draw).
inline uint32_t UniformIndex(pcg32& rng, uint32_t n) { return rng(n); }

// Length of the streak a moving image point draws during the exposure, px:
// its image speed (central difference of the neighbouring frames, one-sided
// at a gap or an end; 0 when neither neighbour is known) times the shutter.
// Positions that are nullopt or not finite count as unknown.
inline double BlurLengthPx(const std::optional<Eigen::Vector2d>& prev,
                           const std::optional<Eigen::Vector2d>& cur,
                           const std::optional<Eigen::Vector2d>& next, double fps,
                           double shutter_s) {
  auto known = [](const std::optional<Eigen::Vector2d>& p) { return p && p->allFinite(); };
  double speed_px_s = 0;
  if (known(prev) && known(next)) {
    speed_px_s = (*next - *prev).norm() * fps / 2;
  } else if (known(cur) && known(next)) {
    speed_px_s = (*next - *cur).norm() * fps;
  } else if (known(cur) && known(prev)) {
    speed_px_s = (*cur - *prev).norm() * fps;
  }
  return speed_px_s * shutter_s;
}

// exp(-length / scale), with scale == 0 meaning "no effect" (1).
inline double BlurFactor(double length_px, double scale_px) {
  return scale_px > 0 ? std::exp(-length_px / scale_px) : 1.0;
}

// Throws InputError unless `view` is an object whose every key is in `known`
// (a misspelt option must not be silently ignored; the message suggests the
// nearest known key).
inline void RequireDetectorKeys(const JsonView& view, const std::vector<std::string>& known) {
  if (!view.value().is_object()) throw InputError(view.Where(), "expected an object");
  view.RequireOnlyKeys(known);
}

// The options of the "preset" key ("default" or "perfect", default
// "default"), which the other keys then override.
template <class Options>
Options OptionsFromPreset(const JsonView& view) {
  const std::string preset = view.String("preset", "default");
  if (preset == "perfect") return Options::Perfect();
  if (preset != "default") {
    view.Fail("preset", "expected \"default\" or \"perfect\", got \"" + preset + "\"");
  }
  return Options();
}

// Runs `check` (an options Check()); an InputError it throws whose where() is
// "<type_prefix>.<field>[.<sub>...]" is rethrown at the JSON path of that field
// below `view` ("file:/detectors/pose/<field>/<sub>"), any other at `view`.
template <class CheckFn>
void CheckAtJsonPath(const JsonView& view, const std::string& type_prefix, CheckFn&& check) {
  try {
    check();
  } catch (const InputError& e) {
    const std::string& where = e.where();
    const std::string what = std::string(e.what()).substr(where.size() + 2);
    if (where.rfind(type_prefix + ".", 0) == 0) {
      std::string field = where.substr(type_prefix.size() + 1);
      for (char& c : field) c = c == '.' ? '/' : c;
      throw InputError(view.Where(field), what);
    }
    throw InputError(view.Where(), e.what());
  }
}

}  // namespace detector_internal
}  // namespace lego
