#include "sim/sensors/pose_detector_options.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "sim/sensors/detector_common.h"
#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"

namespace lego {

PoseDetectorOptions PoseDetectorOptions::Perfect() {
  PoseDetectorOptions o;
  o.noise_sigma_px = 0;
  o.blur_noise_fraction = 0;
  o.miss_probability.fill(0.0);
  o.blur_scale_px = 0;
  o.occluded_miss_probability = 0;
  o.confidence_sharp = 1;
  o.confidence_blur_scale_px = 0;
  o.occluded_confidence_factor = 1;
  o.confidence_sigma = 0;
  o.min_joints_per_person = 1;
  o.merge_probability = 0;
  o.shuffle_people = false;
  o.spectator_count = 0;
  return o;
}

void PoseDetectorOptions::Check() const {
  const OptionCheck check("PoseDetectorOptions");
  check.NonNegative("noise_sigma_px", noise_sigma_px);
  check.NonNegative("blur_noise_fraction", blur_noise_fraction);
  for (int j = 0; j < kNumCocoJoints; ++j) {
    check.Range("miss_probability." + std::string(kCocoJointNames[j]), miss_probability[j], 0, 1);
  }
  check.NonNegative("blur_scale_px", blur_scale_px);
  check.Range("occluded_miss_probability", occluded_miss_probability, 0, 1);
  check.RangeAbove("confidence_sharp", confidence_sharp, 0, 1);
  check.NonNegative("confidence_blur_scale_px", confidence_blur_scale_px);
  check.RangeAbove("occluded_confidence_factor", occluded_confidence_factor, 0, 1);
  check.NonNegative("confidence_sigma", confidence_sigma);
  check.RangeAbove("confidence_min", confidence_min, 0, 1);
  if (min_joints_per_person < 1 || min_joints_per_person > kNumCocoJoints) {
    check.Fail("min_joints_per_person",
               fmt::format("must be in [1, 18] (got {})", min_joints_per_person));
  }
  check.Range("merge_iou_threshold", merge_iou_threshold, 0, 1);
  check(merge_iou_threshold < 1, "merge_iou_threshold", "< 1 (an IoU never exceeds 1)");
  check.Range("merge_probability", merge_probability, 0, 1);
  if (spectator_count < 0 || spectator_count > 1000) {
    check.Fail("spectator_count", fmt::format("must be in [0, 1000] (got {})", spectator_count));
  }
  check.Range("spectator_presence", spectator_presence, 0, 1);
  check.Range("spectator_band_top", spectator_band_top, 0, 1);
  check.Range("spectator_band_bottom", spectator_band_bottom, spectator_band_top, 1);
  check.RangeAbove("spectator_min_height", spectator_min_height, 0, 1);
  check.Range("spectator_max_height", spectator_max_height, spectator_min_height, 1);
  check.Range("spectator_joint_miss_probability", spectator_joint_miss_probability, 0, 1);
  check.RangeAbove("spectator_confidence_factor", spectator_confidence_factor, 0, 1);
}

PoseDetectorOptions PoseDetectorOptionsFromJson(const JsonView& view) {
  detector_internal::RequireDetectorKeys(view, {"preset",
                                                "noise_sigma_px",
                                                "blur_noise_fraction",
                                                "miss_probability",
                                                "blur_scale_px",
                                                "occluded_miss_probability",
                                                "confidence_sharp",
                                                "confidence_blur_scale_px",
                                                "occluded_confidence_factor",
                                                "confidence_sigma",
                                                "confidence_min",
                                                "min_joints_per_person",
                                                "merge_iou_threshold",
                                                "merge_probability",
                                                "shuffle_people",
                                                "spectator_count",
                                                "spectator_presence",
                                                "spectator_band_top",
                                                "spectator_band_bottom",
                                                "spectator_min_height",
                                                "spectator_max_height",
                                                "spectator_joint_miss_probability",
                                                "spectator_confidence_factor"});
  PoseDetectorOptions o = detector_internal::OptionsFromPreset<PoseDetectorOptions>(view);
  o.noise_sigma_px = view.Double("noise_sigma_px", o.noise_sigma_px);
  o.blur_noise_fraction = view.Double("blur_noise_fraction", o.blur_noise_fraction);
  if (view.Has("miss_probability")) {
    const JsonView m = view.Object("miss_probability");
    for (const auto& item : m.value().items()) {
      const auto it = std::find(kCocoJointNames.begin(), kCocoJointNames.end(), item.key());
      if (it == kCocoJointNames.end()) {
        m.Fail(item.key(), "unknown joint; expected a COCO-18 name such as \"right_wrist\"");
      }
      o.miss_probability[it - kCocoJointNames.begin()] = m.Double(item.key());
    }
  }
  o.blur_scale_px = view.Double("blur_scale_px", o.blur_scale_px);
  o.occluded_miss_probability =
      view.Double("occluded_miss_probability", o.occluded_miss_probability);
  o.confidence_sharp = view.Double("confidence_sharp", o.confidence_sharp);
  o.confidence_blur_scale_px = view.Double("confidence_blur_scale_px", o.confidence_blur_scale_px);
  o.occluded_confidence_factor =
      view.Double("occluded_confidence_factor", o.occluded_confidence_factor);
  o.confidence_sigma = view.Double("confidence_sigma", o.confidence_sigma);
  o.confidence_min = view.Double("confidence_min", o.confidence_min);
  o.min_joints_per_person = view.Int("min_joints_per_person", o.min_joints_per_person);
  o.merge_iou_threshold = view.Double("merge_iou_threshold", o.merge_iou_threshold);
  o.merge_probability = view.Double("merge_probability", o.merge_probability);
  o.shuffle_people = view.Bool("shuffle_people", o.shuffle_people);
  o.spectator_count = view.Int("spectator_count", o.spectator_count);
  o.spectator_presence = view.Double("spectator_presence", o.spectator_presence);
  o.spectator_band_top = view.Double("spectator_band_top", o.spectator_band_top);
  o.spectator_band_bottom = view.Double("spectator_band_bottom", o.spectator_band_bottom);
  o.spectator_min_height = view.Double("spectator_min_height", o.spectator_min_height);
  o.spectator_max_height = view.Double("spectator_max_height", o.spectator_max_height);
  o.spectator_joint_miss_probability =
      view.Double("spectator_joint_miss_probability", o.spectator_joint_miss_probability);
  o.spectator_confidence_factor =
      view.Double("spectator_confidence_factor", o.spectator_confidence_factor);
  detector_internal::CheckAtJsonPath(view, "PoseDetectorOptions", [&] { o.Check(); });
  return o;
}

}  // namespace lego
