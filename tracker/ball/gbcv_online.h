#pragma once

// GBCV as the paper's authors' code runs it (REFERENCE.md, "The authors'
// code, where it differs from a reading of the paper"): online, frame by
// frame, greedy. With no ball yet, the best triple of the last three frames
// whose confidence C exceeds the threshold starts a segment; each new frame
// then adds the child of the segment's last ball with the highest C above
// the threshold; when none qualifies the segment ends, and it joins the
// trajectory only when the mean of its step directions (unit vectors)
// differs from the trajectory's mean step direction by less than
// merge_slope_tolerance. Frames already in the trajectory are not added
// twice. Selected with GbcvOptions::method = kOnline; the global chain
// search in gbcv.h is this project's default.

#include <vector>

#include "tracker/ball/fmoc.h"
#include "tracker/ball/gbcv.h"

namespace lego {

// The trajectory (empty when no segment was ever started, or when it has
// fewer than options.min_track_length points). Uses of `options`:
// min_dist_px and max_dist_px bound an edge (min < distance <= max),
// slope_weight, distance_weight and confidence_threshold define a ball
// triple, merge_slope_tolerance the segment rule, split_by_contrast_sign
// and contrast_sign_margin gate edges as in the global search; the gap
// merge options do not apply (the segment rule replaces them). A point's
// confidence is the mean C of its segment's triples that contain it; the
// track's, the mean C over the triples of the segments kept. Throws
// lego::InputError on bad options or a candidate whose frame field is not
// its list index.
BallTrack2d TrackBallOnline(const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
                            const GbcvOptions& options);

}  // namespace lego
