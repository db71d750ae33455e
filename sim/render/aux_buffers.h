#pragma once

#include <string>

#include "sim/render/renderer.h"

namespace lego {

// The auxiliary ground truth of one frame as an OpenEXR file (through
// OpenImageIO), ZIP-compressed, 32-bit float channels:
//   "depth"          distance in metres along the ray through the pixel centre
//                    to the first surface (not the camera-z depth); +inf for sky
//   "instance_id"    the first mover's instance_id as a float (exact for the
//                    small integers used), -1 for field or sky
//   "ball_coverage"  share in [0, 1] of the pixel's spatial × time samples
//                    whose first hit is the ball
// and the string attributes "legotracker:block" and the int "legotracker:frame"
// (the capture date is fixed, 2000:01:01, so the bytes are reproducible).
// Throws lego::InputError naming the path when it cannot be written.
void WriteAuxExr(const std::string& path, const AuxFrame& aux, const std::string& block, int frame);

// Reads a file written by WriteAuxExr back (depth_m, instance_id, coverage).
// Throws lego::InputError naming the path and the missing channel.
AuxFrame ReadAuxExr(const std::string& path);

}  // namespace lego
