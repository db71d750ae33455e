#include "tracker/fit3d/triangulation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

// Three calibrated blocks around the pitching lane: high home, high first, third.
std::vector<Camera> Rig() {
  std::vector<Camera> cams;
  cams.push_back(Camera::LookAt("home", {0.5, -14.0, 9.0}, {0.0, 9.0, 1.2}, 1920, 1080, 30.0));
  cams.push_back(Camera::LookAt("first", {22.0, 6.0, 8.0}, {0.0, 9.0, 1.2}, 1920, 1080, 45.0));
  cams.push_back(Camera::LookAt("third", {-25.0, 12.0, 6.0}, {0.0, 9.0, 1.2}, 1280, 720, 50.0));
  cams[0].distortion = {-0.08, 0.02, 0.0005, -0.0007, 0.001};
  cams[1].distortion = {0.05, -0.01, -0.0004, 0.0003, 0.0};
  cams[2].distortion = {-0.15, 0.04, 0.001, 0.001, -0.002};
  return cams;
}

TEST(Triangulation, ExactProjectionsGiveThePointBack) {
  const std::vector<Camera> rig = Rig();
  pcg32 rng(42, 1);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double x = UniformRange(rng, -1.5, 1.5);
    const double y = UniformRange(rng, 0.5, 18.0);
    const double z = UniformRange(rng, 0.2, 2.5);
    const Eigen::Vector3d p(x, y, z);
    for (const auto& subset : std::vector<std::vector<int>>{{0, 1}, {1, 2}, {0, 2}, {0, 1, 2}}) {
      std::vector<Camera> cams;
      std::vector<Eigen::Vector2d> pixels;
      for (int c : subset) {
        const auto px = rig[c].ProjectToPixel(p);
        ASSERT_TRUE(px.has_value());
        cams.push_back(rig[c]);
        pixels.push_back(*px);
      }
      for (TriangulationMethod method :
           {TriangulationMethod::kMidpoint, TriangulationMethod::kDlt}) {
        TriangulationOptions options;
        options.method = method;
        const TriangulatedPoint tp = TriangulatePixels(cams, pixels, options);
        ASSERT_TRUE(tp.ok);
        EXPECT_LT((tp.point_m - p).norm(), 1e-6) << "trial " << trial;
        EXPECT_TRUE(tp.in_front);
        EXPECT_FALSE(tp.near_parallel);
        EXPECT_LT(tp.rms_ray_distance_m, 1e-7);
        EXPECT_LT(tp.rms_reprojection_px, 1e-5);
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 300 * 4 * 2);
}

TEST(Triangulation, SkewRaysGiveTheMidpointOfTheCommonPerpendicular) {
  // Ray 1 along x at z = 0, ray 2 along y at z = 2: closest points (0,0,0) and
  // (0,0,2), midpoint (0,0,1), each at distance 1, rays at 90 deg.
  const std::vector<Ray3d> rays = {{{-5, 0, 0}, {1, 0, 0}}, {{0, -3, 2}, {0, 2, 0}}};
  const TriangulatedPoint tp = TriangulateRays(rays);
  ASSERT_TRUE(tp.ok);
  EXPECT_LT((tp.point_m - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_NEAR(tp.angle_deg, 90.0, 1e-12);
  EXPECT_NEAR(tp.rms_ray_distance_m, 1.0, 1e-12);
  EXPECT_TRUE(tp.in_front);
}

TEST(Triangulation, AngleFlagsAndDegenerateRays) {
  // Two rays from (+-b, 0, 0) meeting at (0, 10, 0): angle = 2 atan(b / 10).
  const double b = 0.1;  // 2 atan(0.01) = 1.1458 deg < 1.5
  const std::vector<Ray3d> narrow = {{{b, 0, 0}, {-b, 10, 0}}, {{-b, 0, 0}, {b, 10, 0}}};
  const TriangulatedPoint tp = TriangulateRays(narrow);
  ASSERT_TRUE(tp.ok);
  EXPECT_NEAR(tp.angle_deg, 2 * std::atan(0.01) * 180 / kPi, 1e-10);
  EXPECT_TRUE(tp.near_parallel);
  EXPECT_LT((tp.point_m - Eigen::Vector3d(0, 10, 0)).norm(), 1e-9);
  // Opposite directions on one line are parallel as lines.
  EXPECT_NEAR(LineAngleDeg({0, 1, 0}, {0, -1, 0}), 0.0, 1e-12);
  EXPECT_NEAR(LineAngleDeg({1, 0, 0}, {-1, 1, 0}), 45.0, 1e-12);
  // Parallel rays: singular.
  const std::vector<Ray3d> parallel = {{{0, 0, 0}, {0, 1, 0}}, {{1, 0, 0}, {0, 1, 0}}};
  EXPECT_FALSE(TriangulateRays(parallel).ok);
  EXPECT_FALSE(TriangulateRays({{{0, 0, 0}, {0, 1, 0}}}).ok);
  // A point behind one of the origins.
  const std::vector<Ray3d> behind = {{{0, 0, 0}, {0, 1, 0}}, {{-1, 5, 0}, {-1, 0, 0}}};
  const TriangulatedPoint tb = TriangulateRays(behind);
  ASSERT_TRUE(tb.ok);
  EXPECT_FALSE(tb.in_front);
}

TEST(Triangulation, RejectsBadInput) {
  EXPECT_THROW(TriangulateRays({{{0, 0, 0}, {0, 0, 0}}, {{1, 0, 0}, {0, 1, 0}}}), InputError);
  TriangulationOptions bad;
  bad.min_angle_deg = -1;
  EXPECT_THROW(bad.Check(), InputError);
  const std::vector<Camera> rig = Rig();
  EXPECT_THROW(TriangulatePixels(rig, {Eigen::Vector2d(1, 2)}), InputError);
}

}  // namespace
}  // namespace lego
