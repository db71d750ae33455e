#include "tracker/core/camera.h"

#include <gtest/gtest.h>

#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

Camera TestCamera() {
  Camera cam = Camera::LookAt("test", {3.0, -20.0, 8.0}, {0.0, 10.0, 1.0}, 960, 540, 40.0);
  cam.distortion = {-0.12, 0.03, 0.001, -0.0015, 0.002};
  return cam;
}

TEST(Camera, LookAtPutsTargetAtPrincipalPoint) {
  const Camera cam = Camera::LookAt("c", {1, -10, 5}, {0, 18, 1}, 640, 360, 50);
  const auto px = cam.ProjectToPixel({0, 18, 1});
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x(), cam.cx, 1e-9);
  EXPECT_NEAR(px->y(), cam.cy, 1e-9);
  // World up is image up: a point above the target lands at a smaller row.
  EXPECT_LT(cam.ProjectToPixel({0, 18, 2})->y(), cam.cy);
  // Horizontal field of view: a point at half the hfov off-axis hits the image edge.
  const double half = 25.0 * kPi / 180.0;
  const Camera straight = Camera::LookAt("s", {0, 0, 0}, {0, 1, 0}, 640, 360, 50);
  const auto edge = straight.ProjectToPixel({std::tan(half), 1.0, 0.0});
  EXPECT_NEAR(edge->x(), straight.cx + 320.0, 1e-9);
}

TEST(Camera, CenterIsWhereItWasPlaced) {
  const Camera cam = TestCamera();
  EXPECT_NEAR((cam.CenterInWorld() - Eigen::Vector3d(3, -20, 8)).norm(), 0.0, 1e-12);
}

TEST(Camera, DistortionRoundTripIsExact) {
  const Camera cam = TestCamera();
  pcg32 rng(7, 1);
  for (int i = 0; i < 1000; ++i) {
    const double x = UniformRange(rng, -0.45, 0.45);
    const double y = UniformRange(rng, -0.45, 0.45) * 0.6;
    const Eigen::Vector2d u(x, y);
    EXPECT_LT((cam.Undistort(cam.Distort(u)) - u).norm(), 1e-10);
  }
}

TEST(Camera, PixelRayPassesThroughProjectedPoint) {
  const Camera cam = TestCamera();
  pcg32 rng(11, 1);
  int checked = 0;
  for (int i = 0; i < 500; ++i) {
    const double x = UniformRange(rng, -8, 8);
    const double y = UniformRange(rng, 0, 25);
    const double z = UniformRange(rng, 0, 4);
    const Eigen::Vector3d p(x, y, z);
    const auto px = cam.ProjectToPixel(p);
    if (!px || !cam.InImage(*px)) continue;
    const Ray3d ray = cam.RayThroughPixel(*px);
    // Distance from p to the ray line must vanish.
    const Eigen::Vector3d v = p - ray.origin;
    const double dist = (v - v.dot(ray.direction) * ray.direction).norm();
    EXPECT_LT(dist, 1e-8 * v.norm());
    EXPECT_GT(v.dot(ray.direction), 0.0);
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(Camera, DistortionMatchesHandWorkedExample) {
  Camera cam;
  cam.distortion = {0.1, 0.0, 0.0, 0.0, 0.0};
  // r^2 = 0.25 -> radial factor 1.025.
  const Eigen::Vector2d d = cam.Distort({0.3, 0.4});
  EXPECT_NEAR(d.x(), 0.3 * 1.025, 1e-15);
  EXPECT_NEAR(d.y(), 0.4 * 1.025, 1e-15);
  cam.distortion = {0.0, 0.0, 0.01, 0.0, 0.0};
  // Tangential p1: dx = 2 p1 x y, dy = p1 (r^2 + 2 y^2).
  const Eigen::Vector2d t = cam.Distort({0.3, 0.4});
  EXPECT_NEAR(t.x(), 0.3 + 2 * 0.01 * 0.12, 1e-15);
  EXPECT_NEAR(t.y(), 0.4 + 0.01 * (0.25 + 0.32), 1e-15);
}

TEST(Camera, BehindCameraIsNotProjected) {
  const Camera cam = Camera::LookAt("c", {0, 0, 0}, {0, 1, 0}, 100, 100, 60);
  EXPECT_FALSE(cam.ProjectToPixel({0, -1, 0}).has_value());
}

TEST(Camera, FrameTiming) {
  Camera cam;
  cam.fps = 120;
  cam.shutter_s = 0.002;
  cam.clock_offset_s = 0.01;
  EXPECT_DOUBLE_EQ(cam.FrameOpenTime(12), 0.11);
  EXPECT_DOUBLE_EQ(cam.FrameMidTime(12), 0.111);
  EXPECT_EQ(cam.FrameAtTime(0.11), 12);
  EXPECT_EQ(cam.FrameAtTime(0.1183), 12);
  EXPECT_EQ(cam.FrameAtTime(0.1184), 13);
}

}  // namespace
}  // namespace lego
