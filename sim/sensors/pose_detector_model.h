#pragma once

// A simulated 2D pose estimator (OpenPose COCO-18 stand-in): turns the true
// people of one block into what an estimator reports per frame, through an
// error model of pixel noise, joints missed (more when the limb blurs, mostly
// when occluded, always outside the image), a confidence per joint, people
// merged into one when their boxes overlap, spectators in the stands reported
// as extra people, and no identity (people listed in random order).

#include <array>
#include <cstdint>
#include <vector>

#include "sim/sensors/pose_detector_options.h"
#include "sim/truth/truth.h"
#include "tracker/core/camera.h"
#include "tracker/core/coco_joints.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/pose_types.h"

namespace lego {

// What the estimator reports in frame `frame` of `block` (0 <= frame <
// block.frames.size()), a pure function of (block's frames frame−1..frame+1,
// camera.fps, camera.shutter_s, camera.width, camera.height, options, seed,
// block.name, frame): every draw comes from a pcg32 stream keyed by (seed,
// block name, frame, person role and index, joint), so frames may be
// simulated in any order or on any thread with identical results. A true
// person is followed across frames by its index in FrameTruth::people (and
// must keep its role there) to measure joint blur. Joints outside the image
// (or behind the camera) are never found; found pixels are clamped to the
// image. People with fewer than min_joints_per_person found joints are left
// out. Calls options.Check().
PoseFrame SimulatePoseFrame(const BlockTruth& block, int frame, const Camera& camera,
                            const PoseDetectorOptions& options, uint64_t seed);

// SimulatePoseFrame for every frame of the block, in frame order.
std::vector<PoseFrame> SimulatePoseDetector(const BlockTruth& block, const Camera& camera,
                                            const PoseDetectorOptions& options, uint64_t seed);

}  // namespace lego
