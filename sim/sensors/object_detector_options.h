#pragma once
// The error model of the simulated object detector as the scene's
// "detectors"/"objects" sets it: a plain value type, parsed once into the Scene
// (sim/sensors/object_detector_model.h simulates with it).

#include "tracker/core/json_reader.h"

namespace lego {

struct ObjectDetectorOptions {
  // --- Bat ----------------------------------------------------------------
  // Probability of detecting the bat in a frame:
  //   p = bat_sharp_probability · exp(−blur / (bat_blur_scale_diameters · diameter_px)),
  // blur the longer of the knob's and the tip's streaks over the exposure, px
  // (BatBlurLengthPx), diameter_px the bat's diameter 2 · bat_radius_m seen at
  // its depth (fx · 2r / z). Measuring the streak in bat diameters makes the
  // curve independent of the image resolution and framing: what hides a thin
  // moving object is how far it is smeared relative to its own width.
  // The paper's Faster R-CNN "reliably" found a still bat but only 22.3 % of
  // the swing frames, mostly at the start (its 66.8 % includes FMO-C, which
  // the tracker runs itself on the video). With these defaults the play
  // scene's in-play swing filmed at 30 fps with a 1/60 s shutter is detected
  // in 20–26 % of the frames from swing start to 0.15 s after contact (both
  // blocks, both batter sides; 13–28 % for a missed swing, 31–38 % at 60 fps
  // and 1/120 s); the shipped 120 fps, 2 ms scenes blur the bat far less
  // (≈ 65 %).
  // bat_blur_scale_diameters = 0 turns the blur effect off.
  double bat_sharp_probability = 0.9;
  double bat_blur_scale_diameters = 1.0;
  // The bat's box: the box of its projected knob and tip grown on every side
  // by bat_radius_m seen at the bat's depth, clipped to the image. Default
  // the barrel radius of sim/physics/bat_swing.h. > 0.
  double bat_radius_m = 0.0333;

  // --- Glove --------------------------------------------------------------
  // As for the bat, with the glove centre's streak and the glove's diameter
  // (2 · glove_radius_m at its depth). The paper's detector found the glove
  // in 62 % of the frames of a mostly still catcher.
  double glove_sharp_probability = 0.62;
  double glove_blur_scale_diameters = 1.0;
  // Box: a square of half side fx · glove_radius_m / z around the glove pixel
  // (Play::kGloveRadiusM), clipped to the image. > 0.
  double glove_radius_m = 0.13;

  // --- Boxes and scores ---------------------------------------------------
  // Gaussian noise of each box edge, as a fraction of the box's width (left,
  // right) or height (top, bottom). The noisy box is re-ordered and clipped
  // to the image.
  double box_noise_fraction = 0.05;
  // Score of a true detection:
  //   clamp(score_sharp · exp(−blur / (score_blur_scale_diameters · diameter_px))
  //         + score_sigma · N(0, 1), score_min, 1)
  // (blur and diameter of the object, as above).
  // score_min is the detector's reporting threshold: nothing below it is
  // written. The default 0.6 is the tracker's bat threshold, so every bat
  // written counts and the probability curve above is what the tracker sees.
  // score_blur_scale_diameters = 0 turns the blur effect off.
  double score_sharp = 0.92;
  double score_blur_scale_diameters = 5.0;
  double score_sigma = 0.04;
  double score_min = 0.6;

  // --- False positives ----------------------------------------------------
  // Per frame, a false "bat" appears with probability false_bat_probability
  // and a false "glove" with false_glove_probability, centred anywhere in the
  // image, a box whose width and height are uniform fractions of the image
  // height in [false_min_size, false_max_size], with a score uniform in
  // [score_min, false_score_max].
  double false_bat_probability = 0.01;
  double false_glove_probability = 0.01;
  double false_min_size = 0.02;
  double false_max_size = 0.08;
  double false_score_max = 0.8;

  // Every bat and glove with a part in the image detected, box exact (the
  // geometric box above), score 1, no false positives.
  static ObjectDetectorOptions Perfect();

  // Throws InputError naming the field ("ObjectDetectorOptions.<field>")
  // unless: probabilities in [0, 1]; blur scales, noise fraction and
  // score_sigma finite and >= 0; radii finite and > 0; score_sharp in (0, 1]; score_min in (0, 1];
  // 0 < false_min_size <= false_max_size <= 1; false_score_max in
  // [score_min, 1].
  void Check() const;
};

// Reads a "detectors"/"objects" object of a scene file: every key optional
// and overriding a default, "preset": "perfect" starting from Perfect()
// ("default": the defaults). Throws InputError naming the file and JSON path
// for unknown keys, wrong types and every Check() failure (at the field).
ObjectDetectorOptions ObjectDetectorOptionsFromJson(const JsonView& view);

}  // namespace lego
