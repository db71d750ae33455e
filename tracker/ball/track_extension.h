#pragma once

// Growing the chosen ball track along its own predicted path. GBCV admits a
// point only inside a ball triple of three consecutive frames, so wherever
// FMO-C misses every other frame (a slow, small ball in front of the pitcher
// right after release, seen from behind the plate; a ball at the plate among
// the batter and catcher) the ball's candidates are there but no triple joins
// them. Once the pitch is known, its fitted path predicts where the ball is in
// those frames far better than a triple can, so this stage takes the nearest
// candidate to the prediction within a gate: it fills the track's inner gaps
// and extends both ends until a run of frames holds no candidate on the path.
// Not in the paper; `extension.enabled = false` gives GBCV's track alone.

#include <vector>

#include "tracker/ball/fmoc.h"
#include "tracker/ball/gbcv.h"

namespace lego {

struct TrackExtensionOptions {
  bool enabled = true;
  // Track points fitted (least squares, quadratic in the frame number per
  // image axis; linear with fewer than 5 points) to predict a frame: the
  // nearest ones in time. More averages the centroid noise of small
  // candidates away but bends less with perspective; >= 2.
  int fit_points = 8;
  // A candidate is accepted when its centroid lies within
  // max(gate_min_px, gate_step_share * predicted image step per frame) of the
  // prediction. The floor covers the centroid noise of a 4-10 px component
  // (about a pixel) plus the extrapolation error over a few frames; the share
  // lets the gate grow with a fast ball. Wider gates pick up clutter beside the
  // path (the pitcher's glove, the batter's hands): 3.5 px lost points from
  // behind the plate, 2.5 px missed the ball of a jittering camera at
  // 640x360. gate_min_px > 0, gate_step_share >= 0.
  double gate_min_px = 3;
  double gate_step_share = 0.2;
  // An end grows across at most this many consecutive frames with no
  // candidate in the gate (>= 1); one more ends it. Small: the prediction
  // degrades quickly past the last point, and before the release the ball is
  // in the hand.
  int max_missing_frames = 3;
  // A candidate qualifies only when its area is at most this many times the
  // median area of the track's own (GBCV) points (>= 1). Right before the
  // release the ball is in the hand and FMO-C sees ball and hand as one blob
  // several times the ball's size; after the catch, ball and glove. 0 turns
  // the check off.
  double max_area_ratio = 2.5;
  // With gbcv.split_by_contrast_sign (passed as the argument below), only
  // candidates of the track's contrast sign qualify, so the ball's shadow,
  // which runs beside it, is never taken.

  // Throws InputError naming the field and the broken constraint.
  void Check() const;
};

// What the extension added, for the log and track.json.
struct TrackExtensionStats {
  int filled_inner = 0;  // points added inside the track's frame span
  int added_before = 0;  // points added before its first frame
  int added_after = 0;   // points added after its last frame
  int Total() const { return filled_inner + added_before + added_after; }
};

// `track` with the extension's points added (BallObservation::extended true,
// confidence 0: no ball triple vouches for them). Candidates are taken from
// candidates_per_frame whatever track GBCV gave them to, at most one per
// frame; frames the track already has are kept as they are. Deterministic.
// Returns the track unchanged when it has fewer than 3 points or when
// !options.enabled. `split_by_contrast_sign` and `contrast_sign_margin` come
// from the GBCV options, so that the track's points and the added ones follow
// one polarity rule. Throws InputError when options.Check() fails.
BallTrack2d ExtendBallTrack(const BallTrack2d& track,
                            const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
                            const TrackExtensionOptions& options, const GbcvOptions& gbcv,
                            TrackExtensionStats* stats = nullptr);

}  // namespace lego
