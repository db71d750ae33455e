#include "eval/place/layout_prediction.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>

#include "sim/people/skeleton.h"
#include "sim/render/render_job.h"
#include "sim/render/renderer.h"
#include "sim/scene/play.h"
#include "sim/scene/scene.h"
#include "sim/scene/scene_sampling.h"
#include "tracker/core/input_error.h"
#include "tracker/core/parallel.h"
#include "tracker/core/pose_types.h"
#include "tracker/core/units.h"
#include "tracker/fit3d/pitchfx_fit.h"

namespace lego {
namespace {

using Vector9d = Eigen::Matrix<double, 9, 1>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// The 2D error never counts as smaller than this (a perfect cell would make
// one frame decide the fit).
constexpr double kMinSigmaPx = 0.05;
// Player coverage is sampled at about this rate, whatever the fps.
constexpr double kCoverageRateHz = 30;

Vector9d ParamsOf(const PitchFx9& m) {
  Vector9d t;
  t << m.p0_m, m.v0_m_s, m.a_m_s2;
  return t;
}

PitchFx9 WithParams(const PitchFx9& ref, const Vector9d& t) {
  PitchFx9 m = ref;
  m.p0_m = t.segment<3>(0);
  m.v0_m_s = t.segment<3>(3);
  m.a_m_s2 = t.segment<3>(6);
  return m;
}

double SpeedAtY(const PitchFx9& m, double y) {
  const auto t = m.TimeAtY(y);
  return t ? m.VelocityAt(*t).norm() : kNaN;
}

// Central differences of f over the 9 parameters, steps scaled per block
// (metres, m/s, m/s^2) so each moves the pitch by well under a millimetre.
template <int Rows, typename F>
Eigen::Matrix<double, Rows, 9> Derivative(const PitchFx9& at, F f) {
  Eigen::Matrix<double, Rows, 9> d;
  const Vector9d t0 = ParamsOf(at);
  const double steps[3] = {1e-4, 1e-4, 1e-3};
  for (int k = 0; k < 9; ++k) {
    Vector9d hi = t0, lo = t0;
    hi[k] += steps[k / 3];
    lo[k] -= steps[k / 3];
    d.col(k) = (f(WithParams(at, hi)) - f(WithParams(at, lo))) / (2 * steps[k / 3]);
  }
  return d;
}

// d pixel / d world point at p (central differences of the full projection,
// distortion included); nullopt when a neighbour leaves the front of the camera.
std::optional<Eigen::Matrix<double, 2, 3>> PixelJacobian(const Camera& cam,
                                                         const Eigen::Vector3d& p) {
  constexpr double kStepM = 1e-3;
  Eigen::Matrix<double, 2, 3> j;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d hi = p, lo = p;
    hi[k] += kStepM;
    lo[k] -= kStepM;
    const auto a = cam.ProjectToPixel(hi), b = cam.ProjectToPixel(lo);
    if (!a || !b) return std::nullopt;
    j.col(k) = (*a - *b) / (2 * kStepM);
  }
  return j;
}

const PlayPerson* PersonWithRole(const Play& play, const std::string& role) {
  for (const PlayPerson& p : play.people()) {
    if (p.role == role) return &p;
  }
  return nullptr;
}

// Adds to each candidate's coverage sum the share of `person`'s 12 body
// joints visible at frame f of the model's timing.
void AddCoverage(const StadiumRenderer& renderer, const std::vector<Camera>& cams, int frame,
                 const PlayPerson& person, const std::vector<MovingSphere>& spheres,
                 const std::vector<MovingBody>& bodies, std::vector<double>* sums) {
  const double t = cams[0].FrameMidTime(frame);
  const Pose3d pose = person.pose_at(t);
  std::vector<Eigen::Vector3d> points;
  std::vector<double> radii;
  for (CocoJoint j : kBodyJoints) {
    points.push_back(pose[CocoIndex(j)]);
    radii.push_back(JointRadius(person.proportions, CocoIndex(j)));
  }
  const auto vis =
      renderer.PointsVisibleFromCameras(cams, frame, t, points, radii, spheres, bodies);
  for (size_t c = 0; c < cams.size(); ++c) {
    int seen = 0;
    for (const PointVisibility& v : vis[c]) seen += v.visible() ? 1 : 0;
    (*sums)[c] += static_cast<double>(seen) / points.size();
  }
}

// The frames of `cam` (clock 0) whose mid-exposure lies in [t0, t1], every `step`.
std::vector<int> FramesBetween(const Camera& cam, double t0, double t1, int step) {
  std::vector<int> out;
  const int first = std::max(0, static_cast<int>(std::ceil((t0 - 0.5 * cam.shutter_s) * cam.fps)));
  for (int f = first; cam.FrameMidTime(f) <= t1; f += step) {
    if (cam.FrameMidTime(f) >= t0) out.push_back(f);
  }
  return out;
}

}  // namespace

