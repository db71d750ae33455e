#pragma once
// Hand-made FMO-C candidates for the ball-tracker tests (header-only; tests
// only).

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "tracker/ball/fmoc.h"

namespace lego::test {

// A 7x7 px, 29 px² candidate centred on (x, y) in the given frame.
inline MotionCandidate BallCandidate(int frame, double x, double y) {
  MotionCandidate c;
  c.frame = frame;
  c.centroid = Eigen::Vector2d(x, y);
  c.box = cv::Rect(static_cast<int>(x) - 3, static_cast<int>(y) - 3, 7, 7);
  c.area_px = 29;
  return c;
}

}  // namespace lego::test
