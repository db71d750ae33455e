#include "tracker/pipeline/tracker_options_source.h"

#include <gtest/gtest.h>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

// The default play's block behind home plate (scenes/default.json).
Camera HighHome() {
  Camera c = Camera::LookAt("high_home", {0.6, -22.0, 13.0}, {0.0, 6.5, 0.2}, 960, 540, 32);
  c.fps = 120;
  c.shutter_s = 0.002;
  return c;
}

TEST(TrackerOptionsSource, UncalibratedBlocksGetThePlainDefaultsAndOverlays) {
  TrackerOptionsSource source;
  source.Overlay({{"gbcv", {{"confidence_threshold", 1.7}}}}, "a.json");
  const TrackerOptions o = source.Resolve(nullptr);
  const TrackerOptions plain;
  EXPECT_EQ(o.fmoc.min_area_px, plain.fmoc.min_area_px);
  EXPECT_DOUBLE_EQ(o.gbcv.min_dist_px, plain.gbcv.min_dist_px);
  EXPECT_DOUBLE_EQ(o.gbcv.confidence_threshold, 1.7);
}

TEST(TrackerOptionsSource, CalibratedBlocksGetTheDerivedThresholds) {
  const Camera cam = HighHome();
  std::optional<ViewBallThresholds> derived;
  const TrackerOptions o = TrackerOptionsSource{}.Resolve(&cam, &derived);
  ASSERT_TRUE(derived);
  const auto expected = DeriveViewBallThresholds(cam, {});
  ASSERT_TRUE(expected);
  EXPECT_EQ(o.fmoc.min_area_px, expected->fmoc_min_area_px);
  EXPECT_DOUBLE_EQ(o.gbcv.min_dist_px, expected->gbcv_min_dist_px);
  // From behind the plate at 960x540 the ball is ~3-5 px across: the area
  // must stay below the whole ball (pi/4 * 3^2 = 7 px), far below the plain 20.
  EXPECT_LT(o.fmoc.min_area_px, 7);
  EXPECT_LT(o.gbcv.min_dist_px, TrackerOptions{}.gbcv.min_dist_px);
}

TEST(TrackerOptionsSource, AnExplicitKeyWinsOverTheDerivedValue) {
  const Camera cam = HighHome();
  TrackerOptionsSource source;
  source.Overlay({{"fmoc", {{"min_area_px", 33}}}}, "scene.json (tracker_options)");
  std::optional<ViewBallThresholds> derived;
  const TrackerOptions o = source.Resolve(&cam, &derived);
  ASSERT_TRUE(derived);
  EXPECT_EQ(o.fmoc.min_area_px, 33);
  EXPECT_DOUBLE_EQ(o.fmoc.min_level, derived->fmoc_min_level);  // not given: derived
}

TEST(TrackerOptionsSource, DerivationCanBeSwitchedOff) {
  const Camera cam = HighHome();
  TrackerOptionsSource source;
  source.Overlay({{"view_defaults", {{"enabled", false}}}}, "o.json");
  std::optional<ViewBallThresholds> derived;
  EXPECT_EQ(source.Resolve(&cam, &derived).fmoc.min_area_px, TrackerOptions{}.fmoc.min_area_px);
  EXPECT_FALSE(derived);
  TrackerOptions fixed;
  fixed.fmoc.min_area_px = 17;
  EXPECT_EQ(TrackerOptionsSource::Fixed(fixed).Resolve(&cam).fmoc.min_area_px, 17);
}

TEST(TrackerOptionsSource, ABadOverlayNamesItsSource) {
  TrackerOptionsSource source;
  source.Overlay({{"fmoc", {{"min_area_pixels", 3}}}}, "trial.json");
  try {
    source.Resolve(nullptr);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.where().find("trial.json"), std::string::npos) << e.where();
    EXPECT_NE(e.where().find("min_area_pixels"), std::string::npos) << e.where();
  }
}

}  // namespace
}  // namespace lego
