// The batter's first step measured along his run as the camera sees it
// (BatterEventsOptions::use_run_view), on a hand-made run toward a camera.

#include <gtest/gtest.h>

#include "tests/support/batter_run_fixture.h"
#include "tracker/events/batter_events.h"
#include "tracker/players/batter_run_view.h"

namespace lego {
namespace {

using test::ProjectedRun;
using test::RunFrom;

TEST(BatterFirstStepView, FirstStepTowardTheCameraIsFoundAtItsOnset) {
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
