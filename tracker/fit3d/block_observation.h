#pragma once

#include <Eigen/Core>

namespace lego {

// One 2D ball observation in one camera block: what every trajectory fit
// takes.
struct BlockObservation {
  int block = 0;      // index into the cameras vector
  double time_s = 0;  // scene time of the observation (include the rolling-shutter row delay)
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

}  // namespace lego
