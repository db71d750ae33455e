#pragma once

// Player localization (the paper's appendix A, "Player localization"): which
// of a frame's estimated people is the target player. Each person is
// represented by the box over its found shoulders, hips, knees and ankles
// (TorsoLegBox); the target of frame t is the person whose box has the
// highest IoU with the target's box of frame t-1, provided it exceeds
// theta_min_iou; the frame is missing when no one does, or when more than one
// person exceeds theta_max_iou (the pose estimator has mixed two people up:
// skip the frame rather than risk a swap). Candidates are first restricted to
// people whose box centre lies in the padded region of interest around the
// previous target box (the paper's ROI, appendix A "Pose estimation").
//
// The poses come from a whole-frame pose estimator, so the ROI only restricts
// the candidates here; it is built from the previous target's TorsoLegBox
// rather than from all 18 joints as in the paper.

#include <string>
#include <vector>

#include "tracker/core/pose_types.h"

namespace lego {

// Parameters of the localization. The paper's IoU thresholds; the rest are
// this project's defaults: the ROI padding scales with the torso-leg box
// (half its larger side; the paper pads by a fixed a, 30 px in its authors'
// setting), and the aspect widening, partial-pose reference, second match,
// re-acquisition and tie rules below (scenes/profiles/paper.json turns them
// off; docs/cli.md, "The paper profile", shows what each gains).
struct LocalizationOptions {
  // A person is the target only when its IoU with the previous target box is
  // > theta_min_iou (in [0, 1)). Lower follows faster motion and survives
  // longer gaps (the previous box is the last one seen), but may pick up a
  // neighbour when the target is not detected; higher loses the target when
  // it moves a lot between frames (low fps, running).
  double theta_min_iou = 0.1;
  // The frame is missing when more than one candidate has IoU >
  // theta_max_iou (in [theta_min_iou, 1]). Lower skips more frames where
  // players overlap (batter, catcher, umpire); 1 disables the check.
  double theta_max_iou = 0.5;
  // ROI: the previous target box grown on every side by
  // max(roi_padding_fraction * max(width, height), roi_min_padding_px).
  // A candidate whose box centre lies outside it is not considered.
  // roi_padding_fraction >= 0; with 0.5 the centre may lie at least one box
  // size (along each axis) from the previous centre. A same-sized box with
  // IoU > 0.1 has its centre within 0.82 box sizes along each axis, so this
  // never rejects such a person; it drops people of very different size whose
  // box merely overlaps (a large stray or merged detection, someone far
  // behind). Smaller values restrict more, 0 only keeps centres inside the
  // previous box. roi_min_padding_px >= 0 keeps the ROI usable for tiny,
  // distant players (the authors used 30 px at their resolution; 0 keeps the
  // ROI resolution independent).
  // The defaults are the paper's (its authors' a = 30 px): on the ablation
  // plays half the box size changed no score.
  double roi_padding_fraction = 0;
  double roi_min_padding_px = 30;

