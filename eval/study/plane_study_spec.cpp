#include "eval/study/plane_study_spec.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/option_check.h"

namespace lego {

void PlaneStudyConfig::Check() const {
  const OptionCheck check("PlaneStudyConfig");
  check(position_m.allFinite(), "position_m", "finite");
  check(position_m.x() != 0, "position_m",
        "off the plane x = 0 (x < 0 third-base side, x > 0 first-base side)");
  check(look_at_m.allFinite(), "look_at_m", "finite");
  check((look_at_m - position_m).norm() > 1e-6, "look_at_m", "a point other than position_m");
  check(std::isfinite(hfov_deg) && hfov_deg < 170, "hfov_deg",
        "finite and < 170 (<= 0: automatic)");
  check(width_px >= 16 && width_px <= 8192, "width_px", "in [16, 8192]");
  check(height_px >= 16 && height_px <= 8192, "height_px", "in [16, 8192]");
  check.RangeAbove("fps", fps, 0, 10000);
  check.Range("shutter_s", shutter_s, 0, 1 / fps);
}

void PlaneStudyOptions::Check() const {
  const OptionCheck check("PlaneStudyOptions");
  check(plays >= 1 && plays <= 100000, "plays", "in [1, 100000]");
  check.NonNegative("pixel_noise_px", pixel_noise_px);
  check(pitcher_hand == "family" || pitcher_hand == "right" || pitcher_hand == "left",
        "pitcher_hand", "\"family\", \"right\" or \"left\"");
  check(truth_speed == "release" || truth_speed == "start_50ft", "truth_speed",
        "\"release\" or \"start_50ft\"");
  check(std::isfinite(shift_min_m) && shift_min_m < 0, "shift_min_m", "finite and < 0");
  check(std::isfinite(shift_max_m) && shift_max_m > 0, "shift_max_m", "finite and > 0");
  check.Positive("shift_tolerance_m", shift_tolerance_m);
  check(!configs.empty(), "configs", "at least one camera configuration");
  std::set<std::string> names;
  for (size_t i = 0; i < configs.size(); ++i) {
    try {
      configs[i].Check();
    } catch (const InputError& e) {
      throw InputError(fmt::format("PlaneStudyOptions.configs[{}]", i), e.what());
    }
    check.Expect(!configs[i].name.empty(), fmt::format("configs[{}].name", i), "must not be empty");
    check.Expect(names.insert(configs[i].name).second, fmt::format("configs[{}].name", i),
                 "must be unique (\"" + configs[i].name + "\" is used twice)");
  }
  plane.Check();
}

const std::string& DefaultPlaneStudySpecText() {
  static const std::string text = R"({
  "format": "legotracker.plane_study_spec/1",
  "plays": 200,
  "seed": 1,
  "pixel_noise_px": 0.5,
  "configs": [
    {"name": "high_side_30fps", "position_m": [-42.0, 12.0, 26.0], "look_at_m": [0.0, 9.4, 0.5],
     "hfov_deg": 34.0, "width_px": 1280, "height_px": 720, "fps": 30, "shutter_s": 0.004},
    {"name": "high_side_60fps", "position_m": [-42.0, 12.0, 26.0], "look_at_m": [0.0, 9.4, 0.5],
     "hfov_deg": 34.0, "width_px": 1280, "height_px": 720, "fps": 60, "shutter_s": 0.004}
  ],
  "sweep": {
    "distances_m": [20, 42, 70],
    "heights_m": [3, 12, 26],
    "fps": [30, 120],
    "y_m": 9.4,
    "look_at_m": [0.0, 9.4, 1.0],
    "width_px": 1280,
    "height_px": 720,
    "shutter_s": 0.002
  }
}
)";
  return text;
}

