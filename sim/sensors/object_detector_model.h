#pragma once

// A simulated object detector (a COCO-trained Faster R-CNN stand-in): turns
// the true bat and glove of one block into COCO-style detections per frame
// ("bat" / "glove" boxes with a score), through an error model: the detection
// probability falls with the object's motion blur (the paper's detector lost
// the bat during the swing), the box edges are noisy, the score drops with
// blur, and rare false positives appear anywhere in the image.

#include <cstdint>
#include <vector>

#include "sim/sensors/object_detector_options.h"
#include "sim/truth/truth.h"
#include "tracker/core/camera.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/pose_types.h"

namespace lego {

// Blur length of the bat in frame `frame`, px: the longer of the knob's and
// the tip's streaks (image speed from frames frame−1 and frame+1 × shutter);
// 0 without a bat in the frame. With the bat's diameter in px, the quantity
// the detection curve is a function of.
double BatBlurLengthPx(const BlockTruth& block, int frame, double fps, double shutter_s);

// Detections of frame `frame` of `block` (0 <= frame < block.frames.size()):
// at most one true bat, one true glove, and the false positives, in that
// order. A pure function of (block's frames frame−1..frame+1, camera, options,
// seed, block.name, frame): every draw comes from a pcg32 stream keyed by
// (seed, block name, frame, object), so frames may be simulated in any order
// or on any thread with the same result. An object is detectable only when a
// part of it is in the image (the bat: knob or tip in the image; the glove:
// its centre) and in front of the camera. Calls options.Check().
std::vector<Detection> SimulateObjectFrame(const BlockTruth& block, int frame, const Camera& camera,
                                           const ObjectDetectorOptions& options, uint64_t seed);

// SimulateObjectFrame for every frame of the block, concatenated in frame
// order.
std::vector<Detection> SimulateObjectDetector(const BlockTruth& block, const Camera& camera,
                                              const ObjectDetectorOptions& options, uint64_t seed);

}  // namespace lego
