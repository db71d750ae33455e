#include "eval/place/placement_spec.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "sim/scene/scene.h"
#include "tracker/core/cameras_io.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFormat = "legotracker.placement/1";
// More mount points than this is a spec error (a step too fine), not a long run.
constexpr size_t kMaxMountPoints = 20000;

std::vector<double> NumberList(const JsonView& v, const std::string& key) {
  std::vector<double> out = v.DoubleArray(key);
  if (out.empty()) v.Fail(key, "expected a non-empty array of numbers");
  return out;
}

std::array<double, 2> Interval(const JsonView& v, const std::string& key) {
  const auto d = v.Doubles(key, 2);
  if (!(d[0] <= d[1])) v.Fail(key, "expected [min, max] with min <= max");
  return {d[0], d[1]};
}

MountRegion ParseMount(const JsonView& v, size_t index) {
  v.RequireOnlyKeys(
      {"name", "grid", "points_m", "heights_m", "heights_above_surface_m", "min_surface_height_m"});
  MountRegion r;
  r.name = v.String("name", fmt::format("mount{}", index));
  if (v.Has("grid") == v.Has("points_m")) {
    v.Fail("grid", "expected exactly one of grid or points_m");
  }
  if (v.Has("grid")) {
    const JsonView g = v.Object("grid");
    g.RequireOnlyKeys({"x_m", "y_m", "step_m"});
    r.x_m = Interval(g, "x_m");
    r.y_m = Interval(g, "y_m");
    r.step_m = g.PositiveDouble("step_m");
    const double n = (std::floor(((*r.x_m)[1] - (*r.x_m)[0]) / r.step_m) + 1) *
                     (std::floor(((*r.y_m)[1] - (*r.y_m)[0]) / r.step_m) + 1);
    if (n > kMaxMountPoints) {
      g.Fail("step_m",
             fmt::format("expected at most {} grid points, got {:.0f}", kMaxMountPoints, n));
    }
  } else {
    const JsonView pts = v.Array("points_m");
    if (pts.Size() == 0) v.Fail("points_m", "expected at least one point");
    for (size_t i = 0; i < pts.Size(); ++i) {
      const nlohmann::json& p = pts.value()[i];
      const size_t n = p.is_array() ? p.size() : 0;
      if (n != 2 && n != 3) pts.Fail(std::to_string(i), "expected [x, y] or [x, y, z] in metres");
      if (i > 0 && (n == 3) != r.points_have_z) {
        pts.Fail(std::to_string(i), "expected every point with z or none");
      }
      r.points_have_z = n == 3;
      const JsonView point = pts.Element(i);
      Eigen::Vector3d q = Eigen::Vector3d::Zero();
      for (size_t k = 0; k < n; ++k) {
        const nlohmann::json& c = p[k];
        if (!c.is_number() || !std::isfinite(c.get<double>())) {
          point.Fail(std::to_string(k), "expected a finite number");
        }
        q[k] = c.get<double>();
      }
      r.points_m.push_back(q);
    }
  }
  const int height_keys = (v.Has("heights_m") ? 1 : 0) + (v.Has("heights_above_surface_m") ? 1 : 0);
  if (r.points_have_z) {
    if (height_keys > 0) {
      v.Fail(v.Has("heights_m") ? "heights_m" : "heights_above_surface_m",
             "expected no heights: every point of points_m has its z");
    }
  } else if (height_keys != 1) {
    v.Fail("heights_m", "expected exactly one of heights_m or heights_above_surface_m");
  } else if (v.Has("heights_m")) {
    r.heights_m = NumberList(v, "heights_m");
  } else {
    r.heights_above_surface_m = NumberList(v, "heights_above_surface_m");
    for (size_t i = 0; i < r.heights_above_surface_m.size(); ++i) {
      if (!(r.heights_above_surface_m[i] > 0)) {
        v.Fail(fmt::format("heights_above_surface_m/{}", i), "expected a height > 0");
      }
    }
  }
  r.min_surface_height_m = v.NonNegativeDouble("min_surface_height_m", 0.0);
  return r;
}