  // Before any IoU is taken, a box narrower than iou_min_aspect times its
  // height is widened about its centre to that width (in [0, 1]; 0 keeps the
  // boxes). A player cut by the image's edge gives a sliver a few pixels
  // wide, whose IoU with the next frame's box drops to zero with a few
  // pixels of motion (a pitcher stepping into view from the edge is lost for
  // good). Higher makes overlap with a neighbour, or with the other half of
  // a pose the estimator split in two, more likely: at 0.4 the upper half of
  // a split pitcher beside his reference was taken and the pitcher lost for
  // 32 frames on a sampled play; 0.25 keeps the sliver and not that.
  double iou_min_aspect = 0.25;
  // A found target is the next frame's reference only when its pose is
  // complete enough: at least min_reference_joints of the 8 torso-leg
  // joints (in [2, 8]) found, and a box at least keep_reference_height times
  // the previous reference's height (in [0, 1]; 0: any height). Otherwise
  // the pose estimator has found only part of him (his shoulders, one leg):
  // a box 13-17 px high would make the next frame's ROI and IoU miss the
  // whole player for good, so the previous reference is only moved sideways
  // to the partial box's centre column, which still follows him. A real
  // change of height between frames is far smaller: over 39,600 frame pairs
  // of pitchers and batters on four sampled 30 fps sets, the true torso-leg
  // box never shrank below 0.85 of the previous frame's. At 0.5 a pitcher's
  // upper half (0.51 and 0.65 of his height) became the reference on two
  // fresh plays and he was lost for 58 and 23 frames. Lower takes more
  // partial poses for the player; higher keeps a stale height through a
  // fast change of size (at lower fps).
  int min_reference_joints = 4;
  double keep_reference_height = 0.75;
  // When a frame finds no one against the reference (nobody in its ROI, or
  // no IoU above theta_min_iou) and the previous frame's target was such a
  // partial pose, the frame is decided once more against that partial box:
  // a pose estimator that finds only part of a player tends to find the same
  // part next frame, and a small box inside the full-height reference has
  // an IoU below theta_min_iou with it. On the default 120 fps play the
  // striding pitcher seen from the first-base side was missed in 7 frames
  // without this, 2 with it (as with every partial box as reference). false:
  // the reference alone.
  bool match_partial_pose = true;
  // Re-acquiring a target seen only in part: a player at the image's edge
  // (or half hidden) gives a narrow box, and once he steps fully into view
  // his box overlaps that sliver with IoU below theta_min_iou, so the track
  // would stay lost for good. When a frame finds no target by IoU (nobody in
  // the ROI or no IoU above theta_min_iou), the person whose box covers at
  // least reacquire_min_cover (in (0, 1]; 0 disables) of the previous target
  // box and is at least reacquire_min_growth (>= 1) times its area is taken
  // instead; two such people make the frame ambiguous. The growth condition
  // keeps a same-sized neighbour who merely overlaps the last box (the
  // catcher behind the batter) from being taken for the target.
  // Off by default (0, the paper's): on the ablation plays it changed no
  // score; 0.8 re-acquires a player who steps into view from the edge.
  double reacquire_min_cover = 0;
  double reacquire_min_growth = 2;
  // Two people with the same, best IoU make the frame ambiguous (missing):
  // the pose list's order carries no identity (a duplicated entry, two
  // boxes clipped alike at the image's edge). False takes the first of them
  // (the authors' code).
  // Default false: on the ablation plays ties changed no score.
  bool ties_ambiguous = false;

  // Throws lego::InputError naming the field and the broken constraint.
  void Check() const;
};

// Why a frame has no target.
enum class LocalizationMiss {
  kNone,           // found
  kNoPersonInRoi,  // no person with a torso-leg box centred in the ROI
  kBelowMinIou,    // candidates in the ROI, none with IoU > theta_min_iou
  kAmbiguous,      // more than one candidate with IoU > theta_max_iou, or an
                   // exact tie for the highest IoU (list order carries no
                   // identity, so it must not decide)
};

// "found", "no_person_in_roi", "below_min_iou", "ambiguous".
const char* LocalizationMissName(LocalizationMiss miss);

// The target in one frame.
struct LocalizedFrame {
  int frame = 0;
  // Index into that frame's PoseFrame::people, -1 when missing.
  int person_index = -1;
  // The chosen person and its TorsoLegBox (meaningful only when found).
  PersonPose pose;
  PixelBox box;
  // IoU of `box` with the box it was matched against: the reference (the
  // start box at the start), or the previous frame's partial box
  // (LocalizationOptions::match_partial_pose).
  double iou = 0;
  LocalizationMiss miss = LocalizationMiss::kNoPersonInRoi;
  // How many people of the frame were candidates (box centre in the ROI).
  int candidates = 0;

  bool Found() const { return person_index >= 0; }
};

// The target over a whole video: frames[n].frame == n for every frame of the
// pose input.
struct LocalizedTrack {
  std::vector<LocalizedFrame> frames;
  int start_frame = 0;
  PixelBox start_box;

  int NumFound() const;
};

// Tracks the person that `start_box` (the start hint, e.g. the paper's
// metadata box) marks in frame `start_frame`: that frame is decided like any
// other with start_box as the previous target box (so the chosen person is
// the one whose TorsoLegBox has the highest IoU with the hint, above
// theta_min_iou and unambiguous), then the track runs forward to the last
// frame and backward to frame 0. A missing frame keeps the last target box as
// "previous"; a found pose that is not complete enough (min_reference_joints,
// keep_reference_height) only moves it sideways.
// Costs O(people) per frame.
//
// `poses[n].frame` must equal n (ReadPoses gives that); start_frame must be a
// frame of `poses` and start_box non-empty, else InputError.
LocalizedTrack LocalizePlayer(const std::vector<PoseFrame>& poses, const PixelBox& start_box,
                              int start_frame, const LocalizationOptions& options = {});

}  // namespace lego
