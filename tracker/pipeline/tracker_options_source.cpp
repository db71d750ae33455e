#include "tracker/pipeline/tracker_options_source.h"

#include <spdlog/spdlog.h>

#include "tracker/pipeline/tracker_profiles.h"

namespace lego {

TrackerOptionsSource TrackerOptionsSource::Fixed(const TrackerOptions& options) {
  TrackerOptionsSource source;
  source.base = options;
  source.derive_from_view = false;
  return source;
}

TrackerOptionsSource& TrackerOptionsSource::Overlay(nlohmann::json doc, std::string where) {
  if (!doc.is_null() && !(doc.is_object() && doc.empty())) {
    overlays.push_back({std::move(doc), std::move(where)});
  }
  return *this;
}

namespace {

TrackerOptions WithOverlays(TrackerOptions options,
                            const std::vector<TrackerOptionsOverlay>& overlays, bool keep_profile) {
  for (const TrackerOptionsOverlay& overlay : overlays) {
    if (keep_profile && overlay.doc.is_object() && overlay.doc.contains("profile") &&
        overlay.doc["profile"] != options.profile) {
      nlohmann::json doc = overlay.doc;
      spdlog::warn("{}: \"profile\": {} ignored: --tracker-profile {} wins", overlay.where,
                   doc["profile"].dump(), options.profile);
      doc.erase("profile");
      options = TrackerOptionsFromJson(doc, overlay.where, options);
      continue;
    }
    options = TrackerOptionsFromJson(overlay.doc, overlay.where, options);
  }
  return options;
}

}  // namespace

TrackerOptions TrackerOptionsSource::Resolve(const Camera* camera,
                                             std::optional<ViewBallThresholds>* derived) const {
  if (derived) derived->reset();
  const TrackerOptions start =
      profile ? TrackerProfileOptions(*profile, "--tracker-profile") : base;
  const bool keep_profile = profile.has_value();
  const TrackerOptions given = WithOverlays(start, overlays, keep_profile);
  if (!derive_from_view || !camera || !given.view_defaults.enabled) return given;
  // The profile the overlays chose is the layer the derived thresholds
  // replace values of.
  TrackerOptions options =
      given.profile == start.profile ? start : TrackerProfileOptions(given.profile, "profile");
  const std::optional<ViewBallThresholds> thresholds =
      DeriveViewBallThresholds(*camera, given.view_defaults);
  if (!thresholds) return given;
  if (derived) *derived = thresholds;
  ApplyViewBallThresholds(*thresholds, &options.fmoc, &options.gbcv);
  return WithOverlays(options, overlays, keep_profile);
}

nlohmann::json ViewBallThresholdsToJson(const ViewBallThresholds& derived) {
  const BallImageProfile& b = derived.ball;
  return {{"ball_image",
           {{"samples_in_view", b.samples_in_view},
            {"min_diameter_px", b.min_diameter_px},
            {"max_diameter_px", b.max_diameter_px},
            {"min_step_px", b.min_step_px},
            {"max_step_px", b.max_step_px},
            {"min_streak_px", b.min_streak_px},
            {"max_streak_px", b.max_streak_px},
            {"min_footprint_px", b.min_footprint_px},
            {"min_step_per_length", b.min_step_per_length},
            {"min_contrast_share", b.min_contrast_share}}},
          {"fmoc",
           {{"k", derived.fmoc_k},
            {"jitter_frames", derived.fmoc_jitter_frames},
            {"min_area_px", derived.fmoc_min_area_px},
            {"min_level", derived.fmoc_min_level}}},
          {"gbcv",
           {{"min_dist_px", derived.gbcv_min_dist_px}, {"max_dist_px", derived.gbcv_max_dist_px}}}};
}

}  // namespace lego