namespace {

std::vector<double> NumberArray(const JsonView& parent, const std::string& key) {
  const JsonView a = parent.Array(key);
  if (a.Size() == 0) parent.Fail(key, "expected a non-empty array of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < a.Size(); ++i) {
    const nlohmann::json& v = a.Element(i).value();
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      a.Fail(std::to_string(i), "expected a finite number");
    }
    out.push_back(v.get<double>());
  }
  return out;
}

// hfov_deg: a number or "auto" (0).
double ReadHfov(const JsonView& c) {
  if (!c.Has("hfov_deg")) return 0;
  const nlohmann::json& v = c.value().at("hfov_deg");
  if (v.is_string() && v.get<std::string>() == "auto") return 0;
  if (!v.is_number()) c.Fail("hfov_deg", "expected a number of degrees or \"auto\"");
  return c.PositiveDouble("hfov_deg");
}

PlaneStudyConfig ReadConfig(const JsonView& c) {
  c.RequireOnlyKeys(
      {"name", "position_m", "look_at_m", "hfov_deg", "width_px", "height_px", "fps", "shutter_s"});
  PlaneStudyConfig o;
  o.name = c.String("name");
  o.position_m = c.Vector3("position_m");
  o.look_at_m = c.Vector3("look_at_m");
  o.hfov_deg = ReadHfov(c);
  o.width_px = c.Int("width_px", o.width_px);
  o.height_px = c.Int("height_px", o.height_px);
  o.fps = c.PositiveDouble("fps");
  o.shutter_s = c.NonNegativeDouble("shutter_s", std::min(o.shutter_s, 1 / o.fps));
  try {
    o.Check();
  } catch (const InputError& e) {
    throw InputError(c.Where(), e.what());
  }
  return o;
}

void ReadSweep(const JsonView& s, std::vector<PlaneStudyConfig>* configs) {
  s.RequireOnlyKeys({"distances_m", "heights_m", "fps", "y_m", "look_at_m", "width_px", "height_px",
                     "shutter_s"});
  const std::vector<double> distances = NumberArray(s, "distances_m");
  const std::vector<double> heights = NumberArray(s, "heights_m");
  const std::vector<double> rates = NumberArray(s, "fps");
  for (size_t i = 0; i < distances.size(); ++i) {
    if (!(distances[i] > 1)) s.Fail(fmt::format("distances_m/{}", i), "expected a distance > 1 m");
  }
  for (size_t i = 0; i < heights.size(); ++i) {
    if (!(heights[i] > 0)) s.Fail(fmt::format("heights_m/{}", i), "expected a height > 0 m");
  }
  for (size_t i = 0; i < rates.size(); ++i) {
    if (!(rates[i] > 0 && rates[i] <= 10000)) {
      s.Fail(fmt::format("fps/{}", i), "expected a frame rate in (0, 10000]");
    }
  }
  const double y = s.Double("y_m", 9.4);
  const Eigen::Vector3d look_at =
      s.Has("look_at_m") ? s.Vector3("look_at_m") : Eigen::Vector3d(0, 9.4, 1.0);
  for (double d : distances) {
    for (double h : heights) {
      for (double fps : rates) {
        PlaneStudyConfig o;
        o.name = fmt::format("d{:g}_h{:g}_{:g}fps", d, h, fps);
        o.position_m = Eigen::Vector3d(-d, y, h);
        o.look_at_m = look_at;
        o.hfov_deg = 0;
        o.width_px = s.Int("width_px", o.width_px);
        o.height_px = s.Int("height_px", o.height_px);
        o.fps = fps;
        o.shutter_s = std::min(s.NonNegativeDouble("shutter_s", 0.002), 1 / fps);
        try {
          o.Check();
        } catch (const InputError& e) {
          throw InputError(s.Where(), e.what());
        }
        configs->push_back(o);
      }
    }
  }
}

}  // namespace

