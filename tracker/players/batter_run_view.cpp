#include "tracker/players/batter_run_view.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tracker/core/input_error.h"
#include "tracker/core/median.h"
#include "tracker/core/option_check.h"

namespace lego {

void BatterRunViewOptions::Check() const {
  const OptionCheck require("BatterRunViewOptions");
  require(std::isfinite(stance_seconds) && stance_seconds > 0, "stance_seconds",
          fmt::format("finite and > 0, got {:f}", stance_seconds));
  require(std::isfinite(ankle_height_m) && ankle_height_m >= 0, "ankle_height_m",
          fmt::format("finite and >= 0, got {:f}", ankle_height_m));
  require(std::isfinite(measure_height_m) && measure_height_m > 0, "measure_height_m",
          fmt::format("finite and > 0, got {:f}", measure_height_m));
  require(std::isfinite(min_foreshortening) && min_foreshortening > 0 && min_foreshortening <= 1,
          "min_foreshortening", fmt::format("in (0, 1], got {:f}", min_foreshortening));
}

std::optional<BatterRunView> BatterRunViewFromCamera(const Camera& camera,
                                                     const BodyJointSeries& batter,
                                                     const BatterRunViewOptions& options) {
  options.Check();
  CheckBodyJointSeries(batter, "BatterRunViewFromCamera(batter)");
  constexpr int kAnkles[] = {BodyJointSlot(CocoJoint::kRightAnkle),
                             BodyJointSlot(CocoJoint::kLeftAnkle)};
  const int frames = std::min<int>(
      static_cast<int>(batter.px.size()),
      std::max(1, static_cast<int>(std::lround(options.stance_seconds * batter.fps))));
  std::vector<double> xs, ys;
  for (int i = 0; i < frames; ++i) {
    for (int j : kAnkles) {
      if (!batter.valid[i][j]) continue;
      xs.push_back(batter.px[i][j].x());
      ys.push_back(batter.px[i][j].y());
    }
  }
  if (xs.empty()) return std::nullopt;
  const Ray3d ray = camera.RayThroughPixel({MedianInPlace(xs), MedianInPlace(ys)});
  // The ray meets z = ankle_height_m ahead of the camera only when it descends
  // toward that plane.
  const double drop = ray.origin.z() - options.ankle_height_m;
  if (!(ray.direction.z() < -1e-9) || !(drop > 0)) return std::nullopt;
  const Eigen::Vector3d ankle = ray.origin + (drop / -ray.direction.z()) * ray.direction;

  BatterRunView view;
  view.stance_m = Eigen::Vector3d(ankle.x(), ankle.y(), 0);
  Eigen::Vector3d run = kFirstBaseM - view.stance_m;
  run.z() = 0;
  if (!(run.norm() > 1e-6)) return std::nullopt;
  run.normalize();
  const Eigen::Vector3d mid = view.stance_m + Eigen::Vector3d(0, 0, options.measure_height_m);
  // Central differences over half a metre: the run's first metre or so is
  // what the detector measures.
  constexpr double kHalf = 0.25;
  const auto ahead = camera.ProjectToPixel(mid + kHalf * run);
  const auto behind = camera.ProjectToPixel(mid - kHalf * run);
  const auto up = camera.ProjectToPixel(mid + Eigen::Vector3d(0, 0, kHalf));
  const auto down = camera.ProjectToPixel(mid - Eigen::Vector3d(0, 0, kHalf));
  if (!ahead || !behind || !up || !down) return std::nullopt;
  const Eigen::Vector2d along = *ahead - *behind;
  view.px_per_m_along_run = along.norm() / (2 * kHalf);
  view.px_per_m_upright = (*up - *down).norm() / (2 * kHalf);
  if (!(view.px_per_m_upright > 0) ||
      !(view.px_per_m_along_run >= options.min_foreshortening * view.px_per_m_upright)) {
    return std::nullopt;
  }
  view.direction = along.normalized();
  return view;
}

}  // namespace lego