PlacementCameraModel ParseCameraModel(const JsonView& v, size_t index) {
  v.RequireOnlyKeys({"name", "width_px", "height_px", "hfov_deg", "hfov_range_deg", "fps",
                     "shutter_s", "rolling_shutter_s", "distortion", "roll_deg", "effects",
                     "calibration_error"});
  PlacementCameraModel m;
  m.name = v.String("name", fmt::format("camera{}", index));
  if (!IsSafeBlockName(m.name)) {
    v.Fail("name", "expected 1 to 64 characters of [A-Za-z0-9_-] (it names blocks)");
  }
  m.width_px = v.PositiveInt("width_px");
  m.height_px = v.PositiveInt("height_px");
  if (m.width_px > kMaxImageSidePx || m.height_px > kMaxImageSidePx) {
    v.Fail("width_px", fmt::format("expected at most {} px a side", kMaxImageSidePx));
  }
  if (v.Has("hfov_deg") == v.Has("hfov_range_deg")) {
    v.Fail("hfov_deg",
           "expected exactly one of hfov_deg (a fixed lens) or hfov_range_deg (a zoom)");
  }
  auto check_fov = [&](const char* key, double h) {
    if (!(h > 0 && h < 179)) v.Fail(key, "expected a field of view in (0, 179) degrees");
  };
  if (v.Has("hfov_deg")) {
    m.hfov_deg = v.Double("hfov_deg");
    check_fov("hfov_deg", *m.hfov_deg);
  } else {
    m.hfov_range_deg = Interval(v, "hfov_range_deg");
    check_fov("hfov_range_deg", (*m.hfov_range_deg)[0]);
    check_fov("hfov_range_deg", (*m.hfov_range_deg)[1]);
  }
  m.fps = v.PositiveDouble("fps");
  if (m.fps > 10000) v.Fail("fps", "expected at most 10000 frames per second");
  m.shutter_s = v.PositiveDouble("shutter_s");
  if (m.shutter_s > 1.0 / m.fps + 1e-12) {
    v.Fail("shutter_s", "expected an exposure no longer than the frame interval 1/fps");
  }
  m.rolling_shutter_s = v.NonNegativeDouble("rolling_shutter_s", 0.0);
  if (v.Has("distortion")) {
    const auto d = v.Doubles("distortion", 5);
    std::copy(d.begin(), d.end(), m.distortion.begin());
  }
  m.roll_deg = v.Double("roll_deg", 0.0);
  if (std::abs(m.roll_deg) > 180) v.Fail("roll_deg", "expected a roll in [-180, 180] degrees");
  if (v.Has("effects")) m.effects = v.Object("effects").value();
  if (v.Has("calibration_error")) m.calibration_error = v.Object("calibration_error").value();
  return m;
}

}  // namespace

