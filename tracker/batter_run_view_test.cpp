#include "tracker/batter_run_view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tracker/batter_events.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

constexpr int kRAnkle = BodyJointSlot(CocoJoint::kRightAnkle);
constexpr int kLAnkle = BodyJointSlot(CocoJoint::kLeftAnkle);

// A batter's 12 joints in the world (metres) around a stance point, in
// kBodyJoints order (right shoulder, elbow, wrist, left shoulder, elbow,
// wrist, right hip, knee, ankle, left hip, knee, ankle): the right side
// 0.2 m to +x of the stance, the left 0.2 m to -x.
std::array<Eigen::Vector3d, 12> StandingJoints(const Eigen::Vector3d& stance) {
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
BodyJointSeries ProjectedRun(const Camera& camera, const Eigen::Vector3d& stance,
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

Eigen::Vector3d RunFrom(const Eigen::Vector3d& stance) {
  Eigen::Vector3d run = kFirstBaseM - stance;
  run.z() = 0;
  return run.normalized();
}

TEST(BatterRunView, HandWorkedFrontoParallelCamera) {
  // A pinhole camera at hip height (0.9 m) 20 m behind the stance along -y,
  // looking along +y: a vertical metre at the batter spans fy / 20 px, and
  // the run (h_x, h_y) moves the hip point from depth 20 - 0.25 h_y to
  // 20 + 0.25 h_y and across by 0.5 h_x, all at the image centre row.
  const Eigen::Vector3d stance(-0.8, 0.3, 0);
  const Camera cam = Camera::LookAt("front", stance + Eigen::Vector3d(0, -20, 0.9),
                                    stance + Eigen::Vector3d(0, 0, 0.9), 1280, 720, 40);
  const Eigen::Vector3d h = RunFrom(stance);
  // Ankles 0.2 m either side of the stance, on one depth: their pixels are
  // symmetric about the stance's, whose ray meets z = 0.08 right above it.
  const BodyJointSeries batter = ProjectedRun(cam, stance, h, 30, 20, 100, 0);
  const auto view = BatterRunViewFromCamera(cam, batter);
  ASSERT_TRUE(view);
  EXPECT_NEAR(view->stance_m.x(), stance.x(), 1e-9);
  EXPECT_NEAR(view->stance_m.y(), stance.y(), 1e-9);
  EXPECT_EQ(view->stance_m.z(), 0);
  const double f = cam.fx;
  EXPECT_NEAR(view->px_per_m_upright, f / 20, 1e-9);
  const double along = f * 0.25 * h.x() * (1 / (20 - 0.25 * h.y()) + 1 / (20 + 0.25 * h.y())) / 0.5;
  EXPECT_NEAR(view->px_per_m_along_run, along, 1e-9);
  EXPECT_NEAR(view->direction.x(), 1, 1e-12);  // first base lies to the right
  EXPECT_NEAR(view->direction.y(), 0, 1e-12);
}

TEST(BatterRunView, RefusesWhatCannotBeMeasured) {
  const Eigen::Vector3d stance(0.9, 0.2, 0);
  const Eigen::Vector3d h = RunFrom(stance);
  // The runner comes straight at a camera on his path: no image motion.
  const Camera head_on = Camera::LookAt("head_on", stance + 30 * h + Eigen::Vector3d(0, 0, 0.9),
                                        stance + Eigen::Vector3d(0, 0, 0.9), 960, 540, 40);
  EXPECT_FALSE(BatterRunViewFromCamera(head_on, ProjectedRun(head_on, stance, h, 30, 20, 100, 0)));
  // Lying on the ground and looking up: the ankle ray never meets the
  // ground ahead of the camera.
  const Camera below = Camera::LookAt("below", stance + Eigen::Vector3d(0, -10, 0.01),
                                      stance + Eigen::Vector3d(0, 0, 1.5), 960, 540, 60);
  EXPECT_FALSE(BatterRunViewFromCamera(below, ProjectedRun(below, stance, h, 30, 20, 100, 0)));
  // No ankle found in the stance.
  const Camera side =
      Camera::LookAt("side", {23, 8.5, 9.5}, stance + Eigen::Vector3d(0, 0, 0.9), 960, 540, 44);
  BodyJointSeries no_ankles = ProjectedRun(side, stance, h, 30, 40, 100, 0);
  for (auto& v : no_ankles.valid) v[kRAnkle] = v[kLAnkle] = false;
  EXPECT_FALSE(BatterRunViewFromCamera(side, no_ankles));
  BatterRunViewOptions bad;
  bad.min_foreshortening = 0;
  try {
    BatterRunViewFromCamera(side, no_ankles, bad);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("min_foreshortening"), std::string::npos) << e.what();
  }
}

TEST(BatterRunView, FirstStepTowardTheCameraIsFoundAtItsOnset) {
  // A camera high on the first-base side (the high_first preset's place):
  // the runner comes toward it, and his image moves about half as far as a
  // motion across the view would. Run from rest at 6 m/s^2 (a slow starter: a sprinter
  // reaches 9) from frame 60 of 90 at 30 fps;
  // release at frame 30, so the first step is searched in [40, 80].
  const Eigen::Vector3d stance(0.9, 0.2, 0);
  const Camera cam =
      Camera::LookAt("first", {23, 8.5, 9.5}, stance + Eigen::Vector3d(0, 0, 0.9), 960, 540, 44);
  const int onset = 60;
  const BodyJointSeries batter = ProjectedRun(cam, stance, RunFrom(stance), 30, 90, onset, 6);
  const auto view = BatterRunViewFromCamera(cam, batter);
  ASSERT_TRUE(view);
  const double foreshortening = view->px_per_m_along_run / view->px_per_m_upright;
  EXPECT_GT(foreshortening, 0.3);
  EXPECT_LT(foreshortening, 0.7);

  // This slow start reaches leave_body_heights along the run 12 frames after
  // its onset: the window must reach back further than the default 9.
  BatterEventsOptions options;
  options.onset_window = 14;
  const auto with_view = DetectBatterFirstStep(batter, 30, options, &*view);
  ASSERT_TRUE(with_view);
  // Noise free, the stretch before the onset is exactly at rest.
  EXPECT_EQ(with_view->frame, onset);
  EXPECT_EQ(with_view->direction, 1);
  // Along image x the run reaches leave_body_heights only after more than
  // onset_window frames, so the onset lies before the fitted stretch.
  const auto x_only = DetectBatterFirstStep(batter, 30, options);
  if (x_only) {
    EXPECT_GT(x_only->frame, onset + 1);
  }
  BatterEventsOptions off = options;
  off.use_run_view = false;
  const auto ignored = DetectBatterFirstStep(batter, 30, off, &*view);
  EXPECT_EQ(ignored.has_value(), x_only.has_value());
  if (ignored && x_only) {
    EXPECT_EQ(ignored->frame, x_only->frame);
  }
}

}  // namespace
}  // namespace lego
