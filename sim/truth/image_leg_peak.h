#pragma once

// The pitcher's leg peak in one block's image: the paper's definition of the
// refined first movement (appendix C.3, f^h: the frame where the mean y of
// both knees and ankles is smallest, i.e. the leg is highest in the image),
// evaluated on the exact projected joints of the truth. The world-height peak
// of the stride knee (event pitcher_leg_peak) is not it: the camera sees
// height mixed with depth and sideways motion, a few frames apart at 120 fps.

#include <optional>
#include <string>

#include "sim/truth/truth_records.h"

namespace lego {

// Mean image y of the right and left knee and ankle of `person` (COCO-18,
// exact projections); nullopt when one of them does not project (behind the
// camera).
std::optional<double> MeanLegImageY(const PersonFrameTruth& person);

// The frame h in [first_frame, last_frame] ∩ [0, frames) with the smallest
// MeanLegImageY of the person with `role` (ties: the earliest). Status:
// kNoLegs when no frame of the range has that person's legs projected;
// kPeakAtWindowEdge when h is the first or the last frame of the clipped range
// (the peak may lie outside it); kLegsOutOfView when a knee or ankle is not
// in the image at h; else kScorable.
ImageLegPeakTruth FindImageLegPeak(const BlockTruth& block, const std::string& role,
                                   int first_frame, int last_frame);

// The pitcher's image leg peak of block `block_index`, searched over the
// delivery's leg lift in that block: from the frame of the true
// pitcher_first_movement to the frame of pitcher_foot_plant. kNoLegs when the
// truth lacks either event.
ImageLegPeakTruth PitcherImageLegPeak(const Truth& truth, size_t block_index);

}  // namespace lego
