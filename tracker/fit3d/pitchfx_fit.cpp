#include "tracker/fit3d/pitchfx_fit.h"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "tracker/ball/plane_speed.h"
#include "tracker/core/input_error.h"
#include "tracker/core/units.h"
#include "tracker/fit3d/camera_projection.h"
#include "tracker/fit3d/fit_support.h"
#include "tracker/fit3d/triangulation.h"

namespace lego {
namespace {

// Why a converged fit is no pitch ("" when it is plausible).
std::string ImplausibleFitReason(const PitchFxFitResult& r, const std::vector<int>& outliers,
                                 const PitchFxFitOptions& o) {
  const double mph = MpsToMph(r.release_speed_mps);
  if (!(mph >= o.min_release_speed_mph && mph <= o.max_release_speed_mph)) {
    return fmt::format(
        "implausible fit: release speed {:.1f} mph outside [{:.0f}, {:.0f}] "
        "(fit.min_release_speed_mph, fit.max_release_speed_mph)",
        mph, o.min_release_speed_mph, o.max_release_speed_mph);
  }
  for (size_t b = 0; b < outliers.size(); ++b) {
    const int n = r.observations_per_block[b];
    if (n > 0 && outliers[b] > o.max_outlier_share * n) {
      return fmt::format(
          "implausible fit: {} of block {}'s {} observations are outliers (over {:.1f} px), more "
          "than fit.max_outlier_share {:.2f}",
          outliers[b], b, n, 3 * o.huber_px, o.max_outlier_share);
    }
  }
  const Eigen::Vector3d at_release = r.pitchfx.PositionAt(r.release_time_s);
  if (!(std::abs(at_release.x()) <= o.max_release_side_m)) {
    return fmt::format(
        "implausible fit: release {:.2f} m beside the plate's centre line, beyond "
        "fit.max_release_side_m {:.2f}",
        at_release.x(), o.max_release_side_m);
  }
  if (!(at_release.z() >= o.min_release_height_m && at_release.z() <= o.max_release_height_m)) {
    return fmt::format(
        "implausible fit: release height {:.2f} m outside [{:.2f}, {:.2f}] "
        "(fit.min_release_height_m, fit.max_release_height_m)",
        at_release.z(), o.min_release_height_m, o.max_release_height_m);
  }
  return "";
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Pixel residual of the polynomial trajectory c (p, v, a at t_ref) at time
// offset tau through one camera, distortion included; with a second parameter
// block, that block's clock correction is added to tau.
class ReprojectionCost {
 public:
  ReprojectionCost(const Camera& camera, double tau, const Eigen::Vector2d& pixel)
      : projection_(camera), tau_(tau), pixel_(pixel) {}

  template <typename T>
  bool operator()(const T* const c, T* residual) const {
    return Residual(c, T(tau_), residual);
  }
  template <typename T>
  bool operator()(const T* const c, const T* const clock, T* residual) const {
    return Residual(c, T(tau_) + clock[0], residual);
  }

 private:
  template <typename T>
  bool Residual(const T* const c, const T& tau, T* residual) const {
    T p[3];
    for (int k = 0; k < 3; ++k) p[k] = c[k] + c[3 + k] * tau + 0.5 * c[6 + k] * tau * tau;
    T pixel[2];
    if (!projection_(p, pixel)) return false;
    residual[0] = pixel[0] - pixel_.x();
    residual[1] = pixel[1] - pixel_.y();
    return true;
  }

  CameraProjection projection_;
  double tau_;
  Eigen::Vector2d pixel_;
};

// Observations of each block, sorted by time.
std::vector<std::vector<BlockObservation>> ByBlock(
    const std::vector<BlockObservation>& observations, size_t num_blocks) {
  std::vector<std::vector<BlockObservation>> by_block(num_blocks);
  for (const BlockObservation& o : observations) by_block[o.block].push_back(o);
  for (auto& list : by_block) {
    std::stable_sort(
        list.begin(), list.end(),
        [](const BlockObservation& a, const BlockObservation& b) { return a.time_s < b.time_s; });
  }
  return by_block;
}

// Pixel of a time-sorted track linearly interpolated at t between the two
// observations bracketing it, if they are at most max_gap_s apart.
std::optional<Eigen::Vector2d> InterpolatePixel(const std::vector<BlockObservation>& track,
                                                double t, double max_gap_s) {
  const auto upper =
      std::lower_bound(track.begin(), track.end(), t,
                       [](const BlockObservation& o, double time) { return o.time_s < time; });
  if (upper == track.end()) return std::nullopt;
  if (upper->time_s == t) return upper->pixel;
  if (upper == track.begin()) return std::nullopt;
  const BlockObservation& hi = *upper;
  const BlockObservation& lo = *(upper - 1);
  const double gap = hi.time_s - lo.time_s;
  if (!(gap > 0) || gap > max_gap_s) return std::nullopt;
  const double w = (t - lo.time_s) / gap;
  return ((1 - w) * lo.pixel + w * hi.pixel).eval();
}

// Least-squares fit with up to two rounds of trimming points whose distance to
// the fit exceeds max(5 x median distance, 5 cm). nullopt when fewer than 3
// points at distinct times remain.
std::optional<PitchFx9> RobustPositionFit(std::vector<double> times,
                                          std::vector<Eigen::Vector3d> points, double y0,
                                          int* used) {
  std::optional<PitchFx9> fit;
  for (int round = 0; round < 3; ++round) {
    try {
      fit = FitPitchFxToPositions(times, points, y0);
    } catch (const InputError&) {
      return fit;  // too few points left: keep the previous round's fit
    }
    *used = static_cast<int>(points.size());
    if (round == 2) break;
    std::vector<double> dist(points.size());
    for (size_t i = 0; i < points.size(); ++i)
      dist[i] = (fit->PositionAt(times[i]) - points[i]).norm();
    std::vector<double> sorted = dist;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit = std::max(5 * sorted[sorted.size() / 2], 0.05);
    std::vector<double> kept_t;
    std::vector<Eigen::Vector3d> kept_p;
    for (size_t i = 0; i < points.size(); ++i) {
      if (dist[i] <= limit) {
        kept_t.push_back(times[i]);
        kept_p.push_back(points[i]);
      }
    }
    if (kept_t.size() == times.size()) break;
    times.swap(kept_t);
    points.swap(kept_p);
  }
  return fit;
}

}  // namespace

void PitchFxFitOptions::Check() const {
  if (!(std::isfinite(huber_px) && huber_px > 0)) {
    throw InputError("PitchFxFitOptions.huber_px", "must be finite and > 0");
  }
  if (max_iterations < 1) throw InputError("PitchFxFitOptions.max_iterations", "must be >= 1");
  if (min_blocks < 1) throw InputError("PitchFxFitOptions.min_blocks", "must be >= 1");
  if (!(clock_search_frames >= 0 && clock_search_frames <= 100)) {
    throw InputError("PitchFxFitOptions.clock_search_frames", "must lie in [0, 100]");
  }
  if (!std::isfinite(y0_m)) throw InputError("PitchFxFitOptions.y0_m", "must be finite");
  if (!std::isfinite(release_y_m)) {
    throw InputError("PitchFxFitOptions.release_y_m", "must be finite");
  }
  if (!(std::isfinite(max_pair_gap_s) && max_pair_gap_s > 0)) {
    throw InputError("PitchFxFitOptions.max_pair_gap_s", "must be finite and > 0");
  }
  if (!(min_triangulation_angle_deg >= 0 && min_triangulation_angle_deg < 90)) {
    throw InputError("PitchFxFitOptions.min_triangulation_angle_deg", "must lie in [0, 90)");
  }
  if (!(min_release_speed_mph > 0 && min_release_speed_mph < max_release_speed_mph &&
        std::isfinite(max_release_speed_mph))) {
    throw InputError("PitchFxFitOptions.min_release_speed_mph",
                     "must be > 0 and below a finite max_release_speed_mph");
  }
  if (!(max_outlier_share > 0 && max_outlier_share <= 1)) {
    throw InputError("PitchFxFitOptions.max_outlier_share", "must lie in (0, 1]");
  }
  if (!(std::isfinite(max_release_side_m) && max_release_side_m > 0)) {
    throw InputError("PitchFxFitOptions.max_release_side_m", "must be finite and > 0");
  }
  if (!(std::isfinite(min_release_height_m) && std::isfinite(max_release_height_m) &&
        min_release_height_m < max_release_height_m)) {
    throw InputError("PitchFxFitOptions.min_release_height_m",
                     "must be finite and below a finite max_release_height_m");
  }
}

const char* PitchFxInitialSourceName(PitchFxInitialSource source) {
  switch (source) {
    case PitchFxInitialSource::kGiven:
      return "given";
    case PitchFxInitialSource::kTriangulation:
      return "triangulation";
    case PitchFxInitialSource::kPlane:
      return "plane";
  }
  return "unknown";
}

std::optional<PitchFxInitialGuess> InitialPitchFxGuess(
    const std::vector<BlockObservation>& observations, const std::vector<Camera>& cameras,
    const PitchFxFitOptions& options) {
  options.Check();
  CheckBlockObservations(observations, cameras);
  const auto by_block = ByBlock(observations, cameras.size());
  TriangulationOptions tri_options;
  tri_options.min_angle_deg = options.min_triangulation_angle_deg;

  std::vector<double> times;
  std::vector<Eigen::Vector3d> points;
  for (size_t a = 0; a < cameras.size(); ++a) {
    for (size_t b = a + 1; b < cameras.size(); ++b) {
      for (const BlockObservation& oa : by_block[a]) {
        const std::optional<Eigen::Vector2d> pb =
            InterpolatePixel(by_block[b], oa.time_s, options.max_pair_gap_s);
        if (!pb) continue;
        const TriangulatedPoint tp = TriangulateRays(
            {cameras[a].RayThroughPixel(oa.pixel), cameras[b].RayThroughPixel(*pb)}, tri_options);
        if (!tp.ok || tp.near_parallel || !tp.in_front) continue;
        times.push_back(oa.time_s);
        points.push_back(tp.point_m);
      }
    }
  }
  PitchFxInitialGuess guess;
  int used = 0;
  std::optional<PitchFx9> fit;
  if (times.size() >= 3) fit = RobustPositionFit(times, points, options.y0_m, &used);
  if (fit) {
    guess.source = PitchFxInitialSource::kTriangulation;
  } else {
    // One usable block: the paper's vertical plane through the plate and the mound.
    times.clear();
    points.clear();
    const Eigen::Vector3d normal = PlaneSpeedNormal(PlaneSpeedOptions{});
    for (const BlockObservation& o : observations) {
      const Ray3d ray = cameras[o.block].RayThroughPixel(o.pixel);
      const double denom = normal.dot(ray.direction);
      if (std::abs(denom) < 1e-12) continue;
      const double s = -normal.dot(ray.origin) / denom;
      if (!(s > 0)) continue;
      times.push_back(o.time_s);
      points.push_back(ray.origin + s * ray.direction);
    }
    if (times.size() >= 3) fit = RobustPositionFit(times, points, options.y0_m, &used);
    if (!fit) return std::nullopt;
    guess.source = PitchFxInitialSource::kPlane;
  }
  guess.pitchfx = *fit;
  guess.points = used;
  return guess;
}

namespace {

// result->initial: the given guess (refused unless finite) or one from the
// observations; false (with result->reason) when there is none.
bool ChooseInitialGuess(const std::vector<BlockObservation>& observations,
                        const std::vector<Camera>& cameras, const PitchFxFitOptions& options,
                        const std::optional<PitchFx9>& initial_guess, PitchFxFitResult* result) {
  if (initial_guess) {
    if (!initial_guess->p0_m.allFinite() || !initial_guess->v0_m_s.allFinite() ||
        !initial_guess->a_m_s2.allFinite() || !std::isfinite(initial_guess->t0_s)) {
      throw InputError("FitPitchFx: initial_guess", "must be finite");
    }
    result->initial.pitchfx = *initial_guess;
    result->initial.source = PitchFxInitialSource::kGiven;
    return true;
  }
  const std::optional<PitchFxInitialGuess> guess =
      InitialPitchFxGuess(observations, cameras, options);
  if (!guess) {
    result->reason = "no initial guess: fewer than 3 triangulated or plane points";
    return false;
  }
  result->initial = *guess;
  return true;
}

// The robust loss of options.loss; null for squared residuals.
ceres::LossFunction* MakeLoss(const PitchFxFitOptions& options) {
  switch (options.loss) {
    case PitchFxLoss::kSquared:
      return nullptr;
    case PitchFxLoss::kHuber:
      return new ceres::HuberLoss(options.huber_px);
    case PitchFxLoss::kCauchy:
      return new ceres::CauchyLoss(options.huber_px);
  }
  return nullptr;
}

// One reprojection residual on the nine coefficients `c` per observation in
// front of its camera at the start; returns those observations.
std::vector<const BlockObservation*> AddReprojectionResiduals(
    const std::vector<BlockObservation>& observations, const std::vector<Camera>& cameras,
    const PitchFxFitOptions& options, const PitchFx9& start, double t_ref, double* c,
    ceres::Problem* problem) {
  std::vector<const BlockObservation*> used;
  for (const BlockObservation& o : observations) {
    if (!cameras[o.block].ProjectToPixel(start.PositionAt(o.time_s))) continue;  // behind
    auto* cost = new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 9>(
        new ReprojectionCost(cameras[o.block], o.time_s - t_ref, o.pixel));
    problem->AddResidualBlock(cost, MakeLoss(options), c);
    used.push_back(&o);
  }
  return used;
}

// Residual statistics per block at the fit: observations, RMS, outliers
// (also counted per block in `outliers_per_block`). Returns the earliest
// observation time.
double AddResidualStatistics(const std::vector<const BlockObservation*>& used,
                             const std::vector<Camera>& cameras, const PitchFxFitOptions& options,
                             std::vector<int>* outliers_per_block, PitchFxFitResult* result) {
  std::vector<double> sum_sq(cameras.size(), 0.0);
  double first_time = std::numeric_limits<double>::infinity();
  for (const BlockObservation* o : used) {
    first_time = std::min(first_time, o->time_s);
    const std::optional<Eigen::Vector2d> px =
        cameras[o->block].ProjectToPixel(result->pitchfx.PositionAt(o->time_s));
    const double err = px ? (*px - o->pixel).norm() : std::numeric_limits<double>::infinity();
    sum_sq[o->block] += err * err;
    ++result->observations_per_block[o->block];
    if (err > 3 * options.huber_px) {
      ++result->outliers;
      ++(*outliers_per_block)[o->block];
    }
  }
  for (size_t b = 0; b < cameras.size(); ++b) {
    if (result->observations_per_block[b] > 0) {
      result->rms_px[b] = std::sqrt(sum_sq[b] / result->observations_per_block[b]);
    }
  }
  return first_time;
}

// The release: given, where the fit crosses release_y_m, or the first
// observation; and the speed there.
void SetRelease(std::optional<double> release_time_s, double first_time,
                const PitchFxFitOptions& options, PitchFxFitResult* result) {
  if (release_time_s) {
    result->release_time_s = *release_time_s;
    result->release_method = "given";
  } else if (const std::optional<double> t = result->pitchfx.TimeAtY(options.release_y_m)) {
    result->release_time_s = *t;
    result->release_method = "release_y";
  } else {
    result->release_time_s = first_time;
    result->release_method = "first_observation";
  }
  result->release_speed_mps = result->pitchfx.VelocityAt(result->release_time_s).norm();
}

}  // namespace

namespace {

// Covariance of the nine coefficients c (p, v, a at t_ref) at the solution,
// scaled by the residuals' own variance, mapped to (p0, v0, a) at t0 with t0
// held fixed. Zero when Ceres cannot compute it (rank-deficient problem).
Eigen::Matrix<double, 9, 9> TrajectoryCovariance(ceres::Problem* problem, const double* c,
                                                 double t_ref, double t0, double final_cost,
                                                 int residuals) {
  const auto at_ref = ScaledCovariances(problem, {{c, 9}}, final_cost, residuals, 9);
  if (!at_ref) return Eigen::Matrix<double, 9, 9>::Zero();
  const double d = t0 - t_ref;
  Eigen::Matrix<double, 9, 9> map = Eigen::Matrix<double, 9, 9>::Identity();
  map.block<3, 3>(0, 3) = d * Eigen::Matrix3d::Identity();
  map.block<3, 3>(0, 6) = 0.5 * d * d * Eigen::Matrix3d::Identity();
  map.block<3, 3>(3, 6) = d * Eigen::Matrix3d::Identity();
  return map * (*at_ref)[0] * map.transpose();
}

// The fit with every block's clock as given (observation times as they are).
PitchFxFitResult FitWithFixedClocks(const std::vector<BlockObservation>& observations,
                                    const std::vector<Camera>& cameras,
                                    const PitchFxFitOptions& options,
                                    std::optional<double> release_time_s,
                                    const std::optional<PitchFx9>& initial_guess) {
  PitchFxFitResult result;
  result.rms_px.assign(cameras.size(), kNaN);
  result.observations_per_block.assign(cameras.size(), 0);
  result.clock_offsets.assign(cameras.size(), ClockOffsetEstimate{});
  result.release_time_s = kNaN;
  result.release_speed_mps = kNaN;
  if (observations.size() < 5) {
    result.reason =
        fmt::format("need at least 5 observations for 9 parameters, got {}", observations.size());
    return result;
  }
  if (!ChooseInitialGuess(observations, cameras, options, initial_guess, &result)) return result;

  const double t_ref = MeanObservationTime(observations);
  const PitchFx9& start = result.initial.pitchfx;
  double c[9];
  Eigen::Map<Eigen::Vector3d> c_p(c), c_v(c + 3), c_a(c + 6);
  c_p = start.PositionAt(t_ref);
  c_v = start.VelocityAt(t_ref);
  c_a = start.a_m_s2;

  ceres::Problem problem;
  const std::vector<const BlockObservation*> used =
      AddReprojectionResiduals(observations, cameras, options, start, t_ref, c, &problem);
  if (used.size() < 5) {
    result.reason = "fewer than 5 observations in front of their cameras at the initial guess";
    return result;
  }

  const ceres::Solver::Summary summary = SolveQuietly(&problem, options.max_iterations);
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.final_cost = summary.final_cost;
  if (!summary.IsSolutionUsable()) {
    result.reason = "Ceres: " + summary.message;
    return result;
  }

  PitchFx9 fit;
  fit.t0_s = t_ref;
  fit.p0_m = c_p;
  fit.v0_m_s = c_v;
  fit.a_m_s2 = c_a;
  const std::optional<PitchFx9> at_y0 = fit.ReferencedAtY(options.y0_m);
  if (!at_y0) {
    result.pitchfx = fit;
    result.reason = fmt::format("the fitted trajectory never reaches y0 = {:f} m", options.y0_m);
    return result;
  }
  result.pitchfx = *at_y0;
  if (options.compute_covariance) {
    result.covariance = TrajectoryCovariance(&problem, c, t_ref, at_y0->t0_s, summary.final_cost,
                                             2 * static_cast<int>(used.size()));
  }

  std::vector<int> outliers_per_block(cameras.size(), 0);
  const double first_time =
      AddResidualStatistics(used, cameras, options, &outliers_per_block, &result);
  SetRelease(release_time_s, first_time, options, &result);
  result.reason = ImplausibleFitReason(result, outliers_per_block, options);
  result.ok = result.reason.empty();
  return result;
}

// The observations with block b's times moved by corrections[b].
std::vector<BlockObservation> WithClockCorrections(
    const std::vector<BlockObservation>& observations, const std::vector<double>& corrections) {
  std::vector<BlockObservation> shifted = observations;
  for (BlockObservation& o : shifted) o.time_s += corrections[o.block];
  return shifted;
}

// The block whose clock the others are measured against: the first with
// observations and a known offset, else the first with observations; and
// the blocks with observations whose offset is to be estimated.
int ClockReference(const std::vector<BlockObservation>& observations,
                   const std::vector<Camera>& cameras, std::vector<int>* unknown) {
  std::vector<bool> observed(cameras.size(), false);
  for (const BlockObservation& o : observations) observed[o.block] = true;
  int reference = -1;
  for (size_t b = 0; b < cameras.size() && reference < 0; ++b) {
    if (observed[b] && cameras[b].clock_offset_known) reference = static_cast<int>(b);
  }
  for (size_t b = 0; b < cameras.size() && reference < 0; ++b) {
    if (observed[b]) reference = static_cast<int>(b);
  }
  for (size_t b = 0; b < cameras.size(); ++b) {
    if (observed[b] && !cameras[b].clock_offset_known && static_cast<int>(b) != reference) {
      unknown->push_back(static_cast<int>(b));
    }
  }
  return reference;
}

// Cost per observation of the fixed-clock fit of the reference block and
// block b with b's times moved by `shift` (infinite when there is no fit).
double PairCostAtShift(const std::vector<BlockObservation>& observations,
                       const std::vector<Camera>& cameras, const PitchFxFitOptions& options,
                       int reference, int b, double shift) {
  std::vector<BlockObservation> pair;
  for (const BlockObservation& o : observations) {
    if (o.block == reference) pair.push_back(o);
    if (o.block == b) pair.push_back({o.block, o.time_s + shift, o.pixel});
  }
  PitchFxFitOptions quick = options;
  quick.compute_covariance = false;
  const PitchFxFitResult fit = FitWithFixedClocks(pair, cameras, quick, std::nullopt, std::nullopt);
  int used = 0;
  for (int n : fit.observations_per_block) used += n;
  if (used < 5 || !std::isfinite(fit.final_cost)) {
    return std::numeric_limits<double>::infinity();
  }
  return fit.final_cost / used;
}

// The coarse clock search of block b: whole frames of b in
// [-clock_search_frames, +clock_search_frames] around its given offset, each
// fitted with the reference block alone; the best frame, refined by the
// parabola through it and its neighbours (so the joint fit starts within a
// fraction of a frame and cannot lock onto a wrong frame).
ClockOffsetEstimate CoarseClockSearch(const std::vector<BlockObservation>& observations,
                                      const std::vector<Camera>& cameras,
                                      const PitchFxFitOptions& options, int reference, int b) {
  const double frame_s = 1.0 / cameras[b].fps;
  const int n = options.clock_search_frames;
  std::vector<double> cost(2 * n + 1);
  for (int k = -n; k <= n; ++k) {
    cost[k + n] = PairCostAtShift(observations, cameras, options, reference, b, k * frame_s);
  }
  const int best = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
  ClockOffsetEstimate estimate;
  estimate.estimated = true;
  estimate.coarse_frames = best - n;
  double vertex = 0;
  if (best > 0 && best < 2 * n && std::isfinite(cost[best - 1]) && std::isfinite(cost[best + 1])) {
    const double curvature = cost[best - 1] - 2 * cost[best] + cost[best + 1];
    if (curvature > 0)
      vertex = std::clamp(0.5 * (cost[best - 1] - cost[best + 1]) / curvature, -0.5, 0.5);
  }
  estimate.correction_s = (estimate.coarse_frames + vertex) * frame_s;
  return estimate;
}

// The joint fit of the trajectory and the clock corrections of `unknown`
// (starting at `estimates`), which it refines in place with their standard
// deviations. False when the start has no usable fit.
bool RefineClocksJointly(const std::vector<BlockObservation>& observations,
                         const std::vector<Camera>& cameras, const PitchFxFitOptions& options,
                         const std::vector<int>& unknown,
                         std::vector<ClockOffsetEstimate>* estimates) {
  std::vector<double> corrections(cameras.size(), 0.0);
  for (int b : unknown) corrections[b] = (*estimates)[b].correction_s;
  PitchFxFitOptions quick = options;
  quick.compute_covariance = false;
  const PitchFxFitResult start = FitWithFixedClocks(WithClockCorrections(observations, corrections),
                                                    cameras, quick, std::nullopt, std::nullopt);
  // No trajectory at all (no initial guess, or Ceres failed at the start).
  if (!(start.pitchfx.v0_m_s.squaredNorm() > 0) || !start.pitchfx.p0_m.allFinite()) return false;
  const double t_ref = MeanObservationTime(observations);
  double c[9];
  Eigen::Map<Eigen::Vector3d>{c} = start.pitchfx.PositionAt(t_ref);
  Eigen::Map<Eigen::Vector3d>{c + 3} = start.pitchfx.VelocityAt(t_ref);
  Eigen::Map<Eigen::Vector3d>{c + 6} = start.pitchfx.a_m_s2;
  ceres::Problem problem;
  int residuals = 0;
  for (const BlockObservation& o : observations) {
    if (!cameras[o.block].ProjectToPixel(
            start.pitchfx.PositionAt(o.time_s + corrections[o.block]))) {
      continue;
    }
    auto* functor = new ReprojectionCost(cameras[o.block], o.time_s - t_ref, o.pixel);
    if (std::find(unknown.begin(), unknown.end(), o.block) != unknown.end()) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 9, 1>(functor),
                               MakeLoss(options), c, &corrections[o.block]);
    } else {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 9>(functor),
                               MakeLoss(options), c);
    }
    residuals += 2;
  }
  const ceres::Solver::Summary summary = SolveQuietly(&problem, options.max_iterations);
  if (!summary.IsSolutionUsable()) return false;
  std::vector<CovarianceBlock> blocks;
  for (int b : unknown) {
    if (problem.HasParameterBlock(&corrections[b])) blocks.push_back({&corrections[b], 1});
  }
  const auto covariances = ScaledCovariances(&problem, blocks, summary.final_cost, residuals,
                                             9 + static_cast<int>(unknown.size()));
  for (int b : unknown) {
    ClockOffsetEstimate& e = (*estimates)[b];
    e.correction_s = corrections[b];
    e.sd_s = kNaN;
    for (size_t i = 0; covariances && i < blocks.size(); ++i) {
      if (blocks[i].values == &corrections[b]) e.sd_s = std::sqrt((*covariances)[i](0, 0));
    }
  }
  return true;
}

}  // namespace

