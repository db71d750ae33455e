#include "eval/study/plane_study.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "sim/physics/pitch_launch.h"
#include "sim/scene/play.h"
#include "sim/scene/scene.h"
#include "sim/scene/scene_sampling.h"
#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"
#include "tracker/fit3d/pitchfx_fit.h"

namespace lego {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInchesPerMeter = 1.0 / 0.0254;
// Middle of the pitch, for the view angles.
const Eigen::Vector3d kMidPitchM(0.0, 9.4, 1.2);

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// The speed the estimates are held against (PlaneStudyOptions::truth_speed).
double TruthSpeedMps(const StudyPitch& pitch, const PlaneStudyOptions& options) {
  return options.truth_speed == "start_50ft" ? pitch.start_speed_50ft_mps : pitch.release_speed_mps;
}

uint64_t NoiseKey(uint64_t seed, int play, int config, int side) {
  uint64_t k = SplitMix64(seed ^ Fnv1a64("plane_study/pixel_noise"));
  k = SplitMix64(k + static_cast<uint64_t>(play));
  return SplitMix64(k + 2 * static_cast<uint64_t>(config) + static_cast<uint64_t>(side));
}

double ErrorMph(double estimate_mps, double truth_mps) {
  return MpsToMph(estimate_mps) - MpsToMph(truth_mps);
}

nlohmann::json StatsJson(const ErrorStats& s) {
  return {{"n", s.n}, {"mean_mph", Num(s.mean)}, {"sd_mph", Num(s.sd)}, {"mae_mph", Num(s.mae)}};
}

}  // namespace

nlohmann::json WithPitcherHand(const nlohmann::json& family, const std::string& hand,
                               const std::string& file) {
  if (hand == "family") return family;
  const nlohmann::json::json_pointer pointer("/play/pitcher");
  if (!family.is_object() || !family.contains(pointer) || !family.at(pointer).is_object()) {
    throw InputError(file + ":/play/pitcher",
                     "expected a pitcher (a scene with a play) for pitcher_hand \"" + hand + "\"");
  }
  nlohmann::json out = family;
  out[pointer]["hand"] = hand;
  return out;
}

std::vector<StudyPitch> SampleStudyPitches(const nlohmann::json& family, const std::string& file,
                                           int plays, uint64_t seed) {
  std::vector<StudyPitch> pitches(plays);
  // Each play is sampled and simulated on its own (pure functions of
  // (family, seed, index)), so in parallel.
  tbb::parallel_for(0, plays, [&](int i) {
    const nlohmann::json concrete = SampleConcreteScene(family, seed, i, file);
    const Scene scene = ParseScene(concrete, fmt::format("{} (play {})", file, i));
    auto play = std::make_shared<const Play>(scene);
    StudyPitch& p = pitches[i];
    p.index = i;
    p.pitch_type = play->pitch_type();
    const BallFlight& flight = play->pitch_flight();
    p.release_time_s = play->ReleaseTime();
    p.release_m = flight.PositionAt(p.release_time_s);
    p.release_speed_mps = flight.VelocityAt(p.release_time_s).norm();
    const std::optional<double> at_50ft = flight.TimeAtY(50 * kMetersPerFoot);
    p.start_speed_50ft_mps = at_50ft ? flight.VelocityAt(*at_50ft).norm() : kNaN;
    const std::optional<double> crossing = flight.TimeAtY(PitchSpec::kPlateFrontYM);
    p.end_time_s = std::min(crossing ? *crossing : flight.EndTime(), play->BallInFlightUntil());
    p.plate_x_m = crossing ? flight.PositionAt(*crossing).x() : kNaN;
    p.left_handed = scene.play ? scene.play->pitcher.hand == Hand::kLeft : p.release_m.x() > 0;
    p.ball_at = [play](double t) { return play->BallAt(t); };
  });
  return pitches;
}

