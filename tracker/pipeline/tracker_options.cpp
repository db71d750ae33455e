#include "tracker/pipeline/tracker_options.h"

#include <fmt/format.h>

#include <set>

#include "tracker/core/json_reader.h"
#include "tracker/pipeline/tracker_profiles.h"

namespace lego {
namespace {

// One list of fields per options struct drives both directions of the JSON
// mapping, so the writer and the reader cannot drift apart.
template <class Visitor>
void VisitFields(FmocOptions& o, Visitor& v) {
  v("k", o.k);
  v.Enum("threshold", o.threshold,
         {{"mean_plus_sqrt_std", FmocOptions::Threshold::kMeanPlusSqrtStd},
          {"mean_plus_std", FmocOptions::Threshold::kMeanPlusStd},
          {"fixed", FmocOptions::Threshold::kFixed}});
  v("threshold_n", o.threshold_n);
  v("fixed_level", o.fixed_level);
  v("min_level", o.min_level);
  v("relative_outer_test", o.relative_outer_test);
  v("jitter_frames", o.jitter_frames);
  v("jitter_dilation_px", o.jitter_dilation_px);
  v("min_area_px", o.min_area_px);
  v.Enum("node_position", o.node_position,
         {{"centroid", FmocOptions::NodePosition::kCentroid},
          {"box_centre", FmocOptions::NodePosition::kBoxCentre}});
}

template <class Visitor>
void VisitFields(ViewDefaultsOptions& o, Visitor& v) {
  v("enabled", o.enabled);
  v("min_pitch_speed_mph", o.ball.min_speed_mph);
  v("max_pitch_speed_mph", o.ball.max_speed_mph);
  v("area_share", o.area_share);
  v("min_area_floor_px", o.min_area_floor_px);
  v("min_area_ceiling_px", o.min_area_ceiling_px);
  v("step_length_share", o.step_length_share);
  v("max_frame_step", o.max_frame_step);
  v("step_share", o.step_share);
  v("min_dist_ceiling_px", o.min_dist_ceiling_px);
  v("max_step_factor", o.max_step_factor);
  v("level_at_full_contrast", o.level_at_full_contrast);
  v("min_level_floor", o.min_level_floor);
}

template <class Visitor>
void VisitFields(GbcvOptions& o, Visitor& v) {
  v.Enum("method", o.method,
         {{"global", GbcvOptions::Method::kGlobal}, {"online", GbcvOptions::Method::kOnline}});
  v("min_dist_px", o.min_dist_px);
  v("max_dist_px", o.max_dist_px);
  v("slope_weight", o.slope_weight);
  v("distance_weight", o.distance_weight);
  v("confidence_threshold", o.confidence_threshold);
  v("merge_slope_tolerance", o.merge_slope_tolerance);
  v("merge_min_step_ratio", o.merge_min_step_ratio);
  v("max_gap_frames", o.max_gap_frames);
  v("split_by_contrast_sign", o.split_by_contrast_sign);
  v("contrast_sign_margin", o.contrast_sign_margin);
  v("min_track_length", o.min_track_length);
}

template <class Visitor>
void VisitFields(TrackExtensionOptions& o, Visitor& v) {
  v("enabled", o.enabled);
  v("fit_points", o.fit_points);
  v("gate_min_px", o.gate_min_px);
  v("gate_step_share", o.gate_step_share);
  v("max_area_ratio", o.max_area_ratio);
  v("max_missing_frames", o.max_missing_frames);
}

template <class Visitor>
void VisitFields(PitchSelectionOptions& o, Visitor& v) {
  v("enabled", o.enabled);
  v("max_direction_deviation_deg", o.max_direction_deviation_deg);
  v("max_offset_fraction", o.max_offset_fraction);
  v("along_margin", o.along_margin);
  v("min_inside_share", o.min_inside_share);
  v("max_corridor_seconds", o.max_corridor_seconds);
  v("max_first_along", o.max_first_along);
  v("min_length_share_uncalibrated", o.min_length_share_uncalibrated);
  v("prefer_bright_tracks", o.prefer_bright_tracks);
}

template <class Visitor>
void VisitFields(PlaneSpeedOptions& o, Visitor& v) {
  v("min_speed_mph", o.min_speed_mph);
  v("max_speed_mph", o.max_speed_mph);
  v("plane_rotation_deg", o.plane_rotation_deg);
  v("plane_offset_m", o.plane_offset_m);
  v("time_speeds_at_midpoint", o.time_speeds_at_midpoint);
}

template <class Visitor>
void VisitFields(PitchFxFitOptions& o, Visitor& v) {
  v("huber_px", o.huber_px);
  v.Enum("loss", o.loss,
         {{"squared", PitchFxLoss::kSquared},
          {"huber", PitchFxLoss::kHuber},
          {"cauchy", PitchFxLoss::kCauchy}});
  v("max_iterations", o.max_iterations);
  v("y0_m", o.y0_m);
  v("release_y_m", o.release_y_m);
  v("max_pair_gap_s", o.max_pair_gap_s);
  v("min_triangulation_angle_deg", o.min_triangulation_angle_deg);
  v("min_release_speed_mph", o.min_release_speed_mph);
  v("max_release_speed_mph", o.max_release_speed_mph);
  v("max_outlier_share", o.max_outlier_share);
  v("max_release_side_m", o.max_release_side_m);
  v("min_release_height_m", o.min_release_height_m);
  v("max_release_height_m", o.max_release_height_m);
  v("clock_search_frames", o.clock_search_frames);
  v("min_blocks", o.min_blocks);
  v("compute_covariance", o.compute_covariance);
}

template <class Visitor>
void VisitFields(ReleaseOptions& o, Visitor& v) {
  v("fit_points", o.fit_points);
}

template <class Visitor>
void VisitFields(LocalizationOptions& o, Visitor& v) {
  v("theta_min_iou", o.theta_min_iou);
  v("theta_max_iou", o.theta_max_iou);
  v("roi_padding_fraction", o.roi_padding_fraction);
  v("roi_min_padding_px", o.roi_min_padding_px);
  v("iou_min_aspect", o.iou_min_aspect);
  v("min_reference_joints", o.min_reference_joints);
  v("keep_reference_height", o.keep_reference_height);
  v("match_partial_pose", o.match_partial_pose);
  v("reacquire_min_cover", o.reacquire_min_cover);
  v("reacquire_min_growth", o.reacquire_min_growth);
  v("ties_ambiguous", o.ties_ambiguous);
}

template <class Visitor>
void VisitFields(JointFilterOptions& o, Visitor& v) {
  v("order", o.order);
  v("cutoff_hz", o.cutoff_hz);
}

template <class Visitor>
void VisitFields(FirstMovementOptions& o, Visitor& v) {
  v("fmoc_k", o.fmoc.k);
  v("fmoc_min_area_px", o.fmoc.min_area_px);
  v("fmoc_min_level", o.fmoc.min_level);
  v("fmoc_jitter_frames", o.fmoc.jitter_frames);
  v.Enum("fmoc_node_position", o.fmoc.node_position,
         {{"centroid", FmocOptions::NodePosition::kCentroid},
          {"box_centre", FmocOptions::NodePosition::kBoxCentre}});
  v("leg_radius_factor", o.leg_radius_factor);
  v("theta_min_length", o.theta_min_length);
  v("theta_max_apart", o.theta_max_apart);
  v("refine", o.refine);
  v("refine_half_window", o.refine_half_window);
  v("follow_rising_leg", o.follow_rising_leg);
  v("peak_fit_half_window", o.peak_fit_half_window);
  v("reference_fps", o.reference_fps);
  // The paper's symbols, the keys' names until they were renamed.
  v.Renamed("b", "leg_radius_factor");
  v.Renamed("p", "refine_half_window");
}

template <class Visitor>
void VisitFields(BatterEventsOptions& o, Visitor& v) {
  v.Enum("first_step_method", o.first_step_method,
         {{"displacement_onset", FirstStepMethod::kDisplacementOnset},
          {"gradient_threshold", FirstStepMethod::kGradientThreshold}});
  v("leave_body_heights", o.leave_body_heights);
  v("onset_window", o.onset_window);
  v("use_run_view", o.use_run_view);
  v("gradient_threshold_px", o.gradient_threshold_px);
  v("threshold_step_px", o.threshold_step_px);
  v("min_gradient_threshold_px", o.min_gradient_threshold_px);
  v("min_run_frames", o.min_run_frames);
  v("first_step_after_release_min", o.first_step_after_release_min);
  v("first_step_after_release_max", o.first_step_after_release_max);
  v("leg_lift_before_release", o.leg_lift_before_release);
  v("leg_lift_before_first_step", o.leg_lift_before_first_step);
  v("leg_lift_after_release_max", o.leg_lift_after_release_max);
  v("foot_down_range", o.foot_down_range);
  v("reference_fps", o.reference_fps);
}

template <class Visitor>
void VisitFields(BatterRunViewOptions& o, Visitor& v) {
  v("stance_seconds", o.stance_seconds);
  v("ankle_height_m", o.ankle_height_m);
  v("measure_height_m", o.measure_height_m);
  v("min_foreshortening", o.min_foreshortening);
}

template <class Visitor>
void VisitFields(ReleaseFromArmOptions& o, Visitor& v) {
  v("reliability_half_window", o.reliability_half_window);
  v("min_found_fraction", o.min_found_fraction);
  v("min_peak_speed_forearms_per_s", o.min_peak_speed_forearms_per_s);
  v("reference_fps", o.reference_fps);
}

template <class Visitor>
void VisitFields(BatTrackerOptions& o, Visitor& v) {
  v("min_score", o.min_score);
  v("max_dist_bat_lengths", o.max_dist_bat_lengths);
  v("merge_gap_bat_lengths", o.merge_gap_bat_lengths);
  v("prefer_detections", o.prefer_detections);
  v("max_lost_frames", o.max_lost_frames);
  v("glove_max_gap_frames", o.glove_max_gap_frames);
  v("min_area_px", o.min_area_px);
  v("reference_width_px", o.reference_width_px);
  v("reference_height_px", o.reference_height_px);
  v("min_area_bat_lengths_sq", o.min_area_bat_lengths_sq);
  v("motion_base_at_wrists", o.motion_base_at_wrists);
  v("fmoc_min_level", o.fmoc_min_level);
}

// The world leg height section: the switch lives in PlayTrackingOptions.
template <class Visitor>
void VisitFields(PlayTrackingOptions& o, Visitor& v) {
  v("enabled", o.world_leg_height);
  v("min_ray_angle_deg", o.world_leg_height_options.min_ray_angle_deg);
  v("min_valid_share", o.world_leg_height_options.min_valid_share);
}

template <class Visitor>
void VisitFields(NathanFitOptions& o, Visitor& v) {
  v("enabled", o.enabled);
  v("air_density_kg_m3", o.air_density_kg_m3);
  v("ball_mass_kg", o.ball_mass_kg);
  v("ball_radius_m", o.ball_radius_m);
  v("time_step_s", o.time_step_s);
  v.Enum("spin_model", o.spin_model,
         {{"transverse", NathanSpinModel::kTransverse}, {"full", NathanSpinModel::kFull}});
  v("huber_px", o.huber_px);
  v("max_iterations", o.max_iterations);
}

template <class Visitor>
void VisitSections(TrackerOptions& o, Visitor& v) {
  v.Section("fmoc", o.fmoc);
  v.Section("gbcv", o.gbcv);
  v.Section("pitch_selection", o.pitch_selection);
  v.Section("extension", o.extension);
  v.Section("plane", o.plane);
  v.Section("fit", o.fit);
  v.Section("physical_fit", o.physical_fit);
  v.Section("release", o.release);
  v.Section("localization", o.players.localization);
  v.Section("joint_filter", o.players.joint_filter);
  v.Section("first_movement", o.players.first_movement);
  v.Section("batter_events", o.players.batter_events);
  v.Section("batter_run_view", o.players.batter_run_view);
  v.Section("release_from_arm", o.players.release_from_arm);
  v.Section("bat", o.players.bat);
  v.Section("world_leg_height", o.players);
  v.Section("view_defaults", o.view_defaults);
}

class JsonWriterVisitor {
 public:
  explicit JsonWriterVisitor(nlohmann::json* out) : out_(out) {}
  template <class T>
  void operator()(const char* key, T& value) {
    (*out_)[key] = value;
  }
  template <class E>
  void Enum(const char* key, E& value, const std::vector<std::pair<std::string, E>>& names) {
    for (const auto& [name, e] : names) {
      if (e == value) (*out_)[key] = name;
    }
  }
  template <class S>
  void Section(const char* key, S& section) {
    nlohmann::json j = nlohmann::json::object();
    JsonWriterVisitor inner(&j);
    VisitFields(section, inner);
    (*out_)[key] = j;
  }
  void Renamed(const char*, const char*) {}

