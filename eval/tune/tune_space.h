#pragma once

// What `tune` searches: tracker options with ranges, and the objective to
// maximise ("legotracker.tune_space/1", docs/formats.md):
//   {"format": "legotracker.tune_space/1",
//    "parameters": [
//      {"option": "gbcv.confidence_threshold", "type": "real", "min": 1.5, "max": 1.95},
//      {"option": "fmoc.min_level", "type": "real", "min": 4, "max": 20, "scale": "log"},
//      {"option": "fmoc.min_area_px", "type": "int", "min": 3, "max": 12},
//      {"option": "fmoc.threshold", "type": "choice",
//       "values": ["mean_plus_sqrt_std", "mean_plus_std"]}],
//    "grid_steps": 4,
//    "objective": {"ball_f1": 1.0, "release_frame_mean_abs_error_frames": -0.02}}
// A point of the space is a vector in the unit cube [0, 1]^d (one coordinate
// per parameter); the space maps it to option values and to the JSON overlay
// that sets them, so every search method works on the same cube.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lego {

struct TuneParameter {
  std::string option;  // "<section>.<key>" of legotracker.tracker_options/1
  // The two halves of `option`.
  std::string Section() const { return option.substr(0, option.find('.')); }
  std::string Key() const { return option.substr(option.find('.') + 1); }
  enum class Type { kReal, kInt, kChoice };
  Type type = Type::kReal;
  double min = 0, max = 1;             // kReal, kInt
  bool log_scale = false;              // kReal, kInt: uniform in log(value); needs min > 0
  std::vector<nlohmann::json> values;  // kChoice
  // The value at unit coordinate u in [0, 1]: linear or logarithmic between
  // min and max (integers rounded to the nearest), or choice floor(u * n)
  // (u = 1 takes the last).
  nlohmann::json ValueAt(double u) const;
};

struct TuneSpace {
  std::vector<TuneParameter> parameters;
  int grid_steps = 3;  // values per real/int parameter on the grid (>= 2)
  // Metric name (as `regress` names them, averaged over the blocks that have
  // it) or "per_frame_ms" (tracking time) -> weight; the objective is the
  // weighted sum, maximised.
  std::vector<std::pair<std::string, double>> objective;

  // The tracker-options overlay of a point: {"section": {"key": value}}.
  nlohmann::json OverlayAt(const std::vector<double>& unit_point) const;
  // Every grid point: grid_steps values per real/int parameter, every value
  // of a choice; the first parameter varies slowest.
  std::vector<std::vector<double>> GridPoints() const;
  // `count` points uniform in the cube from the seeded stream (pcg32 keyed
  // by seed): the same seed gives the same points.
  std::vector<std::vector<double>> RandomPoints(int count, uint64_t seed) const;
};

// Throws InputError naming the file and JSON path: unknown keys, a bad range,
// an option that the tracker options do not have (checked by overlaying the
// range's ends on the defaults).
TuneSpace TuneSpaceFromJson(const nlohmann::json& doc, const std::string& file);
TuneSpace ReadTuneSpace(const std::string& path);

}  // namespace lego
