#include "tracker/pipeline/view_defaults.h"

#include <algorithm>
#include <cmath>

#include "tracker/core/option_check.h"

namespace lego {

void ViewDefaultsOptions::Check() const {
  ball.Check();
  const OptionCheck require("ViewDefaultsOptions");
  require(area_share > 0 && area_share <= 1, "area_share", "in (0, 1]");
  require(min_area_floor_px >= 1, "min_area_floor_px", ">= 1");
  require(min_area_ceiling_px >= min_area_floor_px, "min_area_ceiling_px", ">= min_area_floor_px");
  require(step_length_share > 0 && step_length_share <= 1, "step_length_share", "in (0, 1]");
  require(max_frame_step >= 1, "max_frame_step", ">= 1");
  require(step_share > 0 && step_share <= 1, "step_share", "in (0, 1]");
  require(std::isfinite(min_dist_ceiling_px) && min_dist_ceiling_px >= 0, "min_dist_ceiling_px",
          "finite and >= 0");
  require(std::isfinite(max_step_factor) && (max_step_factor == 0 || max_step_factor >= 1),
          "max_step_factor", "0 (no derived maximum) or >= 1");
  require(std::isfinite(level_at_full_contrast) && level_at_full_contrast >= 0 &&
              level_at_full_contrast < 255,
          "level_at_full_contrast", "in [0, 255)");
  require(std::isfinite(min_level_floor) && min_level_floor >= 0 &&
              min_level_floor <= level_at_full_contrast,
          "min_level_floor", "in [0, level_at_full_contrast]");
}

ViewBallThresholds ThresholdsFromBallImage(const BallImageProfile& ball,
                                           const ViewDefaultsOptions& options) {
  options.Check();
  ViewBallThresholds out;
  out.ball = ball;
  // k * min_step_per_length >= step_length_share, in whole frames.
  const double k = std::ceil(options.step_length_share / ball.min_step_per_length - 1e-9);
  out.fmoc_k = static_cast<int>(std::clamp(k, 1.0, double(options.max_frame_step)));
  out.fmoc_jitter_frames = out.fmoc_k > 1 ? 0 : FmocOptions{}.jitter_frames;
  out.fmoc_min_area_px =
      std::clamp(static_cast<int>(std::floor(options.area_share * ball.min_footprint_px)),
                 options.min_area_floor_px, options.min_area_ceiling_px);
  out.fmoc_min_level = std::clamp(options.level_at_full_contrast * ball.min_contrast_share,
                                  options.min_level_floor, options.level_at_full_contrast);
  out.gbcv_min_dist_px =
      std::min(options.step_share * ball.min_step_px, options.min_dist_ceiling_px);
  const GbcvOptions plain;
  out.gbcv_max_dist_px =
      options.max_step_factor > 0
          ? std::clamp(options.max_step_factor * ball.max_step_px + ball.max_diameter_px,
                       out.gbcv_min_dist_px + 1,
                       std::max(plain.max_dist_px, out.gbcv_min_dist_px + 1))
          : std::max(plain.max_dist_px, out.gbcv_min_dist_px + 1);
  return out;
}

std::optional<ViewBallThresholds> DeriveViewBallThresholds(const Camera& camera,
                                                           const ViewDefaultsOptions& options) {
  options.Check();
  const std::optional<BallImageProfile> ball = PredictBallImage(camera, options.ball);
  if (!ball) return std::nullopt;
  return ThresholdsFromBallImage(*ball, options);
}

void ApplyViewBallThresholds(const ViewBallThresholds& derived, FmocOptions* fmoc,
                             GbcvOptions* gbcv) {
  fmoc->k = derived.fmoc_k;
  fmoc->jitter_frames = derived.fmoc_jitter_frames;
  fmoc->min_area_px = derived.fmoc_min_area_px;
  fmoc->min_level = derived.fmoc_min_level;
  gbcv->min_dist_px = derived.gbcv_min_dist_px;
  gbcv->max_dist_px = derived.gbcv_max_dist_px;
}

}  // namespace lego