PitchFxFitResult FitPitchFx(const std::vector<BlockObservation>& observations,
                            const std::vector<Camera>& cameras, const PitchFxFitOptions& options,
                            std::optional<double> release_time_s,
                            const std::optional<PitchFx9>& initial_guess) {
  options.Check();
  CheckBlockObservations(observations, cameras);
  if (release_time_s && !std::isfinite(*release_time_s)) {
    throw InputError("FitPitchFx: release_time_s", "must be finite");
  }
  std::vector<int> unknown;
  const int reference = ClockReference(observations, cameras, &unknown);
  if (unknown.empty()) {
    PitchFxFitResult result =
        FitWithFixedClocks(observations, cameras, options, release_time_s, initial_guess);
    result.clock_reference = reference;
    return result;
  }
  std::vector<ClockOffsetEstimate> estimates(cameras.size());
  for (int b : unknown) {
    estimates[b] = CoarseClockSearch(observations, cameras, options, reference, b);
  }
  const bool refined = RefineClocksJointly(observations, cameras, options, unknown, &estimates);
  std::vector<double> corrections(cameras.size(), 0.0);
  for (int b : unknown) corrections[b] = estimates[b].correction_s;
  PitchFxFitResult result = FitWithFixedClocks(WithClockCorrections(observations, corrections),
                                               cameras, options, release_time_s, initial_guess);
  result.clock_offsets = estimates;
  result.clock_reference = reference;
  if (!refined && result.ok) {
    result.ok = false;
    result.reason = "the joint fit of the trajectory and the clock offsets failed";
  }
  // The best whole frame at the edge of the search: the true offset may lie
  // beyond it, and the fit is then not to be trusted.
  for (int b : unknown) {
    const int n = options.clock_search_frames;
    if (result.ok && n > 0 && std::abs(estimates[b].coarse_frames) == n) {
      result.ok = false;
      result.reason = fmt::format(
          "block {}'s clock lands on the edge of the search ({:+} frames): its offset may lie "
          "beyond +-{} frames; widen fit.clock_search_frames",
          b, estimates[b].coarse_frames, n);
    }
  }
  return result;
}

}  // namespace lego
