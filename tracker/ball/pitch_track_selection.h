#pragma once

// Which of GBCV's ball tracks is the pitch. In a play with a batted ball (or a
// throw back to the mound) the longest track is often not the pitch: a ball
// hit into the outfield stays in view far longer. With a calibrated camera the
// pitch is known to run along the image of the mound–plate corridor, from the
// mound toward the plate; without one, it is the earliest of the long tracks.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tracker/ball/gbcv.h"
#include "tracker/core/camera.h"

namespace lego {

struct PitchSelectionOptions {
  // False: GBCV's best track is the pitch, whatever it is (the paper, whose
  // GBCV keeps one trajectory). True: the rules below choose among all the
  // tracks GBCV found; the pitcher's arm, the bat, a batted ball and the
  // ball's shadow also make tracks.
  bool enabled = true;
  // The corridor's ends in the world (m): a typical release point and the
  // centre of the plate's front edge at mid-zone height. The image segment
  // between their projections is what a pitch follows.
  Eigen::Vector3d release_point_m{0.0, 16.8, 1.8};
  Eigen::Vector3d plate_point_m{0.0, 0.4318, 0.8};
  // Largest angle between the track's first-to-last direction and the
  // corridor's mound-to-plate direction in the image. Breaking pitches bend
  // and side cameras see the corridor foreshortened, so a pitch deviates by
  // up to ~20°; a batted ball goes back up the corridor (~180°) or across it.
  double max_direction_deviation_deg = 35;
  // A track point is inside the corridor when its distance from the image
  // segment is at most this fraction of the segment's length and its
  // position along it lies in [-margin, 1 + margin]. Wide enough for a pitch
  // released a metre off the centre line or a camera's lens distortion.
  double max_offset_fraction = 0.25;
  double along_margin = 0.25;
  // Share of a track's points that must lie inside the corridor (0, 1].
  double min_inside_share = 0.8;
  // A corridor track must move along the corridor at least as fast as a
  // pitch that crosses it in this many seconds (> 0; 0.8 s is a 45 mph
  // pitch), from its first to its last point at the camera's fps (not
  // checked when the camera has no fps). The pitcher's stride and arm also
  // move toward the plate in the image, at a tenth of a pitch's speed, and
  // before it. Larger admits slower tracks.
  double max_corridor_seconds = 0.8;
  // A corridor track must start within this fraction of the corridor from
  // its release end (position along it in [-along_margin, this]): the pitch
  // is detected soon after the release, while a ball going on past the plate
  // in the pitch's direction (a foul tip, a ball hit back) starts near the
  // plate and can stay in view longer than the pitch. 1 + along_margin
  // disables the check.
  double max_first_along = 0.5;
  // Without a camera: tracks with at least this share of the longest track's
  // points compete, and the earliest wins (the pitch precedes any batted
  // ball). 1 picks the longest, as the paper's GBCV alone does.
  double min_length_share_uncalibrated = 0.5;
  // Among the tracks that compete (corridor tracks; without a camera the long
  // tracks), those brighter than what they pass over (mean
  // BallTrack2d::MeanContrast() > 0) win over darker ones, whatever their
  // length: in sunlight the ball's shadow runs along the corridor beside the
  // ball, and from behind the plate it is often the longer track. False: a
  // dark track can win (a ball darker than its background, e.g. against a
  // white wall or snow).
  bool prefer_bright_tracks = true;

  // Throws InputError naming the field: angles in (0, 180], fractions and
  // shares in (0, 1], margin >= 0, points finite.
  void Check() const;
};

struct PitchTrackChoice {
  BallTrack2d track;  // empty when there are no tracks
  int index = -1;     // into the tracks argument
  // "corridor" (a track passed the corridor test), "longest" (with a camera,
  // none passed: the longest is kept), "earliest_long" (no camera), "none".
  std::string method = "none";
};

// Picks the pitch among `tracks` (as TrackAllBallCandidates returns them,
// best first). With `camera`: the longest track passing the corridor test,
// else the longest; without: the earliest of the long tracks; bright tracks
// first when options.prefer_bright_tracks. Never throws
// for well-formed tracks; throws InputError when options.Check() fails.
PitchTrackChoice SelectPitchTrack(const std::vector<BallTrack2d>& tracks, const Camera* camera,
                                  const PitchSelectionOptions& options);

}  // namespace lego
