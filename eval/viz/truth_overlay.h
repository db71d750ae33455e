#pragma once

#include <opencv2/core.hpp>

#include "sim/truth/truth.h"

namespace lego {

// Draws one block's truth for one frame over its image: each person's COCO-18
// skeleton (occluded joints hollow), person boxes, the bat from knob to tip,
// the glove and the ball's streak. For looking at what the simulator made.
void DrawTruthOverlay(const BlockTruth& block, int frame, cv::Mat* bgr);

}  // namespace lego