 private:
  nlohmann::json* out_;
};

class JsonReaderVisitor {
 public:
  explicit JsonReaderVisitor(const JsonView& view) : view_(view) {}
  ~JsonReaderVisitor() = default;

  void operator()(const char* key, int& value) {
    known_.insert(key);
    value = view_.Int(key, value);
  }
  void operator()(const char* key, double& value) {
    known_.insert(key);
    value = view_.Double(key, value);
  }
  void operator()(const char* key, bool& value) {
    known_.insert(key);
    value = view_.Bool(key, value);
  }
  template <class E>
  void Enum(const char* key, E& value, const std::vector<std::pair<std::string, E>>& names) {
    known_.insert(key);
    if (!view_.Has(key)) return;
    const std::string name = view_.String(key);
    std::string choices;
    for (const auto& [n, e] : names) {
      if (n == name) {
        value = e;
        return;
      }
      choices += (choices.empty() ? "" : ", ") + ("\"" + n + "\"");
    }
    view_.Fail(key, "expected one of " + choices + ", got \"" + name + "\"");
  }
  template <class S>
  void Section(const char* key, S& section) {
    known_.insert(key);
    if (!view_.Has(key)) return;
    const JsonView inner_view = view_.Object(key);
    JsonReaderVisitor inner(inner_view);
    VisitFields(section, inner);
    inner.RejectUnknownKeys();
    try {
      section.Check();
    } catch (const InputError& e) {
      throw InputError(inner_view.Where(), e.what());
    }
  }
  // A key that was renamed: refused, naming the key to write instead.
  void Renamed(const char* old_key, const char* new_key) const {
    if (view_.Has(old_key)) {
      view_.Fail(old_key, std::string("renamed; write \"") + new_key + "\" instead (" +
                              view_.Where(new_key) + ")");
    }
  }
  void Allow(const char* key) { known_.insert(key); }
  void RejectUnknownKeys() const {
    for (auto it = view_.value().begin(); it != view_.value().end(); ++it) {
      if (!known_.count(it.key())) {
        std::string keys;
        for (const auto& k : known_) keys += (keys.empty() ? "" : ", ") + k;
        view_.Fail(it.key(), "unknown option; expected one of: " + keys);
      }
    }
  }

