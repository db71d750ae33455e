#include "sim/scene/scene.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "sim/embedded_default_scene.h"
#include "sim/physics/pitch_types.h"
#include "sim/scene/camera_presets.h"
#include "sim/scene/scene_sampling.h"
#include "sim/sensors/object_detector_options.h"
#include "sim/sensors/pose_detector_options.h"
#include "tracker/core/cameras_io.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/roles.h"
#include "tracker/core/units.h"

namespace lego {

bool IsSafeBlockName(const std::string& name) {
  if (name.empty() || name.size() > kMaxBlockNameLength) return false;
  for (const char c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

Rigid3d RollAboutOpticalAxis(const Rigid3d& cam_from_world, double roll_deg) {
  // The camera turns about its own z (forward) axis, x toward y: clockwise
  // as seen from behind it, so the world turns counter-clockwise in the image.
  Rigid3d rolled_from_cam;
  rolled_from_cam.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(-roll_deg * kPi / 180.0, Eigen::Vector3d::UnitZ()));
  rolled_from_cam.translation.setZero();
  return rolled_from_cam * cam_from_world;
}

std::string PlayIdOf(const nlohmann::json& concrete_scene) {
  // Where a draw was sampled from (a path) is not part of the play.
  nlohmann::json play = concrete_scene;
  if (play.is_object()) play.erase("sampled_from");
  return fmt::format("{:016x}", Fnv1a64(play.dump()));
}

namespace {

// A block's camera preset ("preset": name, sim/scene/camera_presets.h), or nullptr.
const CameraPreset* BlockPreset(const JsonView& v) {
  if (!v.Has("preset")) return nullptr;
  const std::string name = v.String("preset");
  const CameraPreset* preset = FindCameraPreset(name);
  if (!preset) {
    v.Fail("preset", "expected one of " + CameraPresetNames() + ", got \"" + name + "\"");
  }
  return preset;
}

Camera ParseBlock(const JsonView& v) {
  v.RequireOnlyKeys({"name", "preset", "position_m", "look_at_m", "roll_deg", "cam_from_world",
                     "width_px", "height_px", "hfov_deg", "K", "distortion", "fps", "shutter_s",
                     "clock_offset_s", "rolling_shutter_s", "effects", "calibration_error"});
  // A full rotation replaces the look-at pose (and a preset's) entirely.
  const bool full_pose = v.Has("cam_from_world");
  if (full_pose) {
    for (const char* key : {"position_m", "look_at_m", "roll_deg"}) {
      if (v.Has(key)) {
        v.Fail(key, "expected either cam_from_world or position_m/look_at_m/roll_deg, not both");
      }
    }
  }
  // With a preset every key below is optional and overrides the preset's value.
  const CameraPreset* preset = BlockPreset(v);
  const bool own = preset == nullptr;
  auto own_or = [&](const char* key) { return own || v.Has(key); };
  const std::string name = own_or("name") ? v.String("name") : preset->name;
  if (!IsSafeBlockName(name)) {
    v.Fail("name", fmt::format("expected a block name of 1 to {} characters of [A-Za-z0-9_-] (it "
                               "names the block's files), got \"{}\"",
                               kMaxBlockNameLength, name));
  }
  std::optional<Rigid3d> given_pose;
  if (full_pose) given_pose = CamFromWorldFromJson(v.Object("cam_from_world"));
  // Camera::LookAt builds the intrinsics either way; a full pose overrides its pose below.
  const Eigen::Vector3d position =
      full_pose ? given_pose->Inverse().translation
                : (own_or("position_m") ? v.Vector3("position_m") : preset->position_m);
  // (Any horizontal direction serves a full pose: a look straight down would
  // be degenerate for LookAt's world-up image.)
  const Eigen::Vector3d look_at =
      full_pose ? Eigen::Vector3d(position + Eigen::Vector3d::UnitY())
                : (own_or("look_at_m") ? v.Vector3("look_at_m") : preset->look_at_m);
  if ((look_at - position).norm() < 1e-6) {
    v.Fail("look_at_m", "expected a point different from position_m");
  }
  const int width = own_or("width_px") ? v.PositiveInt("width_px") : preset->width_px;
  const int height = own_or("height_px") ? v.PositiveInt("height_px") : preset->height_px;
  for (const auto& [key, size] : {std::pair{"width_px", width}, std::pair{"height_px", height}}) {
    if (size > kMaxImageSidePx) {
      v.Fail(key, fmt::format("expected at most {} px, got {}", kMaxImageSidePx, size));
    }
  }
  if (static_cast<int64_t>(width) * height > kMaxImagePixels) {
    v.Fail("width_px",
           fmt::format("expected at most {} pixels per frame (width_px x height_px), got {}",
                       kMaxImagePixels, static_cast<int64_t>(width) * height));
  }
  Camera cam;
  if (v.Has("K")) {
    if (v.Has("hfov_deg")) v.Fail("hfov_deg", "expected either K or hfov_deg, not both");
    const Eigen::Matrix3d k = v.Matrix3("K");
    if (!(k(0, 0) > 0) || !(k(1, 1) > 0)) v.Fail("K", "expected focal lengths fx, fy > 0");
    cam = Camera::LookAt(name, position, look_at, width, height, 60.0);
    cam.fx = k(0, 0);
    cam.fy = k(1, 1);
    cam.cx = k(0, 2);
    cam.cy = k(1, 2);
  } else {
    const double hfov = own_or("hfov_deg") ? v.PositiveDouble("hfov_deg") : preset->hfov_deg;
    if (hfov >= 179) v.Fail("hfov_deg", "expected a field of view in (0, 179) degrees");
    cam = Camera::LookAt(name, position, look_at, width, height, hfov);
  }
  if (given_pose) cam.cam_from_world = *given_pose;
  if (v.Has("roll_deg")) {
    const double roll = v.Double("roll_deg");
    if (std::abs(roll) > 180) v.Fail("roll_deg", "expected a roll in [-180, 180] degrees");
    cam.cam_from_world = RollAboutOpticalAxis(cam.cam_from_world, roll);
  }
  if (v.Has("distortion")) {
    const auto d = v.Doubles("distortion", 5);
    for (int i = 0; i < 5; ++i) cam.distortion[i] = d[i];
  } else if (preset) {
    cam.distortion = preset->distortion;
  }
  cam.fps = own_or("fps") ? v.PositiveDouble("fps") : preset->fps;
  if (cam.fps > 10000) v.Fail("fps", "expected at most 10000 frames per second");
  // A preset's exposure shortens to the frame interval of an overriding fps.
  cam.shutter_s = own_or("shutter_s") ? v.PositiveDouble("shutter_s")
                                      : std::min(preset->shutter_s, 1.0 / cam.fps);
  if (cam.shutter_s > 1.0 / cam.fps + 1e-12) {
    v.Fail("shutter_s",
           fmt::format("expected an exposure no longer than the frame interval 1/fps = {:f} s",
                       1.0 / cam.fps));
  }
  cam.clock_offset_s = v.Double("clock_offset_s", 0.0);
  cam.rolling_shutter_s = v.NonNegativeDouble("rolling_shutter_s", 0.0);
  return cam;
}

// A block's optional "effects" and "calibration_error" objects.
BlockEffects ParseBlockEffects(const JsonView& block) {
  BlockEffects out;
  if (block.Has("calibration_error")) {
    const JsonView c = block.Object("calibration_error");
    c.RequireOnlyKeys({"focal_px", "principal_point_px", "rotation_deg", "translation_m",
                       "clock_offset_frames", "clock_offset_known"});
    CalibrationError& e = out.calibration_error;
    e.focal_px = c.NonNegativeDouble("focal_px", 0.0);
    e.principal_point_px = c.NonNegativeDouble("principal_point_px", 0.0);
    e.rotation_deg = c.NonNegativeDouble("rotation_deg", 0.0);
    e.translation_m = c.NonNegativeDouble("translation_m", 0.0);
    e.clock_offset_frames = c.NonNegativeDouble("clock_offset_frames", 0.0);
    e.clock_offset_known = c.Bool("clock_offset_known", true);
  }
  if (!block.Has("effects")) return out;
  const JsonView fx = block.Object("effects");
  fx.RequireOnlyKeys({"jitter", "noise", "exposure_gain", "white_balance", "gamma", "crf"});
  if (fx.Has("jitter")) {
    const JsonView j = fx.Object("jitter");
    j.RequireOnlyKeys({"std_deg", "correlation_time_s"});
    JitterOptions o;
    if (j.value().contains("std_deg") && j.value()["std_deg"].is_number()) {
      o.std_deg = Eigen::Vector3d::Constant(j.NonNegativeDouble("std_deg"));
    } else if (j.Has("std_deg")) {
      o.std_deg = j.Vector3("std_deg");
      if ((o.std_deg.array() < 0).any()) j.Fail("std_deg", "expected angles >= 0 degrees");
    }
    if (j.Has("correlation_time_s")) o.correlation_time_s = j.PositiveDouble("correlation_time_s");
    out.camera.jitter = o;
  }
  const bool sensor =
      fx.Has("noise") || fx.Has("exposure_gain") || fx.Has("white_balance") || fx.Has("gamma");
  if (sensor) {
    SensorOptions o;
    o.noise = fx.Has("noise");
    if (o.noise) {
      const JsonView n = fx.Object("noise");
      n.RequireOnlyKeys({"full_well_e", "read_noise_e"});
      o.full_well_e = n.Has("full_well_e") ? n.PositiveDouble("full_well_e") : o.full_well_e;
      o.read_noise_e = n.NonNegativeDouble("read_noise_e", o.read_noise_e);
    }
    if (fx.Has("exposure_gain")) o.exposure_gain = fx.PositiveDouble("exposure_gain");
    if (fx.Has("white_balance")) {
      o.white_balance = fx.Vector3("white_balance");
      if (!(o.white_balance.array() > 0).all()) {
        fx.Fail("white_balance", "expected three gains > 0 [r, g, b]");
      }
    }
    if (fx.Has("gamma")) {
      if (fx.value()["gamma"].is_string()) {
        if (fx.String("gamma") != "srgb")
          fx.Fail("gamma", "expected \"srgb\" or a number in [0.2, 5]");
      } else {
        o.gamma = fx.PositiveDouble("gamma");
        if (o.gamma < 0.2 || o.gamma > 5)
          fx.Fail("gamma", "expected \"srgb\" or a number in [0.2, 5]");
      }
    }
    out.camera.sensor = o;
  }
  if (fx.Has("crf")) {
    const int crf = fx.Int("crf");
    if (crf < 0 || crf > 51) fx.Fail("crf", "expected an integer in [0, 51]");
    out.crf = crf;
  }
  try {
    out.camera.Check();
  } catch (const InputError& e) {
    throw InputError(fx.Where(), e.what());
  }
  return out;
}

template <class E>
E ParseChoice(const JsonView& v, const std::string& key, E default_value,
              const std::vector<std::pair<std::string, E>>& names) {
  if (!v.Has(key)) return default_value;
  const std::string name = v.String(key);
  std::string choices;
  for (const auto& [n, e] : names) {
    if (n == name) return e;
    choices += (choices.empty() ? "\"" : ", \"") + n + "\"";
  }
  v.Fail(key, "expected one of " + choices + ", got \"" + name + "\"");
}

PlaySpec ParsePlay(const JsonView& v) {
  v.RequireOnlyKeys({RoleName(Role::kPitcher), RoleName(Role::kBatter), RoleName(Role::kCatcher),
                     RoleName(Role::kUmpire)});
  PlaySpec spec;
  const JsonView pitcher = v.Object(RoleName(Role::kPitcher));
  pitcher.RequireOnlyKeys({"id", "hand", "position", "height_m", "first_movement_time_s"});
  spec.pitcher.pitcher_id = pitcher.Int("id", 0);
  spec.pitcher.hand =
      ParseChoice(pitcher, "hand", Hand::kRight, {{"right", Hand::kRight}, {"left", Hand::kLeft}});
  spec.pitcher.position =
      ParseChoice(pitcher, "position", PitchingPosition::kWindup,
                  {{"windup", PitchingPosition::kWindup}, {"stretch", PitchingPosition::kStretch}});
  spec.pitcher.height_m = pitcher.Double("height_m", spec.pitcher.height_m);
  spec.pitcher.first_movement_time_s = pitcher.NonNegativeDouble("first_movement_time_s");
  const JsonView batter = v.Object(RoleName(Role::kBatter));
  batter.RequireOnlyKeys({"id", "side", "height_m", "intent", "timing_error_s"});
  spec.batter.batter_id = batter.Int("id", 0);
  spec.batter.side = ParseChoice(batter, "side", BatterSide::kRight,
                                 {{"right", BatterSide::kRight}, {"left", BatterSide::kLeft}});
  spec.batter.height_m = batter.Double("height_m", spec.batter.height_m);
  spec.batter.intent = ParseChoice(batter, "intent", PlayOutcome::kInPlay,
                                   {{"take", PlayOutcome::kNoSwing},
                                    {"swing_miss", PlayOutcome::kSwingMiss},
                                    {"foul", PlayOutcome::kFoul},
                                    {"in_play", PlayOutcome::kInPlay}});
  spec.batter.timing_error_s = batter.Double("timing_error_s", 0.0);
  for (const Role role : {Role::kCatcher, Role::kUmpire}) {
    if (v.Has(RoleName(role))) v.Object(RoleName(role)).RequireOnlyKeys({"height_m"});
  }
  if (v.Has(RoleName(Role::kCatcher))) {
    spec.catcher_height_m =
        v.Object(RoleName(Role::kCatcher)).Double("height_m", spec.catcher_height_m);
  }
  if (v.Has(RoleName(Role::kUmpire))) {
    spec.umpire_height_m =
        v.Object(RoleName(Role::kUmpire)).Double("height_m", spec.umpire_height_m);
  }
  try {
    spec.Check();
  } catch (const InputError& e) {
    throw InputError(v.Where(), e.what());
  }
  return spec;
}

}  // namespace

int Scene::FrameCount(size_t block) const {
  const Camera& c = blocks.at(block);
  const double last_close = duration_s - c.shutter_s - c.rolling_shutter_s;
  const int n = static_cast<int>(std::floor((last_close - c.clock_offset_s) * c.fps + 1e-9)) + 1;
  return std::max(0, n);
}

namespace {

// The "weather" object over the defaults; throws (at the object) unless the
// weather passes Check().
void ParseWeather(const JsonView& w, Scene* scene) {
  w.RequireOnlyKeys({"temperature_c", "pressure_inhg", "relative_humidity_pct", "elevation_m"});
  scene->weather.temperature_c = w.Double("temperature_c", scene->weather.temperature_c);
  scene->weather.pressure_inhg = w.Double("pressure_inhg", scene->weather.pressure_inhg);
  scene->weather.relative_humidity_pct =
      w.Double("relative_humidity_pct", scene->weather.relative_humidity_pct);
  scene->weather.elevation_m = w.Double("elevation_m", scene->weather.elevation_m);
  try {
    scene->weather.Check();
  } catch (const InputError& e) {
    throw InputError(w.Where(), e.what());
  }
}

// The "stadium" object: the lighting preset first, then the explicit fields
// over it; throws (at the object) unless the options pass Check().
void ParseStadium(const JsonView& s, StadiumOptions* out) {
  s.RequireOnlyKeys({"lighting", "wall_distance_m", "wall_height_m", "stands", "stands_height_m",
                     "sun_azimuth_deg", "sun_elevation_deg", "sun_irradiance", "sky_irradiance",
                     "sun_shadows", "mover_shadows", "texture_contrast", "crowd_occupancy",
                     "moving_spectators"});
  StadiumOptions& o = *out;
  // The lighting preset first: explicit irradiances below override it.
  ApplyLightingPreset(ParseChoice(s, "lighting", Lighting::kDay,
                                  {{"day", Lighting::kDay}, {"night", Lighting::kNight}}),
                      &o);
  o.wall_distance_m = s.Double("wall_distance_m", o.wall_distance_m);
  o.wall_height_m = s.Double("wall_height_m", o.wall_height_m);
  o.stands = s.Bool("stands", o.stands);
  o.stands_height_m = s.Double("stands_height_m", o.stands_height_m);
  o.sun_azimuth_deg = s.Double("sun_azimuth_deg", o.sun_azimuth_deg);
  o.sun_elevation_deg = s.Double("sun_elevation_deg", o.sun_elevation_deg);
  o.sun_irradiance = s.Double("sun_irradiance", o.sun_irradiance);
  o.sky_irradiance = s.Double("sky_irradiance", o.sky_irradiance);
  o.sun_shadows = s.Bool("sun_shadows", o.sun_shadows);
  o.mover_shadows = s.Bool("mover_shadows", o.mover_shadows);
  o.texture_contrast = s.Double("texture_contrast", o.texture_contrast);
  o.crowd_occupancy = s.Double("crowd_occupancy", o.crowd_occupancy);
  o.moving_spectators = s.Int("moving_spectators", o.moving_spectators);
  try {
    o.Check();
  } catch (const InputError& e) {
    throw InputError(s.Where(), e.what());
  }
}

// The "pitch" object: fields not given come from the pitch type's draw for
// the scene's seed; a scene with a play must not give the release (the
// delivery decides it), one without must give it inside the scene. Throws (at
// the object) unless the pitch and the flight pass Check().
void ParsePitch(const JsonView& p, Scene* scene) {
  p.RequireOnlyKeys({"type", "release_time_s", "release_m", "release_speed_mph", "spin_rpm",
                     "spin_tilt_deg", "spin_efficiency", "plate_target_m", "catch_y_m"});
  PitchSpec& o = scene->pitch;
  o.type = p.String("type", o.type);
  const PitchTypeStats& stats = PitchTypeByCode(o.type, p.Where("type"));
  const bool left_handed = scene->play && scene->play->pitcher.hand == Hand::kLeft;
  const PitchDraw draw = DrawPitch(stats, left_handed, scene->seed);
  if (scene->play) {
    // The delivery decides where and when the ball leaves the hand.
    for (const char* key : {"release_time_s", "release_m"}) {
      if (p.Has(key)) {
        p.Fail(key,
               "expected no release point or time when the scene has a \"play\": the "
               "pitcher's delivery decides them");
      }
    }
  } else {
    o.release_time_s = p.NonNegativeDouble("release_time_s");
    o.release_m = p.Vector3("release_m");
    if (o.release_time_s >= scene->duration_s) {
      p.Fail("release_time_s", "expected a release inside the scene (< duration_s)");
    }
  }
  o.release_speed_mph =
      p.Has("release_speed_mph") ? p.PositiveDouble("release_speed_mph") : draw.release_speed_mph;
  o.spin_rpm = p.NonNegativeDouble("spin_rpm", draw.spin_rpm);
  o.spin_tilt_deg = p.Double("spin_tilt_deg", draw.spin_tilt_deg);
  o.spin_efficiency = p.Double("spin_efficiency", draw.spin_efficiency);
  const auto target = p.Doubles("plate_target_m", 2);
  o.plate_target_m = Eigen::Vector2d(target[0], target[1]);
  scene->flight.stop_below_y_m = p.Double("catch_y_m", -1.0);
  try {
    o.Check();
    scene->flight.Check();
  } catch (const InputError& e) {
    throw InputError(p.Where(), e.what());
  }
}

// The camera blocks and their effects, in file order: at least one, unique
// names, at least 3 frames each within the scene's duration.
void ParseBlocks(const JsonView& root, const JsonView& blocks, Scene* scene) {
  if (blocks.Size() == 0) root.Fail("blocks", "expected at least one camera block");
  for (size_t i = 0; i < blocks.Size(); ++i) {
    scene->blocks.push_back(ParseBlock(blocks.Element(i)));
    scene->block_effects.push_back(ParseBlockEffects(blocks.Element(i)));
    for (size_t j = 0; j + 1 < scene->blocks.size(); ++j) {
      if (scene->blocks[j].name == scene->blocks.back().name) {
        blocks.Element(i).Fail("name", "expected a unique block name");
      }
    }
    if (scene->FrameCount(i) < 3) {
      blocks.Element(i).Fail("fps", "expected at least 3 frames within duration_s");
    }
  }
}

// The "render" object (render and video options, PNG and aux frames);
// throws (at the object) unless both option sets pass Check().
void ParseRender(const JsonView& r, Scene* scene) {
  r.RequireOnlyKeys({"spatial_samples_per_axis", "time_samples", "motion_px_per_time_sample",
                     "exact_jitter_background", "num_threads", "crf", "png_frames", "aux"});
  scene->render.spatial_samples_per_axis =
      r.Int("spatial_samples_per_axis", scene->render.spatial_samples_per_axis);
  scene->render.time_samples = r.Int("time_samples", scene->render.time_samples);
  scene->render.motion_px_per_time_sample =
      r.NonNegativeDouble("motion_px_per_time_sample", scene->render.motion_px_per_time_sample);
  scene->render.exact_jitter_background =
      r.Bool("exact_jitter_background", scene->render.exact_jitter_background);
  scene->render.num_threads = r.Int("num_threads", scene->render.num_threads);
  scene->video.crf = r.Int("crf", scene->video.crf);
  scene->png_frames = r.Bool("png_frames", false);
  scene->aux_frames = r.Bool("aux", false);
  try {
    scene->render.Check();
    scene->video.Check();
  } catch (const InputError& e) {
    throw InputError(r.Where(), e.what());
  }
}

// H.264 4:2:0 needs even sides: throws at the first lossy block (crf > 0,
// its own or the scene's) with an odd width or height.
void CheckEvenSides(const JsonView& blocks, const Scene& scene) {
  for (size_t i = 0; i < scene.blocks.size(); ++i) {
    const int crf = scene.block_effects[i].crf.value_or(scene.video.crf);
    const Camera& cam = scene.blocks[i];
    if (crf > 0 && (cam.width % 2 != 0 || cam.height % 2 != 0)) {
      blocks.Element(i).Fail(cam.width % 2 != 0 ? "width_px" : "height_px",
                             fmt::format("expected an even width and height for H.264 4:2:0 at "
                                         "crf {} (got {}x{}); lossless effects.crf 0 allows odd "
                                         "sizes",
                                         crf, cam.width, cam.height));
    }
  }
}

// The "detectors" object: pose and object detector options, each optional.
void ParseDetectors(const JsonView& d, Scene* scene) {
  d.RequireOnlyKeys({"pose", "objects"});
  if (d.Has("pose")) scene->pose_detector = PoseDetectorOptionsFromJson(d.Object("pose"));
  if (d.Has("objects")) scene->object_detector = ObjectDetectorOptionsFromJson(d.Object("objects"));
}

Scene ParseConcreteScene(const nlohmann::json& doc, const std::string& file) {
  const JsonView root(doc, file);
  root.RequireFormat("legotracker.scene/1");
  root.RequireOnlyKeys({"format", "seed", "duration_s", "weather", "stadium", "pitch", "play",
                        "blocks", "render", "tracker_options", "detectors", "sampled_from"});
  Scene scene;
  scene.file = file;
  scene.play_id = PlayIdOf(doc);
  const int seed = root.Int("seed", 1);
  if (seed < 0) root.Fail("seed", "expected an integer >= 0");
  scene.seed = static_cast<uint64_t>(seed);
  scene.duration_s = root.PositiveDouble("duration_s");
  if (scene.duration_s > 60) root.Fail("duration_s", "expected at most 60 s for one play");

  if (root.Has("weather")) ParseWeather(root.Object("weather"), &scene);
  if (root.Has("stadium")) ParseStadium(root.Object("stadium"), &scene.stadium);
  if (root.Has("play")) scene.play = ParsePlay(root.Object("play"));
  ParsePitch(root.Object("pitch"), &scene);
  const JsonView blocks = root.Array("blocks");
  ParseBlocks(root, blocks, &scene);
  if (root.Has("render")) ParseRender(root.Object("render"), &scene);
  CheckEvenSides(blocks, scene);
  if (root.Has("tracker_options")) scene.tracker_options = root.Object("tracker_options").value();
  if (root.Has("detectors")) ParseDetectors(root.Object("detectors"), &scene);
  return scene;
}

}  // namespace

Scene ParseScene(const nlohmann::json& doc, const std::string& file) {
  RequireJsonDepthWithinLimit(doc, file);
  if (!ContainsDistribution(doc)) return ParseConcreteScene(doc, file);
  // A scene family: parse its draw 0, the scene `sample` writes first.
  const JsonView root(doc, file);
  const int seed = root.Int("seed", 1);
  if (seed < 0) root.Fail("seed", "expected an integer >= 0");
  spdlog::info(
      "{} holds distributions: using its draw 0 (what `sample {} --seed {}` writes as "
      "scene_0000.json)",
      file, file, seed);
  return ParseConcreteScene(SampleConcreteScene(doc, static_cast<uint64_t>(seed), 0, file), file);
}

Scene LoadScene(const std::string& path) { return ParseScene(ReadJsonFile(path), path); }

const std::string& EmbeddedDefaultSceneText() {
  static const std::string text = kEmbeddedDefaultScene;
  return text;
}

}  // namespace lego