double AutoHfovDeg(const Eigen::Vector3d& position_m, const Eigen::Vector3d& look_at_m,
                   int width_px, int height_px) {
  const Camera cam = Camera::LookAt("auto", position_m, look_at_m, width_px, height_px, 60.0);
  double need = 0;  // tan of the half field of view needed, horizontally
  for (double sx : {-1.0, 1.0}) {
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d(0.75 * sx, 17.2, 2.1), Eigen::Vector3d(0.75 * sx, 17.2, 1.3),
          Eigen::Vector3d(0.35 * sx, 0.4, 0.3), Eigen::Vector3d(0.35 * sx, 0.4, 1.3)}) {
      const Eigen::Vector3d c = cam.cam_from_world * p;
      if (c.z() <= 0.1) return 150.0;
      need = std::max({need, std::abs(c.x() / c.z()),
                       std::abs(c.y() / c.z()) * width_px / static_cast<double>(height_px)});
    }
  }
  return std::min(150.0, 2.0 * std::atan(need / 0.8) * 180.0 / kPi);
}

Camera StudyCamera(const PlaneStudyConfig& config, int side) {
  const Eigen::Vector3d mirror(side == 1 ? -1.0 : 1.0, 1.0, 1.0);
  const Eigen::Vector3d position = config.position_m.cwiseProduct(mirror);
  const Eigen::Vector3d look_at = config.look_at_m.cwiseProduct(mirror);
  const double hfov = config.hfov_deg > 0
                          ? config.hfov_deg
                          : AutoHfovDeg(position, look_at, config.width_px, config.height_px);
  Camera cam = Camera::LookAt(config.name + (side == 1 ? "_mirror" : ""), position, look_at,
                              config.width_px, config.height_px, hfov);
  cam.fps = config.fps;
  cam.shutter_s = config.shutter_s;
  return cam;
}

std::vector<TimedPixel> ObservePitch(const StudyPitch& pitch, const Camera& camera, double noise_px,
                                     uint64_t key) {
  pcg32 rng(key, SplitMix64(key ^ 0x6e6f697365ull));
  std::vector<TimedPixel> track;
  for (int frame = std::max(0, camera.FrameAtTime(pitch.release_time_s) - 1);; ++frame) {
    const double t = camera.FrameMidTime(frame);
    if (t > pitch.end_time_s) break;
    if (t < pitch.release_time_s) continue;
    const std::optional<Eigen::Vector2d> pixel = camera.ProjectToPixel(pitch.ball_at(t));
    // Two draws per frame whether kept or not, so a dropped frame never
    // shifts the noise of the next.
    const Eigen::Vector2d noise(StandardNormal(rng), StandardNormal(rng));
    if (!pixel) continue;
    const Eigen::Vector2d noisy = *pixel + noise_px * noise;
    if (!camera.InImage(noisy)) continue;
    track.push_back({t, noisy});
  }
  return track;
}

ErrorStats ComputeErrorStats(const std::vector<double>& values) {
  ErrorStats s;
  double sum = 0, abs_sum = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    ++s.n;
    sum += v;
    abs_sum += std::abs(v);
  }
  if (s.n == 0) return {0, kNaN, kNaN, kNaN};
  s.mean = sum / s.n;
  s.mae = abs_sum / s.n;
  double ss = 0;
  for (double v : values) {
    if (std::isfinite(v)) ss += (v - s.mean) * (v - s.mean);
  }
  s.sd = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : kNaN;
  return s;
}

