#include "tracker/ball/plane_speed.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kDt = 1.0 / 60.0;

// A side camera at x = side_x level with the middle of the pitch, lens distortion on.
Camera SideCamera(double side_x) {
  Camera cam = Camera::LookAt("side", {side_x, 9.0, 2.0}, {0.0, 9.0, 1.2}, 1920, 1080, 45.0);
  cam.distortion = {-0.1, 0.02, 0.0004, -0.0003, 0.0};
  cam.fps = 60;
  return cam;
}

// Observations of a ball at positions start + dir * s(t_i), t_i = t_first + i dt.
template <typename Distance>
std::vector<TimedPixel> Observe(const Camera& cam, const Eigen::Vector3d& start,
                                const Eigen::Vector3d& dir, Distance s, int n, double t_first) {
  std::vector<TimedPixel> track;
  for (int i = 0; i < n; ++i) {
    const double t = t_first + i * kDt;
    const auto px = cam.ProjectToPixel(start + dir.normalized() * s(t - t_first));
    EXPECT_TRUE(px && cam.InImage(*px));
    track.push_back({t, *px});
  }
  return track;
}

// Release 16.8 m from the plate at 1.9 m, arriving at the plate front at 0.7 m.
const Eigen::Vector3d kStart(0.0, 16.8, 1.9);
const Eigen::Vector3d kDir = Eigen::Vector3d(0.0, 0.4318 - 16.8, 0.7 - 1.9);

TEST(PlaneSpeed, BallInThePlaneGivesItsSpeed) {
  const double v = 40.0;  // 89.5 mph
  const Camera cam = SideCamera(30.0);
  const auto track = Observe(
      cam, kStart, kDir, [&](double t) { return v * t; }, 24, 2.0);
  const PlaneSpeedResult r = EstimatePlaneSpeed(track, cam);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.points_m.size(), 24u);
  EXPECT_EQ(r.speeds_mps.size(), 23u);
  EXPECT_NEAR(r.release_speed_mps / v, 1.0, 1e-6);
  EXPECT_NEAR(r.slope_mps2, 0.0, 1e-4);
  EXPECT_EQ(r.release_time_s, 2.0);
  for (const Eigen::Vector3d& p : r.points_m) EXPECT_NEAR(p.x(), 0.0, 1e-9);
  EXPECT_LT((r.points_m.front() - kStart).norm(), 1e-7);
}

TEST(PlaneSpeed, BallOffThePlaneIsScaledBySimilarTriangles) {
  // Ball in the plane x = b, camera centre at x = c. The ray from the centre C
  // through a ball point P meets x = 0 at C + c / (c - b) (P - C): a homothety of
  // ratio c / (c - b) about C, so every displacement, hence every speed, is
  // scaled by it. First-base camera (c > b > 0): over-estimate; third base: under.
  const double v = 40.0, b = 0.5;
  const Eigen::Vector3d start = kStart + Eigen::Vector3d(b, 0, 0);
  for (double c : {30.0, -30.0}) {
    const Camera cam = SideCamera(c);
    const auto track = Observe(
        cam, start, kDir, [&](double t) { return v * t; }, 24, 0.0);
    const PlaneSpeedResult r = EstimatePlaneSpeed(track, cam);
    ASSERT_TRUE(r.ok) << r.reason;
    const double expected = v * c / (c - b);
    EXPECT_NEAR(r.release_speed_mps / expected, 1.0, 1e-6) << "camera x " << c;
    if (c > 0) {
      EXPECT_GT(r.release_speed_mps, v + 0.5);
    } else {
      EXPECT_LT(r.release_speed_mps, v - 0.5);
    }
    // The offset option moves the plane onto the ball and removes the bias.
    PlaneSpeedOptions shifted;
    shifted.plane_offset_m = b;
    const PlaneSpeedResult s = EstimatePlaneSpeed(track, cam, std::nullopt, shifted);
    ASSERT_TRUE(s.ok);
    EXPECT_NEAR(s.release_speed_mps / v, 1.0, 1e-6);
  }
}

TEST(PlaneSpeed, ReleaseTimeAndSpeedTiming) {
  // Constant deceleration d along a line: speed v0 - d t. The mean speed over
  // [t_i, t_i + dt] is v0 - d (t_i + dt / 2), exactly linear in t_i, so the fit
  // is exact: timed at t_i (paper) the line at t = 0 is v0 - d dt / 2; timed at
  // the midpoint it is v0. Evaluated at t = 0.1 it is v0 - 0.1 d (midpoint).
  const double v0 = 42.0, d = 8.0;
  const Camera cam = SideCamera(30.0);
  const auto track = Observe(
      cam, kStart, kDir, [&](double t) { return v0 * t - 0.5 * d * t * t; }, 24, 0.0);
  const PlaneSpeedResult paper = EstimatePlaneSpeed(track, cam);
  ASSERT_TRUE(paper.ok);
  EXPECT_NEAR(paper.release_speed_mps, v0 - d * kDt / 2, 1e-6 * v0);
  EXPECT_NEAR(paper.slope_mps2, -d, 1e-4);
  PlaneSpeedOptions mid;
  mid.time_speeds_at_midpoint = true;
  EXPECT_NEAR(EstimatePlaneSpeed(track, cam, std::nullopt, mid).release_speed_mps, v0, 1e-6 * v0);
  EXPECT_NEAR(EstimatePlaneSpeed(track, cam, 0.1, mid).release_speed_mps, v0 - 0.1 * d, 1e-6 * v0);
  // Input order does not matter.
  std::vector<TimedPixel> reversed(track.rbegin(), track.rend());
  EXPECT_NEAR(EstimatePlaneSpeed(reversed, cam).release_speed_mps, paper.release_speed_mps, 1e-12);
}

