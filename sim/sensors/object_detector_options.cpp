#include "sim/sensors/object_detector_options.h"

#include <cmath>
#include <string>

#include "sim/sensors/detector_common.h"
#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"

namespace lego {

ObjectDetectorOptions ObjectDetectorOptions::Perfect() {
  ObjectDetectorOptions o;
  o.bat_sharp_probability = 1;
  o.bat_blur_scale_diameters = 0;
  o.glove_sharp_probability = 1;
  o.glove_blur_scale_diameters = 0;
  o.box_noise_fraction = 0;
  o.score_sharp = 1;
  o.score_blur_scale_diameters = 0;
  o.score_sigma = 0;
  o.false_bat_probability = 0;
  o.false_glove_probability = 0;
  return o;
}

void ObjectDetectorOptions::Check() const {
  const OptionCheck check("ObjectDetectorOptions");
  check.Range("bat_sharp_probability", bat_sharp_probability, 0, 1);
  check.NonNegative("bat_blur_scale_diameters", bat_blur_scale_diameters);
  check.RangeAbove("bat_radius_m", bat_radius_m, 0, 1);
  check.Range("glove_sharp_probability", glove_sharp_probability, 0, 1);
  check.NonNegative("glove_blur_scale_diameters", glove_blur_scale_diameters);
  check.RangeAbove("glove_radius_m", glove_radius_m, 0, 1);
  check.NonNegative("box_noise_fraction", box_noise_fraction);
  check.RangeAbove("score_sharp", score_sharp, 0, 1);
  check.NonNegative("score_blur_scale_diameters", score_blur_scale_diameters);
  check.NonNegative("score_sigma", score_sigma);
  check.RangeAbove("score_min", score_min, 0, 1);
  check.Range("false_bat_probability", false_bat_probability, 0, 1);
  check.Range("false_glove_probability", false_glove_probability, 0, 1);
  check.RangeAbove("false_min_size", false_min_size, 0, 1);
  check.Range("false_max_size", false_max_size, false_min_size, 1);
  check.Range("false_score_max", false_score_max, score_min, 1);
}

ObjectDetectorOptions ObjectDetectorOptionsFromJson(const JsonView& view) {
  detector_internal::RequireDetectorKeys(
      view, {"preset", "bat_sharp_probability", "bat_blur_scale_diameters", "bat_radius_m",
             "glove_sharp_probability", "glove_blur_scale_diameters", "glove_radius_m",
             "box_noise_fraction", "score_sharp", "score_blur_scale_diameters", "score_sigma",
             "score_min", "false_bat_probability", "false_glove_probability", "false_min_size",
             "false_max_size", "false_score_max"});
  ObjectDetectorOptions o = detector_internal::OptionsFromPreset<ObjectDetectorOptions>(view);
  o.bat_sharp_probability = view.Double("bat_sharp_probability", o.bat_sharp_probability);
  o.bat_blur_scale_diameters = view.Double("bat_blur_scale_diameters", o.bat_blur_scale_diameters);
  o.bat_radius_m = view.Double("bat_radius_m", o.bat_radius_m);
  o.glove_sharp_probability = view.Double("glove_sharp_probability", o.glove_sharp_probability);
  o.glove_blur_scale_diameters =
      view.Double("glove_blur_scale_diameters", o.glove_blur_scale_diameters);
  o.glove_radius_m = view.Double("glove_radius_m", o.glove_radius_m);
  o.box_noise_fraction = view.Double("box_noise_fraction", o.box_noise_fraction);
  o.score_sharp = view.Double("score_sharp", o.score_sharp);
  o.score_blur_scale_diameters =
      view.Double("score_blur_scale_diameters", o.score_blur_scale_diameters);
  o.score_sigma = view.Double("score_sigma", o.score_sigma);
  o.score_min = view.Double("score_min", o.score_min);
  o.false_bat_probability = view.Double("false_bat_probability", o.false_bat_probability);
  o.false_glove_probability = view.Double("false_glove_probability", o.false_glove_probability);
  o.false_min_size = view.Double("false_min_size", o.false_min_size);
  o.false_max_size = view.Double("false_max_size", o.false_max_size);
  o.false_score_max = view.Double("false_score_max", o.false_score_max);
  detector_internal::CheckAtJsonPath(view, "ObjectDetectorOptions", [&] { o.Check(); });
  return o;
}

}  // namespace lego