std::vector<PlacementPlay> SamplePlacementPlays(const PlacementSpec& spec, int threads) {
  std::vector<PlacementPlay> plays(spec.count);
  const double release_y = PitchFxFitOptions{}.release_y_m;
  ParallelRunner runner(threads);
  runner.For(0, spec.count, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      PlacementPlay& out = plays[i];
      out.source = fmt::format("{} (seed {}, draw {})", spec.family, spec.seed, i);
      out.scene = SampleConcreteScene(spec.family_doc, spec.seed, i, spec.family);
      const Scene scene = ParseScene(out.scene, out.source);
      const Play play(scene);
      const BallFlight& flight = play.pitch_flight();
      out.release_time_s = play.ReleaseTime();
      out.flight_end_s = play.BallInFlightUntil();
      out.true_release_speed_mps = flight.VelocityAt(out.release_time_s).norm();
      out.pitcher_hand = scene.play && scene.play->pitcher.hand == Hand::kLeft ? "L" : "R";
      const auto crossing = flight.TimeAtY(kPitchFxPlateY);
      if (!crossing) {
        throw InputError(out.source,
                         "expected a pitch that reaches the plate (place scores pitches)");
      }
      const Eigen::Vector3d at_plate = flight.PositionAt(*crossing);
      out.true_plate_m = {at_plate.x(), at_plate.z()};
      for (double t = out.release_time_s; t <= out.flight_end_s; t += PlacementPlay::kPathStepS) {
        out.path_times_s.push_back(t);
        out.path_m.push_back(play.BallAt(t));
      }
      // Linearize about the constant-acceleration fit of the flight up to the plate.
      std::vector<double> ts;
      std::vector<Eigen::Vector3d> ps;
      for (size_t k = 0; k < out.path_times_s.size(); ++k) {
        if (out.path_times_s[k] > *crossing) break;
        ts.push_back(out.path_times_s[k]);
        ps.push_back(out.path_m[k]);
      }
      if (ts.size() < 3) throw InputError(out.source, "expected a flight of at least 3 samples");
      out.linearization = FitPitchFxToPositions(ts, ps);
      out.d_release_speed = Derivative<1>(out.linearization, [&](const PitchFx9& m) {
        return Eigen::Matrix<double, 1, 1>(SpeedAtY(m, release_y));
      });
      out.d_plate = Derivative<2>(
          out.linearization, [](const PitchFx9& m) { return Eigen::Vector2d(m.PlateCrossing()); });
    }
  });
  return plays;
}

std::vector<PlacementCandidate> PlacementCandidates(const PlacementSpec& spec) {
  const Scene scene =
      ParseScene(SampleConcreteScene(spec.family_doc, spec.seed, 0, spec.family), spec.family);
  const StadiumRenderer renderer(scene.stadium, scene.render, scene.seed);
  const auto surface = [&](double x, double y) { return renderer.SurfaceHeightAt(x, y); };
  std::vector<PlacementCandidate> out;
  for (const MountRegion& region : spec.mounts) {
    for (const Eigen::Vector3d& p : MountPoints(region, surface)) {
      for (size_t m = 0; m < spec.cameras.size(); ++m) {
        const std::string name = fmt::format("c{}", out.size());
        auto cam = AimedCamera(spec, spec.cameras[m], p, name);
        if (!cam) continue;
        PlacementCandidate c;
        c.index = static_cast<int>(out.size());
        c.region = region.name;
        c.model = static_cast<int>(m);
        c.position_m = p;
        c.camera = *cam;
        out.push_back(c);
      }
    }
  }
  return out;
}