PlacementSpec PlacementSpecFromJson(const nlohmann::json& doc, const std::string& file) {
  const JsonView v(doc, file);
  v.RequireFormat(kFormat);
  v.RequireOnlyKeys({"format", "description", "plays", "blocks", "mounts", "cameras", "aim",
                     "objective", "min_separation_m", "top", "rank_separation_m",
                     "detection_error_model"});
  PlacementSpec spec;
  spec.file = file;
  const fs::path base = fs::path(file).parent_path();
  if (v.Has("plays")) {
    const JsonView p = v.Object("plays");
    p.RequireOnlyKeys({"family", "seed", "count"});
    spec.family = p.String("family", "default");
    const int seed = p.Int("seed", 18);
    if (seed < 0) p.Fail("seed", "expected a seed >= 0");
    spec.seed = static_cast<uint64_t>(seed);
    spec.count = p.Int("count", 20);
    if (spec.count < 1 || spec.count > 10000) p.Fail("count", "expected 1 to 10000 plays");
  }
  if (spec.family == "default") {
    spec.family_doc = nlohmann::json::parse(EmbeddedDefaultSceneText());
  } else {
    const std::string path = (base / spec.family).string();
    try {
      spec.family_doc = ReadJsonFile(path);
    } catch (const InputError& e) {
      throw InputError(v.Where("plays") + "/family",
                       std::string("cannot read the family: ") + e.what());
    }
    spec.family = path;
  }
  spec.blocks = v.Int("blocks", 2);
  if (spec.blocks < 1 || spec.blocks > 8) v.Fail("blocks", "expected 1 to 8 blocks");
  const JsonView mounts = v.Array("mounts");
  if (mounts.Size() == 0) v.Fail("mounts", "expected at least one mount region");
  for (size_t i = 0; i < mounts.Size(); ++i)
    spec.mounts.push_back(ParseMount(mounts.Element(i), i));
  const JsonView cams = v.Array("cameras");
  if (cams.Size() == 0) v.Fail("cameras", "expected at least one camera model");
  for (size_t i = 0; i < cams.Size(); ++i) {
    spec.cameras.push_back(ParseCameraModel(cams.Element(i), i));
    for (size_t j = 0; j < i; ++j) {
      if (spec.cameras[j].name == spec.cameras[i].name) {
        cams.Element(i).Fail("name", "expected a name no other camera model has");
      }
    }
  }
  if (v.Has("aim")) {
    const JsonView a = v.Object("aim");
    a.RequireOnlyKeys({"look_at_m", "frame_points_m", "margin"});
    if (a.Has("look_at_m")) spec.look_at_m = a.Vector3("look_at_m");
    if (a.Has("frame_points_m")) {
      const JsonView pts = a.Array("frame_points_m");
      if (pts.Size() == 0) a.Fail("frame_points_m", "expected at least one point");
      spec.frame_points_m.clear();
      for (size_t i = 0; i < pts.Size(); ++i) {
        const nlohmann::json& q = pts.value()[i];
        bool ok = q.is_array() && q.size() == 3;
        for (size_t k = 0; ok && k < 3; ++k) {
          ok = q[k].is_number() && std::isfinite(q[k].get<double>());
        }
        if (!ok) pts.Fail(std::to_string(i), "expected [x, y, z], three finite numbers in metres");
        spec.frame_points_m.emplace_back(q[0].get<double>(), q[1].get<double>(),
                                         q[2].get<double>());
      }
    }
    spec.frame_margin = a.NonNegativeDouble("margin", spec.frame_margin);
    if (spec.frame_margin >= 0.9) a.Fail("margin", "expected a margin in [0, 0.9)");
  }
  if (v.Has("objective")) {
    const JsonView o = v.Object("objective");
    o.RequireOnlyKeys({"metric", "min_fit_share", "min_detections", "min_pitcher_coverage",
                       "min_batter_coverage"});
    const std::string metric = o.String("metric", "release_speed");
    if (metric == "release_speed") {
      spec.objective = PlacementObjective::kReleaseSpeed;
    } else if (metric == "plate_location") {
      spec.objective = PlacementObjective::kPlateLocation;
    } else {
      o.Fail("metric", "expected \"release_speed\" or \"plate_location\", got \"" + metric + "\"");
    }
    spec.min_fit_share = o.NonNegativeDouble("min_fit_share", spec.min_fit_share);
    if (spec.min_fit_share > 1) o.Fail("min_fit_share", "expected a share in [0, 1]");
    spec.min_detections = o.NonNegativeDouble("min_detections", spec.min_detections);
    for (auto [key, field] : {std::pair{"min_pitcher_coverage", &spec.min_pitcher_coverage},
                              std::pair{"min_batter_coverage", &spec.min_batter_coverage}}) {
      *field = o.NonNegativeDouble(key, 0.0);
      if (*field > 1) o.Fail(key, "expected a share in [0, 1]");
    }
  }
  spec.min_separation_m = v.NonNegativeDouble("min_separation_m", spec.min_separation_m);
  spec.top = v.Int("top", spec.top);
  if (spec.top < 1) v.Fail("top", "expected at least 1 layout");
  spec.rank_separation_m = v.NonNegativeDouble("rank_separation_m", spec.rank_separation_m);
  if (v.Has("detection_error_model")) {
    const std::string path = (base / v.String("detection_error_model")).string();
    try {
      spec.detection_errors = DetectionErrorModel::FromJson(ReadJsonFile(path), path);
    } catch (const InputError& e) {
      throw InputError(v.Where("detection_error_model"), e.what());
    }
    spec.detection_errors_source = path;
  } else {
    spec.detection_errors = DefaultDetectionErrorModel();
  }
  return spec;
}

PlacementSpec LoadPlacementSpec(const std::string& path) {
  return PlacementSpecFromJson(ReadJsonFile(path), path);
}