 private:
  const JsonView& view_;
  std::set<std::string> known_;
};

}  // namespace

void ReleaseOptions::Check() const {
  if (fit_points < 3) throw InputError("release.fit_points", "expected at least 3 points");
}

void TrackerOptions::Check() const {
  fmoc.Check();
  gbcv.Check();
  pitch_selection.Check();
  extension.Check();
  plane.Check();
  fit.Check();
  physical_fit.Check();
  release.Check();
  players.Check();
  view_defaults.Check();
}

void TrackerOptions::CheckForBlock(const std::string& block, double fps) const {
  Check();
  try {
    players.joint_filter.Check(fps);
  } catch (const InputError& e) {
    throw InputError(fmt::format("block \"{}\" ({:f} fps): {}", block, fps, e.where()),
                     std::string(e.what()).substr(e.where().size() + 2));
  }
}

nlohmann::json TrackerOptionsToJson(const TrackerOptions& options) {
  nlohmann::json out = {{"format", "legotracker.tracker_options/1"}, {"profile", options.profile}};
  TrackerOptions copy = options;
  JsonWriterVisitor writer(&out);
  VisitSections(copy, writer);
  return out;
}

TrackerOptions TrackerOptionsFromJson(const nlohmann::json& doc, const std::string& file,
                                      TrackerOptions defaults) {
  const JsonView root(doc, file);
  if (!doc.is_object()) root.Fail("", "expected a JSON object of tracker options");
  if (root.Has("format")) root.RequireFormat("legotracker.tracker_options/1");
  if (root.Has("profile")) {
    const std::string name = root.String("profile");
    if (name != defaults.profile) defaults = TrackerProfileOptions(name, root.Where("profile"));
  }
  JsonReaderVisitor reader(root);
  reader.Allow("format");
  reader.Allow("profile");
  VisitSections(defaults, reader);
  reader.RejectUnknownKeys();
  return defaults;
}

TrackerOptions TrackerProfileOptions(const std::string& name, const std::string& where) {
  const nlohmann::json doc = TrackerProfileDocument(name, where);
  TrackerOptions options =
      TrackerOptionsFromJson(doc, "scenes/profiles/" + name + ".json (compiled in)");
  options.profile = name;
  return options;
}

TrackerOptions ReadTrackerOptionsFile(const std::string& path, TrackerOptions defaults) {
  return TrackerOptionsFromJson(ReadJsonFile(path), path, defaults);
}

}  // namespace lego