std::vector<std::vector<CandidateView>> ComputeCandidateViews(
    const PlacementSpec& spec, const std::vector<PlacementPlay>& plays,
    const std::vector<PlacementCandidate>& candidates, int threads,
    const std::function<void(int, int)>& progress) {
  const int num_plays = static_cast<int>(plays.size());
  std::vector<std::vector<CandidateView>> views(num_plays,
                                                std::vector<CandidateView>(candidates.size()));
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  ParallelRunner runner(threads);
  runner.For(0, num_plays, [&](int begin, int end) {
    for (int p = begin; p < end; ++p) {
      const PlacementPlay& pp = plays[p];
      const Scene scene = ParseScene(pp.scene, pp.source);
      const Play play(scene);
      const StadiumRenderer renderer(scene.stadium, scene.render, scene.seed);
      const double ball_r = scene.flight.ball_radius_m;
      const std::vector<MovingSphere> spheres = PlaySpheres(play, ball_r);
      const std::vector<MovingBody> bodies = PlayBodies(play);
      const auto crossing = play.pitch_flight().TimeAtY(kPitchFxPlateY);
      const double t_mid = 0.5 * (pp.release_time_s + crossing.value_or(pp.flight_end_s));
      const double tau_ref = pp.linearization.t0_s;
      for (size_t m = 0; m < spec.cameras.size(); ++m) {
        std::vector<int> index;
        std::vector<Camera> cams;
        for (const PlacementCandidate& c : candidates) {
          if (c.model != static_cast<int>(m)) continue;
          index.push_back(c.index);
          cams.push_back(c.camera);
        }
        if (cams.empty()) continue;
        const Camera& timing = cams[0];
        std::vector<double> best_mid(cams.size(), kInf);
        std::vector<double> diameter(cams.size(), 0), motion(cams.size(), 0), blur(cams.size(), 0),
            sigma(cams.size(), 0);
        for (auto& i : index) {
          views[p][i].first_visible_s = kNaN;
          views[p][i].last_visible_s = kNaN;
        }
        // The flight: frames exposed wholly between release and the catch.
        for (int f : FramesBetween(timing, pp.release_time_s + 0.5 * timing.shutter_s,
                                   pp.flight_end_s - 0.5 * timing.shutter_s, 1)) {
          const double t_open = timing.FrameOpenTime(f), t_close = t_open + timing.shutter_s;
          const double t = timing.FrameMidTime(f);
          const Eigen::Vector3d ball = play.BallAt(t);
          const auto vis =
              renderer.PointsVisibleFromCameras(cams, f, t, {ball}, {ball_r}, spheres, bodies);
          const double tau = t - tau_ref;
          Eigen::Matrix<double, 3, 9> dp = Eigen::Matrix<double, 3, 9>::Zero();
          dp.block<3, 3>(0, 0).setIdentity();
          dp.block<3, 3>(0, 3) = tau * Eigen::Matrix3d::Identity();
          dp.block<3, 3>(0, 6) = 0.5 * tau * tau * Eigen::Matrix3d::Identity();
          for (size_t c = 0; c < cams.size(); ++c) {
            CandidateView& v = views[p][index[c]];
            ++v.flight_frames;
            if (!vis[c][0].visible()) continue;
            const Camera& cam = cams[c];
            const auto px = cam.ProjectToPixel(ball);
            const auto open_px = cam.ProjectToPixel(play.BallAt(t_open));
            const auto close_px = cam.ProjectToPixel(play.BallAt(t_close));
            const auto next_px = cam.ProjectToPixel(play.BallAt(t + 1.0 / cam.fps));
            const auto jac = PixelJacobian(cam, ball);
            if (!px || !open_px || !close_px || !next_px || !jac) continue;
            const double depth = (cam.cam_from_world * ball).z();
            const double radius_px = ball_r * cam.fx / depth;
            const double blur_px = (*close_px - *open_px).norm();
            const auto e = spec.detection_errors.Lookup(radius_px, blur_px);
            const double s = std::max(e.sigma_px, kMinSigmaPx);
            const Eigen::Matrix<double, 2, 9> j = *jac * dp;
            v.information += e.detect_share / (s * s) * (j.transpose() * j);
            v.expected_detections += e.detect_share;
            ++v.visible_frames;
            if (!(v.first_visible_s <= t)) v.first_visible_s = t;
            v.last_visible_s = t;
            diameter[c] += 2 * radius_px;
            motion[c] += (*next_px - *px).norm();
            blur[c] += blur_px;
            sigma[c] += s;
            if (std::abs(t - t_mid) < best_mid[c]) {
              best_mid[c] = std::abs(t - t_mid);
              v.mid_flight_ray = (ball - cam.CenterInWorld()).normalized();
            }
          }
        }
        for (size_t c = 0; c < cams.size(); ++c) {
          CandidateView& v = views[p][index[c]];
          if (v.visible_frames > 0) {
            v.mean_diameter_px = diameter[c] / v.visible_frames;
            v.mean_motion_px = motion[c] / v.visible_frames;
            v.mean_blur_px = blur[c] / v.visible_frames;
            v.mean_sigma_px = sigma[c] / v.visible_frames;
          }
        }
        // Player coverage, sampled at about kCoverageRateHz.
        const int step = std::max(1, static_cast<int>(std::lround(timing.fps / kCoverageRateHz)));
        const auto first_move = play.EventTime("pitcher_first_movement");
        const PlayPerson* pitcher = PersonWithRole(play, "pitcher");
        const PlayPerson* batter = PersonWithRole(play, "batter");
        auto cover = [&](const PlayPerson* person, double t0, double t1,
                         double CandidateView::*field) {
          if (!person || !(t1 > t0)) return;
          const double duration = scene.duration_s;
          std::vector<double> sums(cams.size(), 0.0);
          int n = 0;
          for (int f : FramesBetween(timing, std::max(0.0, t0),
                                     std::min(t1, duration - timing.shutter_s), step)) {
            AddCoverage(renderer, cams, f, *person, spheres, bodies, &sums);
            ++n;
          }
          if (n == 0) return;
          for (size_t c = 0; c < cams.size(); ++c) views[p][index[c]].*field = sums[c] / n;
        };
        cover(pitcher, first_move.value_or(pp.release_time_s - 1.0), pp.release_time_s,
              &CandidateView::pitcher_coverage);
        cover(batter, pp.release_time_s, crossing.value_or(pp.flight_end_s) + 0.3,
              &CandidateView::batter_coverage);
      }
      const int finished = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(finished, num_plays);
      }
    }
  });
  return views;
}