double FindPlaneShift(const std::function<double(double)>& mean_error, double lo, double hi,
                      double tolerance_m) {
  double f_lo = mean_error(lo);
  const double f_hi = mean_error(hi);
  if (!std::isfinite(f_lo) || !std::isfinite(f_hi)) return kNaN;
  if (f_lo == 0) return lo;
  if (f_hi == 0) return hi;
  if ((f_lo > 0) == (f_hi > 0)) return kNaN;
  while (hi - lo > tolerance_m) {
    const double mid = 0.5 * (lo + hi);
    const double f_mid = mean_error(mid);
    if (!std::isfinite(f_mid)) return kNaN;
    if (f_mid == 0) return mid;
    if ((f_mid > 0) == (f_lo > 0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

PlaneStudyResult RunPlaneStudy(const std::vector<StudyPitch>& pitches,
                               const PlaneStudyOptions& options) {
  options.Check();
  const int n_plays = static_cast<int>(pitches.size());
  const int n_configs = static_cast<int>(options.configs.size());
  PlaneStudyResult result;
  std::vector<Camera> cameras;  // config-major, two per configuration
  for (const PlaneStudyConfig& c : options.configs) {
    for (int side = 0; side < 2; ++side) cameras.push_back(StudyCamera(c, side));
  }
  result.records.resize(static_cast<size_t>(n_plays) * n_configs * 2);
  std::vector<std::vector<TimedPixel>> tracks(result.records.size());
  PitchFxFitOptions fit_options;
  fit_options.compute_covariance = false;

  tbb::parallel_for(0, n_plays * n_configs, [&](int task) {
    const int play = task / n_configs;
    const int config = task % n_configs;
    const StudyPitch& pitch = pitches[play];
    std::vector<BlockObservation> observations;
    for (int side = 0; side < 2; ++side) {
      const size_t r = (static_cast<size_t>(play) * n_configs + config) * 2 + side;
      const Camera& camera = cameras[config * 2 + side];
      tracks[r] = ObservePitch(pitch, camera, options.pixel_noise_px,
                               NoiseKey(options.seed, pitch.index, config, side));
      for (const TimedPixel& t : tracks[r]) observations.push_back({side, t.time_s, t.pixel});
      PlaneStudyRecord& rec = result.records[r];
      rec.play = play;
      rec.config = config;
      rec.side = side;
      rec.observations = static_cast<int>(tracks[r].size());
      rec.truth_mph = MpsToMph(TruthSpeedMps(pitch, options));
      const PlaneSpeedResult est =
          EstimatePlaneSpeed(tracks[r], camera, pitch.release_time_s, options.plane);
      rec.plane_mph = est.ok ? MpsToMph(est.release_speed_mps) : kNaN;
      rec.plane_error_mph =
          est.ok ? ErrorMph(est.release_speed_mps, TruthSpeedMps(pitch, options)) : kNaN;
      rec.plane_reason = est.reason;
    }
    const std::vector<Camera> pair = {cameras[config * 2], cameras[config * 2 + 1]};
    double multi = kNaN;
    std::string reason;
    if (!observations.empty()) {
      const PitchFxFitResult fit =
          FitPitchFx(observations, pair, fit_options, pitch.release_time_s);
      if (fit.ok) multi = ErrorMph(fit.release_speed_mps, TruthSpeedMps(pitch, options));
      reason = fit.reason;
    } else {
      reason = "no observations";
    }
    for (int side = 0; side < 2; ++side) {
      PlaneStudyRecord& rec =
          result.records[(static_cast<size_t>(play) * n_configs + config) * 2 + side];
      rec.multi_error_mph = multi;
      rec.multi_reason = reason;
    }
  });

  result.configs.resize(n_configs);
  tbb::parallel_for(0, n_configs * 2, [&](int task) {
    const int config = task / 2;
    const int side = task % 2;
    PlaneStudyConfigResult& cr = result.configs[config];
    const Camera& camera = cameras[config * 2 + side];
    PlaneStudySide& s = cr.sides[side];
    s.camera_m = camera.CenterInWorld();
    s.side_name = s.camera_m.x() < 0 ? "third_base" : "first_base";
    const Eigen::Vector3d normal = PlaneSpeedNormal(options.plane);
    s.plane_distance_m = std::abs(normal.dot(s.camera_m) - options.plane.plane_offset_m);
    const Eigen::Vector3d to_mid = kMidPitchM - s.camera_m;
    const double horizontal = std::hypot(to_mid.x(), to_mid.y());
    s.depression_deg = std::atan2(-to_mid.z(), horizontal) * 180 / kPi;
    s.azimuth_from_normal_deg =
        std::acos(std::min(
            1.0, std::abs(normal.dot(Eigen::Vector3d(to_mid.x(), to_mid.y(), 0))) / horizontal)) *
        180 / kPi;
    s.hfov_deg = 2 * std::atan(0.5 * camera.width / camera.fx) * 180 / kPi;
    std::vector<double> all, rhp, lhp;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (int play = 0; play < n_plays; ++play) {
      const PlaneStudyRecord& rec =
          result.records[(static_cast<size_t>(play) * n_configs + config) * 2 + side];
      all.push_back(rec.plane_error_mph);
      (pitches[play].left_handed ? lhp : rhp).push_back(rec.plane_error_mph);
      if (!std::isfinite(rec.plane_error_mph)) {
        ++s.plane_failures;
        continue;
      }
      const double x = pitches[play].release_m.x();
      ++n;
      sx += x;
      sy += rec.plane_error_mph;
      sxx += x * x;
      sxy += x * rec.plane_error_mph;
    }
    s.plane = ComputeErrorStats(all);
    s.plane_rhp = ComputeErrorStats(rhp);
    s.plane_lhp = ComputeErrorStats(lhp);
    const double det = n * sxx - sx * sx;
    if (n >= 3 && det > 1e-12 * n * n) {
      s.slope_mph_per_m = (n * sxy - sx * sy) / det;
      s.intercept_mph = (sy - s.slope_mph_per_m * sx) / n;
    } else {
      s.slope_mph_per_m = s.intercept_mph = kNaN;
    }
    // The mean plane error over the plays (hand -1: all, 0: right-handers,
    // 1: left-handers) as a function of the plane's offset.
    auto mean_error = [&](double offset_m, int hand) {
      PlaneSpeedOptions plane = options.plane;
      plane.plane_offset_m = offset_m;
      double sum = 0;
      int count = 0;
      for (int play = 0; play < n_plays; ++play) {
        if (hand >= 0 && pitches[play].left_handed != (hand == 1)) continue;
        const size_t r = (static_cast<size_t>(play) * n_configs + config) * 2 + side;
        const PlaneSpeedResult est =
            EstimatePlaneSpeed(tracks[r], camera, pitches[play].release_time_s, plane);
        if (!est.ok) continue;
        sum += ErrorMph(est.release_speed_mps, TruthSpeedMps(pitches[play], options));
        ++count;
      }
      return count ? sum / count : kNaN;
    };
    auto shift_for = [&](int hand) {
      return FindPlaneShift([&](double o) { return mean_error(o, hand); }, options.shift_min_m,
                            options.shift_max_m, options.shift_tolerance_m);
    };
    s.shift_rhp_m = shift_for(0);
    s.shift_lhp_m = shift_for(1);
    s.shift_m = shift_for(-1);
    if (std::isfinite(s.shift_m)) {
      s.mean_error_at_shift_mph = mean_error(s.shift_m, -1);
    } else {
      s.mean_error_at_shift_mph = kNaN;
      s.shift_reason = fmt::format(
          "the mean plane error does not change sign for plane_offset_m in [{:g}, {:g}] m",
          options.shift_min_m, options.shift_max_m);
    }
  });
  for (int config = 0; config < n_configs; ++config) {
    PlaneStudyConfigResult& cr = result.configs[config];
    cr.config = options.configs[config];
    cr.config.hfov_deg = cr.sides[0].hfov_deg;
    std::vector<double> multi;
    for (int play = 0; play < n_plays; ++play) {
      const double e =
          result.records[(static_cast<size_t>(play) * n_configs + config) * 2].multi_error_mph;
      multi.push_back(e);
      if (!std::isfinite(e)) ++cr.multi_failures;
    }
    cr.multi = ComputeErrorStats(multi);
  }
  return result;
}

nlohmann::json PlaneStudyJson(const PlaneStudyResult& result,
                              const std::vector<StudyPitch>& pitches,
                              const PlaneStudyOptions& options) {
  std::vector<double> truth, rhp_x, lhp_x;
  for (const StudyPitch& p : pitches) {
    truth.push_back(MpsToMph(TruthSpeedMps(p, options)));
    (p.left_handed ? lhp_x : rhp_x).push_back(p.release_m.x());
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? kNaN : s / v.size();
  };
  nlohmann::json configs = nlohmann::json::array();
  for (const PlaneStudyConfigResult& cr : result.configs) {
    nlohmann::json sides = nlohmann::json::array();
    for (const PlaneStudySide& s : cr.sides) {
      sides.push_back(
          {{"side", s.side_name},
           {"camera_position_m", {s.camera_m.x(), s.camera_m.y(), s.camera_m.z()}},
           {"plane_distance_m", s.plane_distance_m},
           {"depression_deg", s.depression_deg},
           {"azimuth_from_plane_normal_deg", s.azimuth_from_normal_deg},
           {"plane_error", StatsJson(s.plane)},
           {"plane_error_rhp", StatsJson(s.plane_rhp)},
           {"plane_error_lhp", StatsJson(s.plane_lhp)},
           {"plane_failures", s.plane_failures},
           {"plane_error_vs_release_x",
            {{"slope_mph_per_m", Num(s.slope_mph_per_m)}, {"intercept_mph", Num(s.intercept_mph)}}},
           {"corrective_shift",
            {{"plane_offset_m", Num(s.shift_m)},
             {"plane_offset_in", Num(s.shift_m * kInchesPerMeter)},
             {"mean_plane_error_at_shift_mph", Num(s.mean_error_at_shift_mph)},
             {"reason", s.shift_reason}}},
           {"corrective_shift_rhp",
            {{"plane_offset_m", Num(s.shift_rhp_m)},
             {"plane_offset_in", Num(s.shift_rhp_m * kInchesPerMeter)}}},
           {"corrective_shift_lhp",
            {{"plane_offset_m", Num(s.shift_lhp_m)},
             {"plane_offset_in", Num(s.shift_lhp_m * kInchesPerMeter)}}}});
    }
    configs.push_back({{"name", cr.config.name},
                       {"fps", cr.config.fps},
                       {"width_px", cr.config.width_px},
                       {"height_px", cr.config.height_px},
                       {"hfov_deg", cr.config.hfov_deg},
                       {"shutter_s", cr.config.shutter_s},
                       {"height_m", cr.sides[0].camera_m.z()},
                       {"multi_block_error", StatsJson(cr.multi)},
                       {"multi_block_failures", cr.multi_failures},
                       {"sides", sides}});
  }
  const ErrorStats t = ComputeErrorStats(truth);
  return {{"format", "legotracker.plane_study/1"},
          {"scene", options.scene_file.empty() ? "<embedded default.json>" : options.scene_file},
          {"plays", pitches.size()},
          {"seed", options.seed},
          {"pixel_noise_px", options.pixel_noise_px},
          {"pitcher_hand", options.pitcher_hand},
          {"truth_speed", options.truth_speed},
          {"plane_speed",
           {{"plane_rotation_deg", options.plane.plane_rotation_deg},
            {"plane_offset_m", options.plane.plane_offset_m},
            {"min_speed_mph", options.plane.min_speed_mph},
            {"max_speed_mph", options.plane.max_speed_mph},
            {"time_speeds_at_midpoint", options.plane.time_speeds_at_midpoint}}},
          {"error_definition", "estimate - truth, release speed, mph"},
          {"truth_release_speed_mph", {{"mean", Num(t.mean)}, {"sd", Num(t.sd)}}},
          {"pitchers",
           {{"rhp", rhp_x.size()},
            {"lhp", lhp_x.size()},
            {"rhp_mean_release_x_m", Num(mean(rhp_x))},
            {"lhp_mean_release_x_m", Num(mean(lhp_x))}}},
          {"configs", configs}};
}

std::string PlaneStudyCsv(const PlaneStudyResult& result, const std::vector<StudyPitch>& pitches) {
  std::ostringstream out;
  out << "config,side,camera_x_m,camera_y_m,height_m,plane_distance_m,depression_deg,fps,play,"
         "pitch_type,hand,release_x_m,release_z_m,plate_x_m,truth_mph,plane_mph,plane_error_mph,"
         "multi_block_error_mph,observations,plane_reason\n";
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string(); };
  for (const PlaneStudyRecord& r : result.records) {
    const PlaneStudyConfigResult& cr = result.configs[r.config];
    const PlaneStudySide& s = cr.sides[r.side];
    const StudyPitch& p = pitches[r.play];
    std::string reason = r.plane_reason;
    std::replace(reason.begin(), reason.end(), ',', ';');
    std::replace(reason.begin(), reason.end(), '"', '\'');
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},\"{}\"\n",
                       cr.config.name, s.side_name, num(s.camera_m.x()), num(s.camera_m.y()),
                       num(s.camera_m.z()), num(s.plane_distance_m), num(s.depression_deg),
                       num(cr.config.fps), p.index, p.pitch_type, p.left_handed ? "L" : "R",
                       num(p.release_m.x()), num(p.release_m.z()), num(p.plate_x_m),
                       num(r.truth_mph), num(r.plane_mph), num(r.plane_error_mph),
                       num(r.multi_error_mph), r.observations, reason);
  }
  return out.str();
}

std::string PlaneStudyTable(const PlaneStudyResult& result) {
  std::string out = fmt::format(
      "{:<18} {:<10} {:>4} {:>5} {:>5} {:>5} {:>4} | {:>6} {:>5} {:>5} {:>6} {:>6} {:>6} | {:>6} "
      "{:>5} | {:>7} {:>6} {:>6} {:>6}\n",
      "config", "side", "fps", "D_m", "h_m", "dep°", "n", "plane", "sd", "MAE", "RHP", "LHP",
      "mph/m", "multi", "sd", "shift_m", "in", "RHP_m", "LHP_m");
  auto f = [](double v, int digits) {
    return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("-");
  };
  for (const PlaneStudyConfigResult& cr : result.configs) {
    for (const PlaneStudySide& s : cr.sides) {
      out += fmt::format(
          "{:<18} {:<10} {:>4g} {:>5.1f} {:>5.1f} {:>5.1f} {:>4} | {:>6} {:>5} {:>5} {:>6} {:>6} "
          "{:>6} | {:>6} {:>5} | {:>7} {:>6} {:>6} {:>6}\n",
          cr.config.name, s.side_name, cr.config.fps, s.plane_distance_m, s.camera_m.z(),
          s.depression_deg, s.plane.n, f(s.plane.mean, 2), f(s.plane.sd, 2), f(s.plane.mae, 2),
          f(s.plane_rhp.mean, 2), f(s.plane_lhp.mean, 2), f(s.slope_mph_per_m, 2),
          f(cr.multi.mean, 2), f(cr.multi.sd, 2), f(s.shift_m, 3),
          f(s.shift_m * kInchesPerMeter, 1), f(s.shift_rhp_m, 3), f(s.shift_lhp_m, 3));
    }
  }
  out +=
      "plane/multi: estimate - truth of the release speed, mph (mean, sd, MAE); RHP/LHP: mean "
      "plane error per pitcher hand; mph/m: slope of the plane error over the release x; shift: "
      "plane_offset_m (and inches) that zeroes the side's mean plane error (+x = toward first "
      "base); RHP_m / LHP_m: the same over one hand's plays\n";
  return out;
}

}  // namespace lego
