#pragma once
// A batter that stands, then runs toward first base, projected into a camera:
// the hand-made input of the run-view and first-step tests.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>

#include "tracker/core/camera.h"
#include "tracker/core/field_geometry.h"
#include "tracker/players/body_joint_series.h"

namespace lego::test {

// A batter's 12 joints in the world (metres) around a stance point, in
// kBodyJoints order (right shoulder, elbow, wrist, left shoulder, elbow,
// wrist, right hip, knee, ankle, left hip, knee, ankle): the right side
// 0.2 m to +x of the stance, the left 0.2 m to -x.
inline std::array<Eigen::Vector3d, 12> StandingJoints(const Eigen::Vector3d& stance) {
  const double arm[3] = {1.45, 1.15, 0.95}, leg[3] = {0.95, 0.50, 0.08};
  std::array<Eigen::Vector3d, 12> joints;
  for (int k = 0; k < 3; ++k) {
    joints[k] = stance + Eigen::Vector3d(0.2, 0, arm[k]);
    joints[3 + k] = stance + Eigen::Vector3d(-0.2, 0, arm[k]);
    joints[6 + k] = stance + Eigen::Vector3d(0.2, 0, leg[k]);
    joints[9 + k] = stance + Eigen::Vector3d(-0.2, 0, leg[k]);
  }
  return joints;
}

// The batter projected into `camera` over `frames` frames at `fps`: at rest
// at `stance`, then from frame `onset` every joint moves along the
// horizontal unit direction `run` by accel / 2 * (t - onset / fps)^2 metres
// (a run from rest with constant acceleration).
inline BodyJointSeries ProjectedRun(const Camera& camera, const Eigen::Vector3d& stance,
                                    const Eigen::Vector3d& run, double fps, int frames, int onset,
                                    double accel) {
  const std::array<Eigen::Vector3d, 12> standing = StandingJoints(stance);
  BodyJointSeries s;
  s.fps = fps;
  for (int t = 0; t < frames; ++t) {
    const double tau = std::max(0.0, (t - onset) / fps);
    const Eigen::Vector3d offset = 0.5 * accel * tau * tau * run;
    std::array<Eigen::Vector2d, 12> px;
    std::array<bool, 12> ok;
    for (int j = 0; j < 12; ++j) {
      const auto p = camera.ProjectToPixel(standing[j] + offset);
      EXPECT_TRUE(p);
      px[j] = p ? *p : Eigen::Vector2d::Zero();
      ok[j] = p.has_value();
    }
    s.px.push_back(px);
    s.valid.push_back(ok);
  }
  return s;
}

inline Eigen::Vector3d RunFrom(const Eigen::Vector3d& stance) {
  Eigen::Vector3d run = kFirstBaseM - stance;
  run.z() = 0;
  return run.normalized();
}

}  // namespace lego::test
