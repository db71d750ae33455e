#include "tracker/players/batter_run_view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/batter_run_fixture.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

using test::ProjectedRun;
using test::RunFrom;

constexpr int kRAnkle = BodyJointSlot(CocoJoint::kRightAnkle);
constexpr int kLAnkle = BodyJointSlot(CocoJoint::kLeftAnkle);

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

}  // namespace
}  // namespace lego