LayoutPredictor::LayoutPredictor(const PlacementSpec& spec, const std::vector<PlacementPlay>& plays,
                                 const std::vector<std::vector<CandidateView>>& views)
    : spec_(spec), plays_(plays), views_(views) {}

double LayoutPredictor::ModelBias(int play, double t_first, double t_last) const {
  const auto key = std::make_tuple(play, std::lround(t_first * 1e4), std::lround(t_last * 1e4));
  {
    std::lock_guard<std::mutex> lock(bias_mutex_);
    const auto it = bias_cache_.find(key);
    if (it != bias_cache_.end()) return it->second;
  }
  const PlacementPlay& pp = plays_[play];
  std::vector<double> ts;
  std::vector<Eigen::Vector3d> ps;
  for (size_t k = 0; k < pp.path_times_s.size(); ++k) {
    if (pp.path_times_s[k] >= t_first && pp.path_times_s[k] <= t_last) {
      ts.push_back(pp.path_times_s[k]);
      ps.push_back(pp.path_m[k]);
    }
  }
  double bias = 0;
  if (ts.size() >= 3) {
    const PitchFx9 fit = FitPitchFxToPositions(ts, ps);
    bias = SpeedAtY(fit, PitchFxFitOptions{}.release_y_m) - pp.true_release_speed_mps;
    if (!std::isfinite(bias)) bias = 0;
  }
  std::lock_guard<std::mutex> lock(bias_mutex_);
  bias_cache_[key] = bias;
  return bias;
}

