#include "tracker/ball/ball_image_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "tracker/core/option_check.h"

namespace lego {

void BallImageModelOptions::Check() const {
  const OptionCheck require("BallImageModelOptions");
  require(release_point_m.allFinite(), "release_point_m", "finite");
  require(plate_point_m.allFinite(), "plate_point_m", "finite");
  require((release_point_m - plate_point_m).norm() > 1.0, "plate_point_m",
          "more than 1 m from release_point_m");
  require(std::isfinite(min_speed_mph) && min_speed_mph > 0, "min_speed_mph", "> 0");
  require(std::isfinite(max_speed_mph) && max_speed_mph > min_speed_mph, "max_speed_mph",
          "> min_speed_mph");
  require(std::isfinite(ball_diameter_m) && ball_diameter_m > 0, "ball_diameter_m", "> 0");
  require(samples >= 2, "samples", ">= 2");
}

namespace {

// Image distance between the projections of two world points; nullopt when
// either lies behind the camera.
std::optional<double> ImageDistance(const Camera& camera, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b) {
  const auto pa = camera.ProjectToPixel(a);
  const auto pb = camera.ProjectToPixel(b);
  if (!pa || !pb) return std::nullopt;
  return (*pa - *pb).norm();
}

// The ball's image at one corridor point: its diameter (mean over two
// directions across the line of sight, so an oblique view through a distorted
// lens is averaged), and its motion over one frame and over the shutter at
// `speed_mps` along `direction`.
struct SampleImage {
  double diameter_px = 0;
  double step_px = 0;
  double streak_px = 0;
};

std::optional<SampleImage> ImageAt(const Camera& camera, const Eigen::Vector3d& p,
                                   const Eigen::Vector3d& direction, double speed_mps,
                                   double diameter_m) {
  const Eigen::Vector3d sight = (p - camera.CenterInWorld()).normalized();
  const Eigen::Vector3d across1 = sight.unitOrthogonal();
  const Eigen::Vector3d across2 = sight.cross(across1);
  const double r = 0.5 * diameter_m;
  const auto d1 = ImageDistance(camera, p - r * across1, p + r * across1);
  const auto d2 = ImageDistance(camera, p - r * across2, p + r * across2);
  const double half_step = 0.5 * speed_mps / camera.fps;
  const double half_streak = 0.5 * speed_mps * camera.shutter_s;
  const auto step = ImageDistance(camera, p - half_step * direction, p + half_step * direction);
  const auto streak =
      ImageDistance(camera, p - half_streak * direction, p + half_streak * direction);
  if (!d1 || !d2 || !step || !streak) return std::nullopt;
  return SampleImage{0.5 * (*d1 + *d2), *step, *streak};
}

}  // namespace

std::optional<BallImageProfile> PredictBallImage(const Camera& camera,
                                                 const BallImageModelOptions& options) {
  options.Check();
  if (!(camera.fps > 0)) return std::nullopt;
  const Eigen::Vector3d direction = (options.plate_point_m - options.release_point_m).normalized();
  const double slow = MphToMps(options.min_speed_mph);
  const double fast = MphToMps(options.max_speed_mph);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  BallImageProfile profile;
  profile.min_diameter_px = kInf;
  profile.min_step_px = kInf;
  profile.min_streak_px = kInf;
  profile.min_footprint_px = kInf;
  profile.min_step_per_length = kInf;
  for (int i = 0; i < options.samples; ++i) {
    const double s = static_cast<double>(i) / (options.samples - 1);
    const Eigen::Vector3d p =
        options.release_point_m + s * (options.plate_point_m - options.release_point_m);
    const auto centre = camera.ProjectToPixel(p);
    if (!centre || !camera.InImage(*centre)) continue;
    const auto at_slow = ImageAt(camera, p, direction, slow, options.ball_diameter_m);
    const auto at_fast = ImageAt(camera, p, direction, fast, options.ball_diameter_m);
    if (!at_slow || !at_fast) continue;
    ++profile.samples_in_view;
    const double d = at_slow->diameter_px;
    profile.min_diameter_px = std::min(profile.min_diameter_px, d);
    profile.max_diameter_px = std::max(profile.max_diameter_px, d);
    profile.min_step_px = std::min(profile.min_step_px, at_slow->step_px);
    profile.max_step_px = std::max(profile.max_step_px, at_fast->step_px);
    profile.min_streak_px = std::min(profile.min_streak_px, at_slow->streak_px);
    profile.max_streak_px = std::max(profile.max_streak_px, at_fast->streak_px);
    profile.min_footprint_px =
        std::min(profile.min_footprint_px, 0.25 * kPi * d * d + d * at_slow->streak_px);
    profile.min_step_per_length =
        std::min(profile.min_step_per_length, at_slow->step_px / (d + at_slow->streak_px));
    profile.min_contrast_share = std::min(profile.min_contrast_share, d / (d + at_fast->streak_px));
  }
  if (profile.samples_in_view == 0) return std::nullopt;
  return profile;
}

}  // namespace lego