PlaneStudyOptions ParsePlaneStudySpec(const nlohmann::json& doc, const std::string& file) {
  const JsonView root(doc, file);
  if (!doc.is_object()) root.Fail("", "expected a JSON object (legotracker.plane_study_spec/1)");
  root.RequireFormat("legotracker.plane_study_spec/1");
  root.RequireOnlyKeys({"format", "scene", "plays", "seed", "pixel_noise_px", "pitcher_hand",
                        "truth_speed", "plane_speed", "shift_search_m", "shift_tolerance_m",
                        "configs", "sweep"});
  PlaneStudyOptions o;
  if (root.Has("scene")) {
    const std::filesystem::path scene = root.String("scene");
    const std::filesystem::path base = std::filesystem::path(file).parent_path();
    o.scene_file = (scene.is_absolute() || base.empty()) ? scene.string() : (base / scene).string();
  }
  if (root.Has("plays")) o.plays = root.PositiveInt("plays");
  if (root.Has("seed")) {
    const int seed = root.Int("seed");
    if (seed < 0) root.Fail("seed", "expected an integer >= 0");
    o.seed = static_cast<uint64_t>(seed);
  }
  o.pixel_noise_px = root.NonNegativeDouble("pixel_noise_px", o.pixel_noise_px);
  o.pitcher_hand = root.String("pitcher_hand", o.pitcher_hand);
  if (o.pitcher_hand != "family" && o.pitcher_hand != "right" && o.pitcher_hand != "left") {
    root.Fail("pitcher_hand", "expected \"family\", \"right\" or \"left\"");
  }
  o.truth_speed = root.String("truth_speed", o.truth_speed);
  if (o.truth_speed != "release" && o.truth_speed != "start_50ft") {
    root.Fail("truth_speed", "expected \"release\" or \"start_50ft\"");
  }
  if (root.Has("plane_speed")) {
    const JsonView p = root.Object("plane_speed");
    p.RequireOnlyKeys({"plane_rotation_deg", "plane_offset_m", "min_speed_mph", "max_speed_mph",
                       "time_speeds_at_midpoint"});
    o.plane.plane_rotation_deg = p.Double("plane_rotation_deg", o.plane.plane_rotation_deg);
    o.plane.plane_offset_m = p.Double("plane_offset_m", o.plane.plane_offset_m);
    o.plane.min_speed_mph = p.Double("min_speed_mph", o.plane.min_speed_mph);
    o.plane.max_speed_mph = p.Double("max_speed_mph", o.plane.max_speed_mph);
    o.plane.time_speeds_at_midpoint =
        p.Bool("time_speeds_at_midpoint", o.plane.time_speeds_at_midpoint);
    try {
      o.plane.Check();
    } catch (const InputError& e) {
      throw InputError(p.Where(), e.what());
    }
  }
  if (root.Has("shift_search_m")) {
    const std::vector<double> range = root.Doubles("shift_search_m", 2);
    if (!(range[0] < 0 && range[1] > 0)) {
      root.Fail("shift_search_m", "expected [min, max] metres with min < 0 < max");
    }
    o.shift_min_m = range[0];
    o.shift_max_m = range[1];
  }
  o.shift_tolerance_m = root.Has("shift_tolerance_m") ? root.PositiveDouble("shift_tolerance_m")
                                                      : o.shift_tolerance_m;
  if (root.Has("configs")) {
    const JsonView configs = root.Array("configs");
    for (size_t i = 0; i < configs.Size(); ++i) o.configs.push_back(ReadConfig(configs.Element(i)));
  }
  if (root.Has("sweep")) ReadSweep(root.Object("sweep"), &o.configs);
  if (o.configs.empty()) root.Fail("configs", "expected at least one configuration (or a sweep)");
  try {
    o.Check();
  } catch (const InputError& e) {
    throw InputError(root.Where(), e.what());
  }
  return o;
}

PlaneStudyOptions ReadPlaneStudySpec(const std::string& path) {
  return ParsePlaneStudySpec(ReadJsonFile(path), path);
}

}  // namespace lego