LayoutPrediction LayoutPredictor::Predict(const std::vector<int>& layout) const {
  LayoutPrediction out;
  out.candidates = layout;
  int fitted = 0;
  double speed_sq = 0, sd_sq = 0, bias_sq = 0, plate_sq = 0, angle = 0, pitcher = 0, batter = 0;
  for (size_t p = 0; p < plays_.size(); ++p) {
    const std::vector<CandidateView>& v = views_[p];
    double best_pitcher = 0, best_batter = 0;
    for (int c : layout) {
      best_pitcher = std::max(best_pitcher, v[c].pitcher_coverage);
      best_batter = std::max(best_batter, v[c].batter_coverage);
    }
    pitcher += best_pitcher;
    batter += best_batter;
    bool fits = true;
    Matrix9d info = Matrix9d::Zero();
    double t_first = kInf, t_last = -kInf;
    for (int c : layout) {
      if (v[c].expected_detections < spec_.min_detections) fits = false;
      info += v[c].information;
      if (v[c].visible_frames > 0) {
        t_first = std::min(t_first, v[c].first_visible_s);
        t_last = std::max(t_last, v[c].last_visible_s);
      }
    }
    if (!fits) continue;
    const Eigen::LDLT<Matrix9d> ldlt(info);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
        ldlt.vectorD().minCoeff() <= 1e-12 * std::max(1.0, ldlt.vectorD().maxCoeff())) {
      continue;
    }
    const Matrix9d cov = ldlt.solve(Matrix9d::Identity());
    const PlacementPlay& pp = plays_[p];
    const double sd = MpsToMph(std::sqrt(
        std::max(0.0, (pp.d_release_speed * cov * pp.d_release_speed.transpose())(0, 0))));
    const double bias = MpsToMph(ModelBias(static_cast<int>(p), t_first, t_last));
    const Eigen::Matrix2d plate_cov = pp.d_plate * cov * pp.d_plate.transpose();
    ++fitted;
    sd_sq += sd * sd;
    bias_sq += bias * bias;
    speed_sq += sd * sd + bias * bias;
    plate_sq += plate_cov.trace() / (kMetersPerInch * kMetersPerInch);
    double widest = 0;
    for (size_t a = 0; a < layout.size(); ++a) {
      for (size_t b = a + 1; b < layout.size(); ++b) {
        const Eigen::Vector3d& ra = v[layout[a]].mid_flight_ray;
        const Eigen::Vector3d& rb = v[layout[b]].mid_flight_ray;
        if (ra.isZero() || rb.isZero()) continue;
        widest = std::max(widest, std::acos(std::clamp(ra.dot(rb), -1.0, 1.0)) * 180 / kPi);
      }
    }
    angle += widest;
  }
  const double n = static_cast<double>(plays_.size());
  out.fit_share = fitted / n;
  out.pitcher_coverage = pitcher / n;
  out.batter_coverage = batter / n;
  if (fitted > 0) {
    out.release_speed_rms_mph = std::sqrt(speed_sq / fitted);
    out.release_speed_sd_mph = std::sqrt(sd_sq / fitted);
    out.release_speed_bias_rms_mph = std::sqrt(bias_sq / fitted);
    out.plate_rms_in = std::sqrt(plate_sq / fitted);
    out.triangulation_angle_deg = angle / fitted;
  } else {
    out.release_speed_rms_mph = out.release_speed_sd_mph = out.release_speed_bias_rms_mph =
        out.plate_rms_in = kInf;
  }
  out.feasible = fitted > 0 && out.fit_share >= spec_.min_fit_share &&
                 out.pitcher_coverage >= spec_.min_pitcher_coverage &&
                 out.batter_coverage >= spec_.min_batter_coverage;
  const double metric = spec_.objective == PlacementObjective::kReleaseSpeed
                            ? out.release_speed_rms_mph
                            : out.plate_rms_in;
  out.objective = out.feasible ? metric : kInf;
  return out;
}

nlohmann::json LayoutPrediction::ToJson() const {
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  return {{"candidates", candidates},
          {"feasible", feasible},
          {"fit_share", fit_share},
          {"release_speed_rms_mph", num(release_speed_rms_mph)},
          {"release_speed_sd_mph", num(release_speed_sd_mph)},
          {"release_speed_bias_rms_mph", num(release_speed_bias_rms_mph)},
          {"plate_rms_in", num(plate_rms_in)},
          {"triangulation_angle_deg", num(triangulation_angle_deg)},
          {"pitcher_coverage", pitcher_coverage},
          {"batter_coverage", batter_coverage},
          {"objective", num(objective)}};
}

}  // namespace lego
