#pragma once
// The error model of the simulated pose estimator as the scene's
// "detectors"/"pose" sets it: a plain value type, parsed once into the Scene
// (sim/sensors/pose_detector_model.h simulates with it).

#include <array>

#include "tracker/core/coco_joints.h"
#include "tracker/core/json_reader.h"

namespace lego {

// Per-joint base miss probabilities (COCO-18 order), near the rates the paper
// observed with OpenPose on broadcast video (sec. "Pose estimation": eyes or
// nose missing in more than 60 % of the frames, wrists in 28 %, elbows in about
// 10 %, the rest rarely). Those are averages over whole clips that include
// blurred frames, so the sharp-frame bases here sit a little below them
// (wrist 0.25, elbow 0.09) and blur adds the rest.
inline constexpr std::array<double, kNumCocoJoints> kDefaultJointMissProbability = {
    0.50,              // nose
    0.02,              // neck
    0.03, 0.09, 0.25,  // right shoulder, elbow, wrist
    0.03, 0.09, 0.25,  // left shoulder, elbow, wrist
    0.03, 0.04, 0.05,  // right hip, knee, ankle
    0.03, 0.04, 0.05,  // left hip, knee, ankle
    0.55, 0.55,        // right eye, left eye
    0.60, 0.60,        // right ear, left ear
};

struct PoseDetectorOptions {
  // --- Joints of the true people ---------------------------------------
  // Gaussian pixel noise of a found joint, px, independent per coordinate.
  // Larger values stress the tracker's filtering; OpenPose is typically off
  // by a few px on a 150 px tall player.
  double noise_sigma_px = 2.0;
  // Extra noise per px of blur: the coordinate sigma is
  // sqrt(noise_sigma_px² + (blur_noise_fraction · blur_px)²). A smeared limb
  // is located less precisely; 0 makes noise independent of blur.
  double blur_noise_fraction = 0.1;
  // Probability that a sharp, visible joint is not found, per COCO-18 joint.
  std::array<double, kNumCocoJoints> miss_probability = kDefaultJointMissProbability;
  // Blur makes joints disappear: with blur_px the length of the joint's streak
  // over the exposure (image speed from the neighbouring frames × shutter),
  //   p_miss = 1 − (1 − p_base) · exp(−blur_px / blur_scale_px).
  // Smaller scales lose fast limbs sooner (the paper's gaps at the release).
  // 0 turns the blur effect off.
  double blur_scale_px = 15.0;
  // Base miss probability of an occluded joint (something lies between the
  // camera and it); the joint uses max(this, its own base) in the formula
  // above. OpenPose guesses many hidden joints, so this is high but not 1.
  double occluded_miss_probability = 0.7;
  // Confidence of a found joint:
  //   clamp(confidence_sharp · exp(−blur_px / confidence_blur_scale_px)
  //         · (occluded ? occluded_confidence_factor : 1)
  //         + confidence_sigma · N(0, 1), confidence_min, 1).
  // confidence_min > 0, since confidence 0 means "not found".
  // confidence_blur_scale_px = 0 turns the blur effect off.
  double confidence_sharp = 0.85;
  double confidence_blur_scale_px = 30.0;
  double occluded_confidence_factor = 0.6;
  double confidence_sigma = 0.08;
  double confidence_min = 0.05;
  // A person is reported only with at least this many found joints
  // (OpenPose's own minimum is 3 body parts); 1..18.
  int min_joints_per_person = 3;

  // --- Merges -----------------------------------------------------------
  // Two true people whose true boxes (box_px) overlap with IoU above
  // merge_iou_threshold come out, with probability merge_probability per
  // frame, as one person whose every joint is taken from one or the other
  // (each with probability 1/2; from the other when the chosen one missed
  // it): the batter fused with the umpire of the paper's fig. "localize".
  // Pairs are considered from the largest IoU down; a person merges at most
  // once per frame. merge_probability = 0 turns merging off.
  double merge_iou_threshold = 0.3;
  double merge_probability = 0.25;

  // --- Identity ---------------------------------------------------------
  // List each frame's people in random order (an estimator's order carries
  // no identity). false keeps truth order (merged people in the place of the
  // first, spectators last), for debugging.
  bool shuffle_people = true;

  // --- Spectators (false people) ------------------------------------------
  // Each block has spectator_count spectators at fixed places in the stands,
  // each reported in a frame with probability spectator_presence (so the
  // number of extra people per frame is Binomial(count, presence)). A
  // spectator is a small upright figure whose box centre lies in the rows
  // [spectator_band_top, spectator_band_bottom] × image height (the stands'
  // band; pick it from the camera view), anywhere across the width, its
  // height a uniform fraction of the image height in
  // [spectator_min_height, spectator_max_height]. Its joints each miss with
  // spectator_joint_miss_probability (or lie outside the image) and get
  // confidence × spectator_confidence_factor. count = 0 turns them off.
  int spectator_count = 6;
  double spectator_presence = 0.3;
  double spectator_band_top = 0.0;
  double spectator_band_bottom = 0.2;
  double spectator_min_height = 0.04;
  double spectator_max_height = 0.09;
  double spectator_joint_miss_probability = 0.35;
  double spectator_confidence_factor = 0.6;

  // No noise, no misses (every in-image joint found, exactly at its true
  // pixel, confidence 1), no merges, no spectators, truth order.
  static PoseDetectorOptions Perfect();

  // Throws InputError naming the field ("PoseDetectorOptions.<field>", per
  // joint "PoseDetectorOptions.miss_probability.<joint>") unless: noise,
  // blur fraction and scales finite and >= 0; probabilities in [0, 1];
  // confidence_sharp in (0, 1], confidence_min in (0, 1],
  // occluded_confidence_factor and spectator_confidence_factor in (0, 1],
  // confidence_sigma >= 0; merge_iou_threshold in [0, 1);
  // min_joints_per_person in [1, 18]; spectator_count in [0, 1000];
  // 0 <= band_top <= band_bottom <= 1; 0 < min_height <= max_height <= 1.
  void Check() const;
};

// Reads a "detectors"/"pose" object of a scene file. Every key is optional
// and overrides a default; "preset": "perfect" starts from Perfect() instead
// of the defaults ("default" is the defaults). "miss_probability" is an
// object of COCO joint names ("nose", "right_wrist", ...) to probabilities,
// the joints not named keeping their default. Throws InputError naming the
// file and JSON path: unknown keys or joint names, wrong types, and every
// Check() failure (at the offending field's path).
PoseDetectorOptions PoseDetectorOptionsFromJson(const JsonView& view);

}  // namespace lego