std::vector<Eigen::Vector3d> MountPoints(
    const MountRegion& region, const std::function<double(double x, double y)>& surface_height_at) {
  std::vector<Eigen::Vector2d> plan;
  if (region.x_m) {
    const int nx =
        static_cast<int>(std::floor(((*region.x_m)[1] - (*region.x_m)[0]) / region.step_m + 1e-9)) +
        1;
    const int ny =
        static_cast<int>(std::floor(((*region.y_m)[1] - (*region.y_m)[0]) / region.step_m + 1e-9)) +
        1;
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        plan.emplace_back((*region.x_m)[0] + i * region.step_m,
                          (*region.y_m)[0] + j * region.step_m);
      }
    }
  }
  std::vector<Eigen::Vector3d> out;
  if (region.points_have_z) {
    for (const Eigen::Vector3d& p : region.points_m) {
      if (region.min_surface_height_m > 0 &&
          surface_height_at(p.x(), p.y()) < region.min_surface_height_m) {
        continue;
      }
      out.push_back(p);
    }
    return out;
  }
  for (const Eigen::Vector3d& p : region.points_m) plan.emplace_back(p.x(), p.y());
  for (const Eigen::Vector2d& xy : plan) {
    const double surface = surface_height_at(xy.x(), xy.y());
    if (region.min_surface_height_m > 0 && surface < region.min_surface_height_m) continue;
    for (double h : region.heights_m) out.emplace_back(xy.x(), xy.y(), h);
    for (double h : region.heights_above_surface_m) out.emplace_back(xy.x(), xy.y(), surface + h);
  }
  return out;
}

std::optional<Camera> AimedCamera(const PlacementSpec& spec, const PlacementCameraModel& model,
                                  const Eigen::Vector3d& position, const std::string& name) {
  const Eigen::Vector3d view = spec.look_at_m - position;
  if (view.norm() < 1e-6) return std::nullopt;
  // LookAt needs a view that is not vertical (its image up is world up).
  if (view.head<2>().norm() < 1e-3 * view.norm()) return std::nullopt;
  double hfov = model.hfov_deg.value_or(0);
  Camera cam = Camera::LookAt(name, position, spec.look_at_m, model.width_px, model.height_px,
                              model.hfov_deg.value_or(40.0));
  if (model.roll_deg != 0)
    cam.cam_from_world = RollAboutOpticalAxis(cam.cam_from_world, model.roll_deg);
  if (model.hfov_range_deg) {
    // The pose fixes each framing point's normalized image coordinates; the
    // longest focal length keeping all inside the margin is the narrowest zoom.
    const double half_w = 0.5 * model.width_px * (1 - spec.frame_margin);
    const double half_h = 0.5 * model.height_px * (1 - spec.frame_margin);
    double f_max = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p : spec.frame_points_m) {
      const Eigen::Vector3d q = cam.cam_from_world * p;
      if (!(q.z() > 0)) return std::nullopt;
      const double ux = std::abs(q.x() / q.z()), uy = std::abs(q.y() / q.z());
      if (ux > 0) f_max = std::min(f_max, half_w / ux);
      if (uy > 0) f_max = std::min(f_max, half_h / uy);
    }
    const double narrowest = std::isfinite(f_max)
                                 ? 2 * std::atan(0.5 * model.width_px / f_max) * 180 / kPi
                                 : (*model.hfov_range_deg)[0];
    if (narrowest > (*model.hfov_range_deg)[1] + 1e-9) return std::nullopt;
    hfov = std::max(narrowest, (*model.hfov_range_deg)[0]);
    const Rigid3d pose = cam.cam_from_world;
    cam = Camera::LookAt(name, position, spec.look_at_m, model.width_px, model.height_px, hfov);
    cam.cam_from_world = pose;
  }
  cam.distortion = model.distortion;
  cam.fps = model.fps;
  cam.shutter_s = model.shutter_s;
  cam.rolling_shutter_s = model.rolling_shutter_s;
  cam.clock_offset_s = 0;
  return cam;
}

nlohmann::json CandidateBlockJson(const PlacementSpec& spec, const PlacementCandidate& candidate,
                                  const std::string& name) {
  const PlacementCameraModel& model = spec.cameras[candidate.model];
  // A scene block takes exactly the keys cameras.json writes for a block
  // whose clock is known.
  Camera camera = candidate.camera;
  camera.name = name;
  nlohmann::json block = CameraToJson(camera);
  if (!model.effects.is_null()) block["effects"] = model.effects;
  if (!model.calibration_error.is_null()) block["calibration_error"] = model.calibration_error;
  return block;
}

}  // namespace lego