TEST(PlaneSpeed, OutOfRangeSpeedsAreDropped) {
  const double v = 40.0;
  const Camera cam = SideCamera(30.0);
  auto track = Observe(
      cam, kStart, kDir, [&](double t) { return v * t; }, 20, 0.0);
  // Frame 7 sees the pitcher's hand 1.5 m above the ball: both speeds through it
  // exceed 105 mph (>= 1.5 m / (1/60 s) = 90 m/s) and are dropped.
  const Eigen::Vector3d hand =
      kStart + kDir.normalized() * v * 7 * kDt + Eigen::Vector3d(0, 0, 1.5);
  track[7].pixel = *cam.ProjectToPixel(hand);
  const PlaneSpeedResult r = EstimatePlaneSpeed(track, cam);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.speeds_mps.size(), 19u - 2u);
  EXPECT_NEAR(r.release_speed_mps / v, 1.0, 1e-6);
  for (double s : r.speeds_mps) {
    EXPECT_GE(s, MphToMps(60));
    EXPECT_LE(s, MphToMps(105));
  }
  // A 20 m/s (45 mph) ball is below the range: nothing kept.
  const auto slow = Observe(
      cam, kStart, kDir, [&](double t) { return 20.0 * t; }, 20, 0.0);
  const PlaneSpeedResult none = EstimatePlaneSpeed(slow, cam);
  EXPECT_FALSE(none.ok);
  EXPECT_FALSE(none.reason.empty());
  EXPECT_TRUE(std::isnan(none.release_speed_mps));
}

// The line is evaluated at the release time; when that lies far before the
// kept speeds, a steep line leaves the physical range there and the estimate
// is refused. Constant deceleration d from v0 at the first observation: the
// kept speeds (all in range) give, timed at their midpoints, exactly
// v0 - d t, so at t = -0.5 s the line gives v0 + 0.5 d.
TEST(PlaneSpeed, FittedSpeedOutsideTheRangeIsRefused) {
  const double v0 = 44.0, d = 30.0;  // 98.4 mph falling to 76 mph over 20 frames
  const Camera cam = SideCamera(30.0);
  const auto track = Observe(
      cam, kStart, kDir, [&](double t) { return v0 * t - 0.5 * d * t * t; }, 20, 1.0);
  PlaneSpeedOptions mid;
  mid.time_speeds_at_midpoint = true;
  const PlaneSpeedResult near_release = EstimatePlaneSpeed(track, cam, 1.0, mid);
  ASSERT_TRUE(near_release.ok) << near_release.reason;
  EXPECT_NEAR(near_release.release_speed_mps, v0, 1e-6 * v0);
  ASSERT_GT(MpsToMph(v0 + 0.5 * d), 105);  // 132 mph
  const PlaneSpeedResult far = EstimatePlaneSpeed(track, cam, 0.5, mid);
  EXPECT_FALSE(far.ok);
  EXPECT_TRUE(std::isnan(far.release_speed_mps));
  EXPECT_NE(far.reason.find("outside"), std::string::npos) << far.reason;
  EXPECT_EQ(far.speeds_mps.size(), 19u);  // every per-frame speed was kept
  EXPECT_NEAR(far.slope_mps2, -d, 1e-4);
}

TEST(PlaneSpeed, RotatedPlane) {
  // A ball in the vertical plane through the origin turned by 4 deg: exact with
  // plane_rotation_deg = 4. The plane direction toward the mound is (-sin r, cos r, 0).
  const double r = 4.0 * kPi / 180.0, v = 38.0;
  const Eigen::Vector3d along(-std::sin(r), std::cos(r), 0.0);
  const Eigen::Vector3d start = 16.8 * along + Eigen::Vector3d(0, 0, 1.9);
  const Eigen::Vector3d end = 0.4318 * along + Eigen::Vector3d(0, 0, 0.7);
  const Camera cam = SideCamera(30.0);
  const auto track = Observe(
      cam, start, end - start, [&](double t) { return v * t; }, 24, 0.0);
  PlaneSpeedOptions options;
  options.plane_rotation_deg = 4.0;
  const PlaneSpeedResult res = EstimatePlaneSpeed(track, cam, std::nullopt, options);
  ASSERT_TRUE(res.ok);
  EXPECT_NEAR(res.release_speed_mps / v, 1.0, 1e-6);
  EXPECT_NEAR(PlaneSpeedNormal(options).dot(along), 0.0, 1e-15);
  EXPECT_GT(std::abs(EstimatePlaneSpeed(track, cam).release_speed_mps - v), 0.05);
}

TEST(PlaneSpeed, OptionsCheck) {
  EXPECT_NO_THROW(PlaneSpeedOptions{}.Check());
  PlaneSpeedOptions o;
  o.min_speed_mph = 110;
  EXPECT_THROW(o.Check(), InputError);
  o = {};
  o.min_speed_mph = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = {};
  o.plane_rotation_deg = 90;
  EXPECT_THROW(o.Check(), InputError);
  try {
    o.Check();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plane_rotation_deg"), std::string::npos);
  }
  EXPECT_THROW(EstimatePlaneSpeed({{NAN, {1, 2}}}, SideCamera(30)), InputError);
}

}  // namespace
}  // namespace lego
