#include "sim/render/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/render/embree_device.h"
#include "sim/scene/mound_geometry.h"
#include "sim/scene/stadium_geometry.h"
#include "tests/support/render_test_support.h"
#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

// Independent sRGB encoder for oracles.
int Srgb8(double linear) {
  const double v = std::clamp(linear, 0.0, 1.0);
  const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
  return static_cast<int>(std::lround(s * 255));
}

using test::AbsDiff;

Camera TestCamera(const std::string& name, const Eigen::Vector3d& pos, const Eigen::Vector3d& at,
                  double hfov_deg, int w = 320, int h = 180) {
  Camera c = Camera::LookAt(name, pos, at, w, h, hfov_deg);
  c.fps = 30;
  c.shutter_s = 0.004;
  return c;
}

MovingSphere Still(const Eigen::Vector3d& p, double r, float albedo) {
  MovingSphere m;
  m.position_m = [p](double) { return p; };
  m.radius_m = r;
  m.albedo = Eigen::Vector3f::Constant(albedo);
  return m;
}

MovingSphere Linear(const Eigen::Vector3d& p0, double t0, const Eigen::Vector3d& v, double r,
                    float albedo) {
  MovingSphere m;
  m.position_m = [=](double t) { return Eigen::Vector3d(p0 + v * (t - t0)); };
  m.radius_m = r;
  m.albedo = Eigen::Vector3f::Constant(albedo);
  return m;
}

using test::NoMoverShadows;
using test::TopTriangleAt;

double KindArea(const StadiumMesh& mesh, SurfaceKind kind) {
  double area = 0;
  for (int i = 0; i < mesh.NumTriangles(); ++i) {
    if (mesh.kind[i] != kind) continue;
    const Eigen::Vector3f a = mesh.vertices[mesh.triangles[i][0]];
    const Eigen::Vector3f b = mesh.vertices[mesh.triangles[i][1]];
    const Eigen::Vector3f c = mesh.vertices[mesh.triangles[i][2]];
    area += 0.5 * (b - a).cross(c - a).cast<double>().norm();
  }
  return area;
}

// Height of triangle `tri`'s plane at (x, y).
double HeightInTriangle(const StadiumMesh& mesh, int tri, double x, double y) {
  const Eigen::Vector3d a = mesh.vertices[mesh.triangles[tri][0]].cast<double>();
  const Eigen::Vector3d n = mesh.normal[tri].cast<double>();
  return a.z() - (n.x() * (x - a.x()) + n.y() * (y - a.y())) / n.z();
}

TEST(StadiumGeometry, ValidTrianglesAndAFieldOfFewThousand) {
  const StadiumMesh mesh = BuildStadiumMesh(StadiumOptions());
  const int spectator_tris =
      static_cast<int>(std::count(mesh.kind.begin(), mesh.kind.end(), SurfaceKind::kSpectator));
  EXPECT_GT(mesh.NumTriangles() - spectator_tris, 1000);
  EXPECT_LT(mesh.NumTriangles() - spectator_tris, 20000);
  EXPECT_GT(spectator_tris, 100000);  // ten thousand seated spectators or more
  ASSERT_EQ(mesh.albedo.size(), mesh.triangles.size());
  ASSERT_EQ(mesh.normal.size(), mesh.triangles.size());
  ASSERT_EQ(mesh.kind.size(), mesh.triangles.size());
  for (int i = 0; i < mesh.NumTriangles(); ++i) {
    EXPECT_NEAR(mesh.normal[i].norm(), 1.0f, 1e-5f);
    EXPECT_GE(mesh.albedo[i].minCoeff(), 0.0f);
    EXPECT_LE(mesh.albedo[i].maxCoeff(), 1.0f);
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(mesh.triangles[i][k], 0);
      ASSERT_LT(mesh.triangles[i][k], static_cast<int>(mesh.vertices.size()));
    }
  }
  StadiumOptions no_stands;
  no_stands.stands = false;
  EXPECT_LT(BuildStadiumMesh(no_stands).NumTriangles(), mesh.NumTriangles());
}

TEST(StadiumGeometry, HomePlateRubberAndMoundFollowTheRules) {
  const StadiumMesh mesh = BuildStadiumMesh(StadiumOptions());
  // Plate: 17 × 8.5 in rectangle plus a triangle of the same base, height 8.5 in.
  const double in = 0.0254;
  EXPECT_NEAR(KindArea(mesh, SurfaceKind::kHomePlate), (17 * 8.5 + 0.5 * 17 * 8.5) * in * in, 1e-6);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  Eigen::Vector3f rubber_lo = lo, rubber_hi = hi;
  for (int i = 0; i < mesh.NumTriangles(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& v = mesh.vertices[mesh.triangles[i][k]];
      if (mesh.kind[i] == SurfaceKind::kHomePlate) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      } else if (mesh.kind[i] == SurfaceKind::kRubber) {
        rubber_lo = rubber_lo.cwiseMin(v);
        rubber_hi = rubber_hi.cwiseMax(v);
      }
    }
  }
  EXPECT_NEAR(lo.y(), 0.0, 1e-6);
  EXPECT_NEAR(hi.y(), 0.4318, 1e-6);
  EXPECT_NEAR(hi.x() - lo.x(), 17 * in, 1e-6);
  EXPECT_NEAR(rubber_lo.y(), 18.44, 1e-5);
  EXPECT_NEAR(rubber_hi.y() - rubber_lo.y(), 6 * in, 1e-5);
  EXPECT_NEAR(rubber_hi.x() - rubber_lo.x(), 24 * in, 1e-5);
  EXPECT_NEAR(rubber_hi.z(), 0.254, 1e-6);
  // Mound along the plate-rubber line, where the pitcher's feet land: the
  // rules' profile (10 in high to 6 in in front of the rubber, then 1 in/ft
  // down) to within the few-millimetre layer offset of flat markings.
  for (double x = -0.5; x <= 0.5; x += 0.25) {
    for (double y = 15.3; y <= 18.7; y += 0.1) {
      const double rules = std::clamp(0.254 - std::max(0.0, (18.44 - 0.1524 - y) / 12), 0.0, 0.254);
      const int tri = TopTriangleAt(mesh, x, y);
      ASSERT_GE(tri, 0) << x << " " << y;
      const bool on_rubber = std::abs(x) < 12 * in && y > 18.44 && y < 18.44 + 6 * in;
      ASSERT_EQ(mesh.kind[tri], on_rubber ? SurfaceKind::kRubber : SurfaceKind::kMound)
          << x << " " << y;
      EXPECT_NEAR(HeightInTriangle(mesh, tri, x, y), rules, 0.0081) << x << " " << y;
    }
  }
  // Grass, dirt and plate are where the rules put them.
  EXPECT_EQ(mesh.kind[TopTriangleAt(mesh, 0.0, 0.2)], SurfaceKind::kHomePlate);
  EXPECT_EQ(mesh.kind[TopTriangleAt(mesh, 0.0, 17.5)], SurfaceKind::kMound);
  EXPECT_EQ(mesh.kind[TopTriangleAt(mesh, 0.0, 45.0)], SurfaceKind::kDirt);   // behind 2B
  EXPECT_EQ(mesh.kind[TopTriangleAt(mesh, 0.0, 50.0)], SurfaceKind::kGrass);  // beyond the arc
  EXPECT_EQ(mesh.kind[TopTriangleAt(mesh, 5.0, 10.0)], SurfaceKind::kInfieldGrass);
  EXPECT_EQ(mesh.kind[TopTriangleAt(mesh, 30.0, 30.0)], SurfaceKind::kChalk);  // foul line
}

TEST(StadiumGeometry, OptionsCheckNamesTheField) {
  StadiumOptions o;
  EXPECT_NO_THROW(o.Check());
  o.wall_distance_m = -5;
  try {
    o.Check();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wall_distance_m"), std::string::npos);
  }
  o = StadiumOptions();
  o.stands_height_m = 2;
  EXPECT_THROW(o.Check(), InputError);
  o = StadiumOptions();
  o.sky_irradiance = -1;
  EXPECT_THROW(BuildStadiumMesh(o), InputError);
}

TEST(RenderOptions, CheckNamesTheField) {
  RenderOptions o;
  EXPECT_NO_THROW(o.Check());
  o.time_samples = 0;
  try {
    o.Check();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("time_samples"), std::string::npos);
  }
  o = RenderOptions();
  o.num_threads = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = RenderOptions();
  o.spatial_samples_per_axis = 9;
  EXPECT_THROW(StadiumRenderer(StadiumOptions(), o, 1), InputError);
  for (double bad : {-0.1, std::nan("")}) {
    o = RenderOptions();
    o.motion_px_per_time_sample = bad;
    try {
      o.Check();
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("motion_px_per_time_sample"), std::string::npos);
    }
  }
}

TEST(RenderEmbree, ErrorsBecomeExceptions) {
  EmbreeDevice device;
  EmbreeScene scene(device);
  EXPECT_THROW(EmbreeGeometry(device, static_cast<RTCGeometryType>(999)), EmbreeError);
  EmbreeGeometry geom(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryTimeStepCount(geom.get(), 1000);  // Embree allows at most 129
  try {
    geom.ThrowIfError("time steps");
    FAIL() << "expected EmbreeError";
  } catch (const EmbreeError& e) {
    EXPECT_NE(std::string(e.what()).find("RTC_ERROR_INVALID_ARGUMENT"), std::string::npos);
  }
  EXPECT_NO_THROW(geom.ThrowIfError("after the error was reported"));
  EmbreeDevice moved = std::move(device);
  EXPECT_NE(moved.get(), nullptr);
  EXPECT_EQ(device.get(), nullptr);  // NOLINT(bugprone-use-after-move)
}

// (1) A still ball: the centroid of |frame - background| is the projection of
// its centre, through a lens with distortion.
TEST(RenderFrame, StillBallCentroidIsProjectedCentre) {
  StadiumRenderer renderer(NoMoverShadows(), RenderOptions(), 11);  // the mover's own pixels only
  Camera cam = TestCamera("down", {0, 15, 10}, {0, 15, 0}, 50);
  cam.distortion = {-0.25, 0.05, 0.001, -0.001, 0};
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(2.8, 13.2, 1.0), Eigen::Vector3d(-1.3, 16.2, 0.6)}) {
    // Albedo far above 1 saturates the ball to white, so |diff| is pure coverage.
    const std::vector<MovingSphere> movers = {Still(p, 0.15, 50.0f)};
    const cv::Mat diff =
        AbsDiff(renderer.RenderFrame(cam, 5, movers), renderer.RenderBackground(cam));
    double sw = 0, sx = 0, sy = 0;
    for (int y = 0; y < diff.rows; ++y) {
      for (int x = 0; x < diff.cols; ++x) {
        const double w = diff.at<float>(y, x);
        sw += w;
        sx += w * x;
        sy += w * y;
      }
    }
    ASSERT_GT(sw, 0);
    const Eigen::Vector2d expected = *cam.ProjectToPixel(p);
    ASSERT_TRUE(cam.InImage(expected));
    // The lens really moves the first point (so the test sees the distortion).
    const Eigen::Vector3d p_cam = cam.cam_from_world * p;
    const double lens_shift = (expected - Eigen::Vector2d(cam.fx * p_cam.x() / p_cam.z() + cam.cx,
                                                          cam.fy * p_cam.y() / p_cam.z() + cam.cy))
                                  .norm();
    if (p.x() > 2) {
      EXPECT_GT(lens_shift, 3.0);
    }
    EXPECT_NEAR(sx / sw, expected.x(), 0.5) << p.transpose();
    EXPECT_NEAR(sy / sw, expected.y(), 0.5) << p.transpose();
  }
}

// (2) A ball at constant velocity parallel to the image plane: the streak is
// |v|·shutter long in pixels (plus the ball's diameter).
TEST(RenderFrame, StreakLengthIsSpeedTimesShutter) {
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 12);
  Camera cam = TestCamera("side", {8, 10, 1.5}, {0, 10, 1.5}, 25);  // image right = world +y
  cam.shutter_s = 0.01;
  const int frame = 3;
  const double t_mid = cam.FrameMidTime(frame);
  const Eigen::Vector3d p_mid(0, 10, 1.5), v(0, 40, 0);
  const double r = 0.0366;
  const std::vector<MovingSphere> movers = {Linear(p_mid, t_mid, v, r, 50.0f)};
  const cv::Mat diff =
      AbsDiff(renderer.RenderFrame(cam, frame, movers), renderer.RenderBackground(cam));
  int x_min = diff.cols, x_max = -1, y_min = diff.rows, y_max = -1;
  for (int y = 0; y < diff.rows; ++y) {
    for (int x = 0; x < diff.cols; ++x) {
      if (diff.at<float>(y, x) > 3) {
        x_min = std::min(x_min, x);
        x_max = std::max(x_max, x);
        y_min = std::min(y_min, y);
        y_max = std::max(y_max, y);
      }
    }
  }
  ASSERT_GE(x_max, 0);
  const double open = cam.FrameOpenTime(frame), close = open + cam.shutter_s;
  const Eigen::Vector2d a = *cam.ProjectToPixel(p_mid + v * (open - t_mid));
  const Eigen::Vector2d b = *cam.ProjectToPixel(p_mid + v * (close - t_mid));
  const double expected = (b - a).norm();
  const double diameter_px = 2 * r * cam.fx / 8.0;
  const double measured = (x_max - x_min + 1) - diameter_px;
  EXPECT_GT(expected, 25);
  EXPECT_NEAR(measured, expected, 0.1 * expected)
      << "extent " << x_min << ".." << x_max << " diameter " << diameter_px;
  // Across the motion the streak is only as tall as the ball.
  EXPECT_LE(y_max - y_min + 1, diameter_px + 3);
  // Another seed jitters the ray times differently: Monte Carlo noise of 32
  // time strata per pixel on the streak, nothing else.
  StadiumRenderer other(StadiumOptions(), RenderOptions(), 13);
  const cv::Mat diff_seed =
      AbsDiff(other.RenderFrame(cam, frame, movers), renderer.RenderFrame(cam, frame, movers));
  EXPECT_GT(cv::sum(diff_seed)[0], 0);
  EXPECT_LT(cv::sum(diff_seed)[0] / cv::sum(diff)[0], 0.25);
}

// (3) The fast path (cached background + swept box) equals brute force, also
// with rolling shutter, distortion and a ball close enough for the full-frame
// fallback.
TEST(RenderFrame, FastPathEqualsReference) {
  StadiumRenderer renderer(NoMoverShadows(), test::ExactTimeSampling(),
                           13);  // the mover's own pixels only
  Camera cam = TestCamera("behind_home", {0.5, -12, 3}, {0, 18, 1.2}, 30);
  cam.distortion = {-0.05, 0.01, 0, 0, 0};
  cam.rolling_shutter_s = 0.02;
  cam.shutter_s = 1.0 / 250;
  const int frame = 7;
  const double t = cam.FrameMidTime(frame);
  const std::vector<std::vector<MovingSphere>> cases = {
      {Linear({0.1, 9.0, 1.3}, t, {0.5, -40, -2}, 0.0366, 0.85f)},
      {Linear({-0.4, 12.0, 1.6}, t, {0, -38, -1}, 0.0366, 0.85f),
       Still({1.0, 3.0, 0.5}, 0.0366, 0.6f)},
      {Still({0.48, -11.75, 2.99}, 0.0366, 0.85f)},  // 25 cm in front of the lens
      {Still({0.5, -11.94, 3.0}, 0.0366, 0.85f)},    // 6 cm: full-frame fallback
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const cv::Rect box = renderer.MoverBox(cam, frame, cases[i]);
    if (i == 3) {
      EXPECT_EQ(box, cv::Rect(0, 0, cam.width, cam.height));
    } else if (i < 2) {
      EXPECT_LT(box.area(), cam.width * cam.height / 10);
    }
    const cv::Mat fast = renderer.RenderFrame(cam, frame, cases[i]);
    const cv::Mat ref = renderer.RenderFrameReference(cam, frame, cases[i]);
    const cv::Mat bg = renderer.RenderBackground(cam);
    // Byte for byte: both paths resolve the same hits the same way.
    EXPECT_EQ(cv::norm(fast, ref, cv::NORM_INF), 0) << "case " << i;
    EXPECT_GT(cv::norm(fast, bg, cv::NORM_L1), 100) << "case " << i << ": ball not visible";
    // No seam: the box's border ring inside the image is exactly the
    // background (the box is padded beyond the ball).
    if (i < 3) {
      const int x_last = box.x + box.width - 1, y_last = box.y + box.height - 1;
      for (int y = box.y; y <= y_last; ++y) {
        for (int x = box.x; x <= x_last; ++x) {
          const bool ring = (x == box.x && x > 0) || (x == x_last && x + 1 < cam.width) ||
                            (y == box.y && y > 0) || (y == y_last && y + 1 < cam.height);
          if (ring) {
            EXPECT_EQ(fast.at<cv::Vec3b>(y, x), bg.at<cv::Vec3b>(y, x)) << x << "," << y;
          }
        }
      }
    }
  }
}

// (4) The bytes do not depend on the thread count.
TEST(RenderFrame, SameBytesForAnyThreadCount) {
  Camera cam = TestCamera("cf", {2, 95, 8}, {0, 10, 1}, 20);
  cam.rolling_shutter_s = 0.015;
  const double t = cam.FrameMidTime(2);
  const std::vector<MovingSphere> movers = {
      Linear({-0.3, 14, 1.7}, t, {0.8, -39, -3}, 0.0366, 0.85f)};
  cv::Mat frames[2], refs[2];
  for (int k = 0; k < 2; ++k) {
    RenderOptions ro;
    ro.num_threads = k + 1;
    StadiumRenderer renderer(StadiumOptions(), ro, 99);
    frames[k] = renderer.RenderFrame(cam, 2, movers);
    refs[k] = renderer.RenderFrameReference(cam, 2, movers);
  }
  EXPECT_EQ(cv::norm(frames[0], frames[1], cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(refs[0], refs[1], cv::NORM_INF), 0);
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 99);
  EXPECT_GT(cv::norm(frames[0], renderer.RenderBackground(cam), cv::NORM_L1), 50);
}

// (5) Through a distorting lens, a ground point projected by the camera model
// shows the shaded albedo of the mesh triangle under it, and a point of the
// foul line shows chalk.
TEST(RenderFrame, GroundThroughDistortionHasShadedAlbedo) {
  // Flat albedos and no shadows: the oracle is the triangle's albedo in the sun.
  StadiumOptions so;
  so.texture_contrast = 0;
  so.sun_shadows = false;
  StadiumRenderer renderer(so, RenderOptions(), 14);
  Camera cam = TestCamera("lens", {-6, -8, 5}, {4, 25, 0}, 70);
  cam.distortion = {-0.22, 0.05, 0, 0, 0};
  const cv::Mat img = renderer.RenderBackground(cam);
  const double sun = so.sun_irradiance * std::sin(so.sun_elevation_deg * kPi / 180);
  int checked = 0;
  double max_lens_shift = 0;
  // Ground points whose pixel lies near the image border, where the lens moves
  // them by many pixels.
  for (double gx = -40; gx <= 40; gx += 2.5) {
    for (double gy = 2; gy <= 80; gy += 2.5) {
      const auto px = cam.ProjectToPixel({gx, gy, 0});
      if (!px || !cam.InImage(*px)) continue;
      const Eigen::Vector2d centred(px->x() - cam.cx, px->y() - cam.cy);
      if (centred.norm() < 0.8 * cam.cx) continue;
      // Same surface within 0.5 m around the point (much more than a pixel).
      const int tri = TopTriangleAt(renderer.mesh(), gx, gy);
      bool uniform = tri >= 0;
      for (double dx : {-0.5, 0.5}) {
        for (double dy : {-0.5, 0.5}) {
          const int other = TopTriangleAt(renderer.mesh(), gx + dx, gy + dy);
          uniform =
              uniform && other >= 0 && renderer.mesh().albedo[other] == renderer.mesh().albedo[tri];
        }
      }
      if (!uniform) continue;
      // Nothing standing (wall, stands) in front of it.
      const Eigen::Vector3d to_cam = cam.CenterInWorld() - Eigen::Vector3d(gx, gy, 0);
      if (to_cam.norm() > 60) continue;
      const Eigen::Vector3d p_cam = cam.cam_from_world * Eigen::Vector3d(gx, gy, 0);
      max_lens_shift =
          std::max(max_lens_shift, (*px - Eigen::Vector2d(cam.fx * p_cam.x() / p_cam.z() + cam.cx,
                                                          cam.fy * p_cam.y() / p_cam.z() + cam.cy))
                                       .norm());
      const Eigen::Vector3f& albedo = renderer.mesh().albedo[tri];
      const cv::Vec3b got = img.at<cv::Vec3b>(static_cast<int>(std::lround(px->y())),
                                              static_cast<int>(std::lround(px->x())));
      for (int c = 0; c < 3; ++c) {
        const int expected = Srgb8(albedo[2 - c] / kPi * (sun + so.sky_irradiance));
        EXPECT_NEAR(got[c], expected, 1) << gx << "," << gy << " channel " << c;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 5);
  EXPECT_GT(max_lens_shift, 8.0);  // the lens moved some checked points by many pixels
  // The first-base foul line: a point on it near the image edge is chalk-bright.
  int line_points = 0;
  for (double s = 6; s < 40; s += 1.0) {
    const Eigen::Vector3d p(s / std::sqrt(2.0), s / std::sqrt(2.0), 0.01);
    const auto px = cam.ProjectToPixel(p);
    if (!px || !cam.InImage(*px) || std::abs(px->x() - cam.cx) < 0.6 * cam.cx) continue;
    const cv::Vec3b got = img.at<cv::Vec3b>(static_cast<int>(std::lround(px->y())),
                                            static_cast<int>(std::lround(px->x())));
    EXPECT_GT(got[0] + got[1] + got[2], 3 * 150) << "s = " << s;
    ++line_points;
  }
  EXPECT_GT(line_points, 2);
}

// ---------------------------------------------------------------------------
// Moving bodies (capsule sets), visibility and instance ids.

double SrgbToLinear(uint8_t v) {
  const double s = v / 255.0;
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

// Fraction of each pixel covered by a black (albedo 0) mover: a pixel is
// (1 - c) · background in linear light, so c = 1 - L / L_background.
cv::Mat BlackCoverage(const cv::Mat& frame, const cv::Mat& bg) {
  cv::Mat cov(frame.rows, frame.cols, CV_64F, cv::Scalar(0));
  for (int y = 0; y < frame.rows; ++y) {
    for (int x = 0; x < frame.cols; ++x) {
      const cv::Vec3b f = frame.at<cv::Vec3b>(y, x), b = bg.at<cv::Vec3b>(y, x);
      if (f == b) continue;
      double lf = 0, lb = 0;
      for (int c = 0; c < 3; ++c) {
        lf += SrgbToLinear(f[c]);
        lb += SrgbToLinear(b[c]);
      }
      cov.at<double>(y, x) = lb > 0 ? std::clamp(1.0 - lf / lb, 0.0, 1.0) : 0.0;
    }
  }
  return cov;
}

MovingBody StillBody(const std::vector<CapsuleSegment>& segs, const Eigen::Vector3f& albedo,
                     int id) {
  MovingBody b;
  b.segments_at = [segs](double) { return segs; };
  b.albedo = {albedo};
  b.instance_id = id;
  return b;
}

// Every segment translates with velocity v, at `segs` at time t0.
MovingBody TranslatingBody(const std::vector<CapsuleSegment>& segs, double t0,
                           const Eigen::Vector3d& v, const Eigen::Vector3f& albedo, int id) {
  MovingBody b;
  b.segments_at = [=](double t) {
    std::vector<CapsuleSegment> out = segs;
    for (CapsuleSegment& s : out) {
      s.a += v * (t - t0);
      s.b += v * (t - t0);
    }
    return out;
  };
  b.albedo = {albedo};
  b.instance_id = id;
  return b;
}

// A stick figure standing at `feet` (facing -y) whose right arm swings about
// the shoulder at `arm_rad_s` and which walks with velocity `walk`; 14
// capsules, the head a sphere (a == b).
MovingBody StickFigure(const Eigen::Vector3d& feet, double t0, double arm_rad_s,
                       const Eigen::Vector3d& walk, int id) {
  MovingBody b;
  b.instance_id = id;
  b.segments_at = [=](double t) {
    const Eigen::Vector3d base = feet + walk * (t - t0);
    auto P = [&](double x, double z) { return Eigen::Vector3d(base + Eigen::Vector3d(x, 0, z)); };
    std::vector<CapsuleSegment> s;
    auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& c, double ra, double rb) {
      s.push_back({a, c, ra, rb});
    };
    add(P(-0.13, 0.08), P(-0.12, 0.50), 0.05, 0.06);
    add(P(0.13, 0.08), P(0.12, 0.50), 0.05, 0.06);
    add(P(-0.12, 0.50), P(-0.11, 0.95), 0.06, 0.08);
    add(P(0.12, 0.50), P(0.11, 0.95), 0.06, 0.08);
    add(P(0, 1.0), P(0, 1.42), 0.16, 0.18);
    add(P(-0.21, 1.45), P(0.21, 1.45), 0.07, 0.07);
    add(P(-0.21, 1.45), P(-0.30, 1.18), 0.05, 0.045);
    add(P(-0.30, 1.18), P(-0.32, 0.93), 0.045, 0.04);
    const double ang = arm_rad_s * (t - t0);
    const Eigen::Vector3d dir =
        Eigen::Vector3d(0.3 * std::sin(ang), -0.6 * std::sin(ang), -std::cos(ang)).normalized();
    const Eigen::Vector3d sh = P(0.21, 1.45), el = sh + 0.28 * dir, wr = el + 0.26 * dir;
    add(sh, el, 0.05, 0.045);
    add(el, wr, 0.045, 0.04);
    add(P(0, 1.5), P(0, 1.62), 0.055, 0.055);
    add(P(0, 1.76), P(0, 1.76), 0.11, 0.11);  // head
    add(P(-0.13, 0.04), P(-0.13, 0.04) + Eigen::Vector3d(0, -0.2, 0), 0.045, 0.045);
    add(P(0.13, 0.04), P(0.13, 0.04) + Eigen::Vector3d(0, -0.2, 0), 0.045, 0.045);
    return s;
  };
  const Eigen::Vector3f shirt(0.85f, 0.85f, 0.82f), pants(0.55f, 0.55f, 0.58f),
      skin(0.62f, 0.45f, 0.34f), shoe(0.05f, 0.05f, 0.06f), sleeve(0.1f, 0.15f, 0.45f);
  b.albedo = {pants, pants,  pants, pants, shirt, shirt, sleeve,
              skin,  sleeve, skin,  skin,  skin,  shoe,  shoe};
  return b;
}

// A vertical black capsule 10 m in front of a level camera.
struct FrontalSetup {
  Camera cam = TestCamera("front", {0, 8, 1.5}, {0, 18, 1.5}, 30);
  double x0 = 0.37, depth = 10.0, r = 0.12;
  CapsuleSegment Segment() const { return {{x0, 18, 1.0}, {x0, 18, 2.0}, r, r}; }
  // Exact width in pixels of the silhouette of the infinite cylinder: the
  // tangent rays from the camera, through the pinhole.
  double ExactWidthPx() const {
    const double phi = std::atan2(x0, depth), alpha = std::asin(r / std::hypot(x0, depth));
    return cam.fx * (std::tan(phi + alpha) - std::tan(phi - alpha));
  }
};

// (6) A still capsule seen frontally: 2·r·f/z wide and centred on the
// projection of its midpoint.
TEST(RenderBody, StillCapsuleWidthAndCentroid) {
  // 4 × 4 samples per pixel: a still edge's coverage is exact to 1/4 pixel.
  RenderOptions ro;
  ro.spatial_samples_per_axis = 4;
  StadiumRenderer renderer(NoMoverShadows(), ro, 21);  // the mover's own pixels only
  const FrontalSetup setup;
  const Camera& cam = setup.cam;
  const std::vector<MovingBody> bodies = {StillBody({setup.Segment()}, Eigen::Vector3f::Zero(), 5)};
  const cv::Mat bg = renderer.RenderBackground(cam);
  const cv::Mat cov = BlackCoverage(renderer.RenderFrame(cam, 4, {}, bodies), bg);
  // Width: coverage summed across rows of the cylindrical part.
  const double y_top = cam.ProjectToPixel({setup.x0, 18, 1.75})->y();
  const double y_bottom = cam.ProjectToPixel({setup.x0, 18, 1.25})->y();
  double width_sum = 0;
  int rows = 0;
  for (int y = static_cast<int>(std::ceil(y_top)); y <= static_cast<int>(y_bottom); ++y) {
    width_sum += cv::sum(cov.row(y))[0];
    ++rows;
  }
  ASSERT_GT(rows, 20);
  const double width = width_sum / rows;
  EXPECT_NEAR(width, 2 * setup.r * cam.fx / setup.depth, 1.0);
  EXPECT_NEAR(width, setup.ExactWidthPx(), 0.3);
  EXPECT_GT(width, 10);
  // Centroid of the whole coverage (end spheres included) at the midpoint.
  double sw = 0, sx = 0, sy = 0;
  for (int y = 0; y < cov.rows; ++y) {
    for (int x = 0; x < cov.cols; ++x) {
      const double w = cov.at<double>(y, x);
      sw += w;
      sx += w * x;
      sy += w * y;
    }
  }
  const Eigen::Vector2d mid = *cam.ProjectToPixel({setup.x0, 18, 1.5});
  EXPECT_NEAR(sx / sw, mid.x(), 0.5);
  EXPECT_NEAR(sy / sw, mid.y(), 0.5);
  // Total coverage: the silhouette's area (rectangle plus two discs), in pixels.
  const double px_per_m = cam.fx / setup.depth;
  const double area = (1.0 * 2 * setup.r + kPi * setup.r * setup.r) * px_per_m * px_per_m;
  EXPECT_NEAR(sw, area, 0.03 * area);
}

// (7) A capsule translating across the view smears by speed × shutter, and
// keeps its width as total coverage per row.
TEST(RenderBody, TranslatingCapsuleSmearsBySpeedTimesShutter) {
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 22);
  FrontalSetup setup;
  setup.x0 = 0.0;
  Camera& cam = setup.cam;
  cam.shutter_s = 0.01;
  const int frame = 6;
  const double t_mid = cam.FrameMidTime(frame);
  const Eigen::Vector3d v(40, 0, 0);
  const std::vector<MovingBody> bodies = {
      TranslatingBody({setup.Segment()}, t_mid, v, Eigen::Vector3f::Zero(), 5)};
  const cv::Mat cov =
      BlackCoverage(renderer.RenderFrame(cam, frame, {}, bodies), renderer.RenderBackground(cam));
  const double open = cam.FrameOpenTime(frame), close = open + cam.shutter_s;
  const Eigen::Vector3d mid(0, 18, 1.5);
  const double smear = (*cam.ProjectToPixel(mid + v * (close - t_mid)) -
                        *cam.ProjectToPixel(mid + v * (open - t_mid)))
                           .norm();
  ASSERT_GT(smear, 20);
  const int y0 = static_cast<int>(std::ceil(cam.ProjectToPixel({0, 18, 1.75})->y()));
  const int y1 = static_cast<int>(cam.ProjectToPixel({0, 18, 1.25})->y());
  double extent_sum = 0, width_sum = 0;
  for (int y = y0; y <= y1; ++y) {
    int x_min = cov.cols, x_max = -1;
    for (int x = 0; x < cov.cols; ++x) {
      if (cov.at<double>(y, x) > 0.02) {
        x_min = std::min(x_min, x);
        x_max = std::max(x_max, x);
      }
    }
    ASSERT_GE(x_max, 0) << "row " << y;
    extent_sum += x_max - x_min + 1;
    width_sum += cv::sum(cov.row(y))[0];
  }
  const int rows = y1 - y0 + 1;
  const double measured = extent_sum / rows - setup.ExactWidthPx();
  EXPECT_NEAR(measured, smear, 0.1 * smear);
  // Motion blur moves coverage around but does not create or lose any.
  EXPECT_NEAR(width_sum / rows, setup.ExactWidthPx(), 0.5);
}

// (8) Fast path == brute force with bodies (a walking, arm-swinging figure,
// a capsule a == b, a fast bat-like capsule and the ball), through a lens with
// rolling shutter; and with a body so close that the whole frame is ray-cast.
using test::ExactTimeSampling;

// A person, a swung bat and a thrown ball seen close, with distortion and
// rolling shutter (the scene of the fast-path tests below).
struct BodyScene {
  Camera cam;
  int frame = 9;
  std::vector<MovingSphere> spheres;
  std::vector<MovingBody> bodies;
};

BodyScene MakeBodyScene() {
  BodyScene b;
  b.cam = TestCamera("body_cam", {1.2, 9, 2.2}, {0, 18.3, 1.0}, 30);
  b.cam.distortion = {-0.05, 0.01, 0, 0, 0};
  b.cam.rolling_shutter_s = 0.02;
  b.cam.shutter_s = 1.0 / 250;
  const double t = b.cam.FrameMidTime(b.frame);
  MovingBody bat;
  bat.instance_id = 9;
  bat.albedo = {Eigen::Vector3f(0.7f, 0.5f, 0.3f)};
  bat.segments_at = [t](double s) {
    const double ang = 30.0 * (s - t);
    const Eigen::Vector3d knob(1.0, 18.0, 1.0);
    const Eigen::Vector3d dir(std::cos(ang), -std::sin(ang), 0.2);
    return std::vector<CapsuleSegment>{{knob, knob + 0.84 * dir.normalized(), 0.017, 0.033}};
  };
  b.bodies = {StickFigure({0, 18.3, 0.24}, t, 25.0, {0.5, -1.0, 0}, 1), bat};
  b.spheres = {Linear({0.2, 15.0, 1.6}, t, {0, -38, -1}, 0.0366, 0.85f)};
  return b;
}

TEST(RenderBody, FastPathEqualsReference) {
  StadiumRenderer renderer(NoMoverShadows(), ExactTimeSampling(),
                           23);  // the mover's own pixels only
  const BodyScene scene = MakeBodyScene();
  const Camera& cam = scene.cam;
  const int frame = scene.frame;
  const std::vector<MovingSphere>& spheres = scene.spheres;
  const std::vector<MovingBody>& bodies = scene.bodies;
  const cv::Mat fast = renderer.RenderFrame(cam, frame, spheres, bodies);
  const cv::Mat ref = renderer.RenderFrameReference(cam, frame, spheres, bodies);
  const cv::Mat bg = renderer.RenderBackground(cam);
  EXPECT_EQ(cv::norm(fast, ref, cv::NORM_INF), 0);
  EXPECT_GT(cv::countNonZero(AbsDiff(fast, bg) > 0), 500);
  const cv::Rect box = renderer.MoverBox(cam, frame, spheres, bodies);
  EXPECT_LT(box.area(), cam.width * cam.height / 2);
  // The boxes RenderFrame casts are much less than their bounding box.
  double boxes_area = 0;
  for (const cv::Rect& b : renderer.MoverBoxes(cam, frame, spheres, bodies)) boxes_area += b.area();
  EXPECT_GT(boxes_area, 0);

  // A capsule 6 cm in front of the lens: the whole frame is ray-cast.
  const Eigen::Vector3d eye = cam.CenterInWorld();
  const Eigen::Vector3d ahead = cam.RayThroughPixel({100, 60}).direction;
  const std::vector<MovingBody> close = {
      StillBody({{eye + 0.06 * ahead, eye + 0.06 * ahead + Eigen::Vector3d(0, 0, 0.3), 0.02, 0.02}},
                Eigen::Vector3f(0.3f, 0.2f, 0.1f), 4)};
  EXPECT_EQ(renderer.MoverBox(cam, frame, {}, close), cv::Rect(0, 0, cam.width, cam.height));
  const cv::Mat fast_close = renderer.RenderFrame(cam, frame, {}, close);
  EXPECT_EQ(
      cv::norm(fast_close, renderer.RenderFrameReference(cam, frame, {}, close), cv::NORM_INF), 0);
  EXPECT_GT(cv::countNonZero(AbsDiff(fast_close, bg) > 0), 50);
}

// (4b) Adaptive time sampling (the default) against brute force: below one
// grey level on average, and within a few levels everywhere except where a
// mover's edge sweeps during the exposure. Those pixels are the ones whose
// content at the shutter's opening and at its closing differ (two still
// frames of the reference, a microsecond of shutter each, dilated by a pixel).
// A primitive that moves less than half its radius over the exposure gets a
// single box (and a single shadow box) for the whole exposure instead of one
// per time step interval; a faster one keeps one per interval. Either way,
// everything the brute-force reference draws differently from the
// background, the mover and its shadow, lies inside the boxes, and the fast
// path equals the reference. Seen steeply from above through a distorting
// lens with rolling shutter, the ground shadows in view.
TEST(RenderBody, SlowMoverGetsOneBoxForTheWholeExposure) {
  const StadiumOptions with_shadows;  // default: sun and mover shadows on
  ASSERT_TRUE(with_shadows.mover_shadows);
  StadiumRenderer renderer(with_shadows, ExactTimeSampling(), 31);
  Camera cam = TestCamera("above", {0.3, 15.5, 4.0}, {0, 18.0, 0}, 60);
  cam.distortion = {-0.05, 0.01, 0, 0, 0};
  cam.rolling_shutter_s = 0.01;
  cam.shutter_s = 0.004;
  const int frame = 5;
  const auto [open, close] = StadiumRenderer::FrameExposureUnion(cam, frame);
  const double mid = 0.5 * (open + close), half_span = 0.5 * (close - open);
  // Thick enough that its offset (11 cm, ~8 px) exceeds the boxes' margin.
  const double radius = 0.25;
  // Largest offset from the mid-exposure position: 0.45 and 3 radii.
  const Eigen::Vector3d slow_v(0.45 * radius / half_span, 0, 0);
  const Eigen::Vector3d fast_v(0, 3.0 * radius / half_span, 0);
  const CapsuleSegment post{{-0.6, 18.0, 0.3}, {-0.6, 18.0, 1.3}, radius, radius};
  const CapsuleSegment rail{{0.6, 17.5, 0.4}, {0.6, 18.3, 1.1}, radius, radius};
  const Eigen::Vector3f dark(0.1f, 0.1f, 0.1f);
  const std::vector<MovingBody> slow = {TranslatingBody({post}, mid, slow_v, dark, 1)};
  const std::vector<MovingBody> fast = {TranslatingBody({rail}, mid, fast_v, dark, 2)};
  const double ball_radius = 0.2;
  const std::vector<MovingSphere> slow_ball = {
      Linear({0.0, 19.0, 0.8}, mid, Eigen::Vector3d(0.45 * ball_radius / half_span, 0, 0),
             ball_radius, 0.1f)};

  // One own box and one shadow box for a slow primitive, 8 + 8 for a fast one.
  EXPECT_EQ(renderer.MoverBoxes(cam, frame, {}, slow).size(), 2u);
  EXPECT_EQ(renderer.MoverBoxes(cam, frame, slow_ball, {}).size(), 2u);
  EXPECT_EQ(renderer.MoverBoxes(cam, frame, {}, fast).size(),
            2u * (StadiumRenderer::kMotionTimeSteps - 1));

  StadiumOptions no_shadows = with_shadows;
  no_shadows.mover_shadows = false;
  StadiumRenderer unshadowed(no_shadows, ExactTimeSampling(), 31);
  const cv::Mat bg = renderer.RenderBackground(cam);
  struct Case {
    const char* name;
    std::vector<MovingSphere> spheres;
    std::vector<MovingBody> bodies;
  };
  const std::vector<Case> cases = {{"slow capsule", {}, slow},
                                   {"slow ball", slow_ball, {}},
                                   {"all three", slow_ball, {slow[0], fast[0]}}};
  // Pixels where `image` differs from the background outside `boxes`.
  // `r`'s reference frame of case c differs from the background only inside
  // r's mover boxes, and r's fast path equals it; returns the reference.
  auto check_boxes_and_fast_path = [&](StadiumRenderer& r, const Case& c) {
    const cv::Mat ref = r.RenderFrameReference(cam, frame, c.spheres, c.bodies);
    cv::Mat outside(cam.height, cam.width, CV_8U, cv::Scalar(255));
    for (const cv::Rect& b : r.MoverBoxes(cam, frame, c.spheres, c.bodies)) outside(b).setTo(0);
    EXPECT_EQ(cv::countNonZero((AbsDiff(ref, bg) > 0) & outside), 0) << c.name;
    EXPECT_EQ(cv::norm(r.RenderFrame(cam, frame, c.spheres, c.bodies), ref, cv::NORM_INF), 0)
        << c.name;
    return ref;
  };
  for (const Case& c : cases) {
    // The mover's own pixels, without shadows (the shadow boxes would hide
    // a too small own box).
    const cv::Mat own = check_boxes_and_fast_path(unshadowed, c);
    EXPECT_GT(cv::countNonZero(AbsDiff(own, bg) > 0), 200) << c.name;
    // With its shadow, which is in view (it changes pixels the unshadowed
    // render does not).
    const cv::Mat ref = check_boxes_and_fast_path(renderer, c);
    EXPECT_GT(cv::countNonZero(AbsDiff(ref, own) > 0), 50) << c.name;
  }
}

TEST(RenderBody, AdaptiveTimeSamplingAgreesWithReference) {
  const BodyScene scene = MakeBodyScene();
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 23);
  const cv::Mat fast = renderer.RenderFrame(scene.cam, scene.frame, scene.spheres, scene.bodies);
  const cv::Mat ref =
      renderer.RenderFrameReference(scene.cam, scene.frame, scene.spheres, scene.bodies);
  Camera open = scene.cam, close = scene.cam;
  open.shutter_s = close.shutter_s = 1e-6;
  close.clock_offset_s += scene.cam.shutter_s - 1e-6;
  const cv::Mat at_open =
      renderer.RenderFrameReference(open, scene.frame, scene.spheres, scene.bodies);
  const cv::Mat at_close =
      renderer.RenderFrameReference(close, scene.frame, scene.spheres, scene.bodies);
  cv::Mat edges;
  cv::dilate(AbsDiff(at_open, at_close) > 0, edges, cv::Mat::ones(3, 3, CV_8U));
  // Per channel, 8-bit levels.
  cv::Mat diff;
  cv::absdiff(fast, ref, diff);
  const cv::Scalar mean = cv::mean(diff);
  EXPECT_LT((mean[0] + mean[1] + mean[2]) / 3, 1.0);
  cv::Mat channels[3];
  cv::split(diff, channels);
  const cv::Mat largest = cv::max(cv::max(channels[0], channels[1]), channels[2]);
  double outside_edges = 0;
  cv::minMaxLoc(largest, nullptr, &outside_edges, nullptr, nullptr, ~edges);
  EXPECT_LE(outside_edges, 3.0);
  // The scene has moving edges, and the fast path draws the movers.
  EXPECT_GT(cv::countNonZero(edges), 200);
  EXPECT_GT(cv::countNonZero(AbsDiff(fast, renderer.RenderBackground(scene.cam)) > 0), 500);
}

// (9) The bytes do not depend on the thread count, with bodies.
TEST(RenderBody, SameBytesForAnyThreadCount) {
  Camera cam = TestCamera("cf_body", {0.6, -22, 13}, {0, 18.3, 1.0}, 8);
  cam.rolling_shutter_s = 0.01;
  const double t = cam.FrameMidTime(3);
  const std::vector<MovingBody> bodies = {StickFigure({0, 18.3, 0.24}, t, 25.0, {0, -2, 0}, 1)};
  const std::vector<MovingSphere> spheres = {
      Linear({0.1, 17.0, 1.8}, t, {0, -39, -2}, 0.0366, 0.85f)};
  cv::Mat frames[2];
  for (int k = 0; k < 2; ++k) {
    RenderOptions ro;
    ro.num_threads = k + 1;
    StadiumRenderer renderer(StadiumOptions(), ro, 31);
    frames[k] = renderer.RenderFrame(cam, 3, spheres, bodies);
    if (k == 1) {
      EXPECT_GT(cv::countNonZero(AbsDiff(frames[k], renderer.RenderBackground(cam)) > 0), 1000);
    }
  }
  EXPECT_EQ(cv::norm(frames[0], frames[1], cv::NORM_INF), 0);
}

// Distance from p to the segment ab in the plane.
double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double u =
      ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).norm();
}

// (10) A body changes only the pixels its silhouette touches: every pixel
// clear of the projected capsules equals the background byte for byte, and
// every pixel well inside them differs.
TEST(RenderBody, RestOfTheImageIsTheBackground) {
  StadiumRenderer renderer(NoMoverShadows(), RenderOptions(), 24);  // the mover's own pixels only
  const Camera cam = TestCamera("mound", {0.6, -2, 4}, {0, 18.3, 1.0}, 10);
  const MovingBody body = StickFigure({0, 18.3, 0.24}, 0.0, 0.0, Eigen::Vector3d::Zero(), 1);
  const std::vector<CapsuleSegment> segs = body.segments_at(0.0);
  const cv::Mat frame = renderer.RenderFrame(cam, 2, {}, {body});
  const cv::Mat bg = renderer.RenderBackground(cam);
  int outside = 0, inside = 0;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      double margin = 1e9;  // > 0: outside every capsule's silhouette by that many pixels
      for (const CapsuleSegment& s : segs) {
        const Eigen::Vector2d pa = *cam.ProjectToPixel(s.a), pb = *cam.ProjectToPixel(s.b);
        const double depth =
            std::min((cam.cam_from_world * s.a).z(), (cam.cam_from_world * s.b).z());
        const double r_px = std::max(s.radius_a_m, s.radius_b_m) * cam.fx / depth;
        margin = std::min(margin, SegmentDistance(Eigen::Vector2d(x, y), pa, pb) - r_px);
      }
      const cv::Vec3b f = frame.at<cv::Vec3b>(y, x), b = bg.at<cv::Vec3b>(y, x);
      if (margin > 1.5) {
        ++outside;
        ASSERT_EQ(f, b) << x << "," << y;
      } else if (margin < -1.5) {
        ++inside;
        EXPECT_NE(f, b) << x << "," << y;
      }
    }
  }
  EXPECT_GT(inside, 300);
  EXPECT_GT(outside, cam.width * cam.height / 2);
}

// (11) A capsule with a == b is a sphere: the same image as a MovingSphere.
TEST(RenderBody, DegenerateCapsuleIsTheSphere) {
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 25);
  const Camera cam = TestCamera("sph", {3, 5, 2}, {0, 12, 1}, 25);
  const double t = cam.FrameMidTime(1);
  const Eigen::Vector3d p0(0.2, 12, 1.2), v(3, -8, 1);
  const float albedo = 0.7f;
  MovingBody head;
  head.segments_at = [=](double s) {
    const Eigen::Vector3d p = p0 + v * (s - t);
    return std::vector<CapsuleSegment>{{p, p, 0.11, 0.11}};
  };
  head.albedo = {Eigen::Vector3f::Constant(albedo)};
  const cv::Mat as_body = renderer.RenderFrame(cam, 1, {}, {head});
  const cv::Mat as_sphere = renderer.RenderFrame(cam, 1, {Linear(p0, t, v, 0.11, albedo)});
  EXPECT_EQ(cv::norm(as_body, as_sphere, cv::NORM_INF), 0);
  EXPECT_GT(cv::countNonZero(AbsDiff(as_body, renderer.RenderBackground(cam)) > 0), 100);
}

// (12) A capsule seen end-on is solid: rays within ~1e-3 rad of an Embree
// curve's axis mostly miss its near end (and find the far end or nothing);
// the end spheres cover them, so the first hit is the near end sphere.
TEST(Visibility, EndOnCapsuleIsSolid) {
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 26);
  const Camera cam = TestCamera("endon", {0.7, -3, 2.9}, {-1.3, 10, 0.6}, 30);
  const Eigen::Vector3d eye = cam.CenterInWorld();
  int checked = 0;
  for (const Eigen::Vector2d& px :
       {Eigen::Vector2d(159.75, 89.75), Eigen::Vector2d(100.25, 60.75),
        Eigen::Vector2d(220.75, 130.25), Eigen::Vector2d(60.25, 150.25)}) {
    const Eigen::Vector3d ray = cam.RayThroughPixel(px).direction;
    for (double tilt : {0.0, 1e-5, 5e-5, 2e-4}) {
      const Eigen::Vector3d axis =
          (ray + tilt * ray.cross(Eigen::Vector3d::UnitZ()).normalized()).normalized();
      for (double r_far : {0.1, 0.12}) {
        const std::vector<MovingBody> bodies = {StillBody(
            {{eye + 8.0 * axis, eye + 9.0 * axis, 0.1, r_far}}, Eigen::Vector3f::Ones(), 1)};
        const PointVisibility v = renderer.PointsVisible(cam, 0, cam.FrameMidTime(0),
                                                         {eye + 8.5 * ray}, {0.0}, {}, bodies)[0];
        EXPECT_TRUE(v.occluded) << px.transpose() << " tilt " << tilt << " r " << r_far;
        EXPECT_NEAR(v.hit_distance_m, 7.9, 2e-3) << px.transpose() << " tilt " << tilt;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 32);
}

// (13) Bad bodies throw InputError naming the field.
TEST(RenderBody, BadBodiesThrowNamingTheField) {
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 27);
  const Camera cam = TestCamera("bad", {0, 0, 1.5}, {0, 10, 1.5}, 30);
  auto expect_error = [&](const MovingBody& body, const std::string& field) {
    try {
      renderer.RenderFrame(cam, 0, {}, {body});
      FAIL() << "expected InputError for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  const CapsuleSegment seg{{0, 10, 1}, {0, 10, 2}, 0.1, 0.1};
  MovingBody growing = StillBody({seg}, Eigen::Vector3f::Ones(), 1);
  growing.segments_at = [seg, cam](double t) {
    return std::vector<CapsuleSegment>(t > cam.FrameMidTime(0) ? 2 : 1, seg);
  };
  expect_error(growing, "MovingBody[0].segments_at");
  MovingBody colours = StillBody({seg, seg, seg}, Eigen::Vector3f::Ones(), 1);
  colours.albedo = {Eigen::Vector3f::Ones(), Eigen::Vector3f::Ones()};
  expect_error(colours, "MovingBody[0].albedo");
  CapsuleSegment flat = seg;
  flat.radius_b_m = 0;
  expect_error(StillBody({flat}, Eigen::Vector3f::Ones(), 1), "segments_at");
  expect_error(MovingBody(), "MovingBody[0].segments_at");
}

// A big capsule across the view of a level camera, 10 m ahead.
struct VisibilitySetup {
  Camera cam = TestCamera("vis", {0, 0, 1.5}, {0, 10, 1.5}, 30);
  MovingBody wall =
      StillBody({{{-1, 10, 1.5}, {1, 10, 1.5}, 0.3, 0.3}}, Eigen::Vector3f::Ones(), 7);
};

// (14) Visibility: behind a capsule is occluded, in front is visible; a
// point inside or on its own capsule counts as seen from the near side only.
TEST(Visibility, PointsBehindInFrontAndOnTheirOwnCapsule) {
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 28);
  const VisibilitySetup v;
  const double t = v.cam.FrameMidTime(0);
  const std::vector<Eigen::Vector3d> points = {
      {0, 15, 1.5},      // 0 behind the capsule
      {0, 5, 1.5},       // 1 in front of it
      {0, 10.3, 1.5},    // 2 far side of its own capsule
      {0, 9.7, 1.5},     // 3 near side of its own capsule
      {0, 10, 1.5},      // 4 on the axis, inside its own capsule
      {0, 10, 1.5},      // 5 the same without tolerance
      {3, 20, -1},       // 6 under the ground
      {0, -5, 1.5},      // 7 behind the camera
      {0.2, 9.7, 1.5},   // 8 on the near surface, no tolerance
      {0.2, 9.85, 1.5},  // 9 inside, 0.15 m from the axis, no tolerance
      {0.2, 9.85, 1.5},  // 10 the same with its capsule's radius
  };
  const std::vector<double> self_r = {0, 0, 0.3, 0.3, 0.3, 0, 0, 0, 0, 0, 0.3};
  const std::vector<PointVisibility> vis =
      renderer.PointsVisible(v.cam, 0, t, points, self_r, {}, {v.wall});
  ASSERT_EQ(vis.size(), points.size());
  EXPECT_TRUE(vis[0].occluded);
  EXPECT_FALSE(vis[0].visible());
  EXPECT_TRUE(vis[0].in_view);
  EXPECT_EQ(vis[0].occluder, Occluder::kBody);
  EXPECT_EQ(vis[0].occluder_index, 0);
  EXPECT_EQ(vis[0].occluder_instance_id, 7);
  EXPECT_NEAR(vis[0].hit_distance_m, 9.7, 1e-3);
  EXPECT_NEAR(vis[0].distance_m, 15, 1e-9);
  EXPECT_TRUE(vis[1].visible());
  EXPECT_EQ(vis[1].occluder, Occluder::kNone);
  EXPECT_EQ(vis[1].occluder_instance_id, -1);
  EXPECT_TRUE(vis[2].occluded);
  EXPECT_EQ(vis[2].occluder_instance_id, 7);
  EXPECT_TRUE(vis[3].visible());
  EXPECT_TRUE(vis[4].visible());
  EXPECT_TRUE(vis[5].occluded);
  EXPECT_TRUE(vis[6].occluded);
  EXPECT_EQ(vis[6].occluder, Occluder::kField);
  EXPECT_EQ(vis[6].occluder_instance_id, -1);
  EXPECT_FALSE(vis[7].in_view);
  EXPECT_FALSE(vis[7].visible());
  EXPECT_FALSE(vis[7].occluded);
  // A surface point is hit where it is; a point inside its capsule needs
  // the tolerance (its ray enters the capsule ~15 cm before it).
  EXPECT_TRUE(vis[8].visible());
  EXPECT_NEAR(vis[8].hit_distance_m, vis[8].distance_m, 2e-3);
  EXPECT_TRUE(vis[9].occluded);
  EXPECT_NEAR(vis[9].distance_m - vis[9].hit_distance_m, 0.15, 2e-3);
  EXPECT_TRUE(vis[10].visible());
}

// (15) Visibility follows the movers through the exposure and sees the ball.
TEST(Visibility, FollowsMoversInTimeAndReportsTheBall) {
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 29);
  VisibilitySetup v;
  const int frame = 3;
  const double open = v.cam.FrameOpenTime(frame), close = open + v.cam.shutter_s;
  const double t_mid = v.cam.FrameMidTime(frame);
  // A thin upright capsule crossing the line of sight at 100 m/s: x = -0.2 at
  // the open, 0 mid-exposure, +0.2 at the close.
  const MovingBody runner = TranslatingBody({{{0, 10, 1.0}, {0, 10, 2.0}, 0.1, 0.1}}, t_mid,
                                            {100, 0, 0}, Eigen::Vector3f::Ones(), 11);
  const std::vector<Eigen::Vector3d> behind = {{0, 15, 1.5}};
  auto occluded_at = [&](double t) {
    return renderer.PointsVisible(v.cam, frame, t, behind, {0.0}, {}, {runner})[0].occluded;
  };
  EXPECT_FALSE(occluded_at(open));
  EXPECT_TRUE(occluded_at(t_mid));
  EXPECT_FALSE(occluded_at(close));
  EXPECT_THROW(occluded_at(close + 0.01), InputError);
  EXPECT_THROW(renderer.PointsVisible(v.cam, frame, t_mid, behind, {}, {}, {runner}), InputError);
  // The ball in front of the wall capsule occludes first.
  MovingSphere ball = Still({0, 6, 1.5}, 0.0366, 0.85f);
  ball.instance_id = 3;
  const PointVisibility pv =
      renderer.PointsVisible(v.cam, frame, t_mid, behind, {0.0}, {ball}, {v.wall})[0];
  EXPECT_EQ(pv.occluder, Occluder::kSphere);
  EXPECT_EQ(pv.occluder_index, 0);
  EXPECT_EQ(pv.occluder_instance_id, 3);
  EXPECT_NEAR(pv.hit_distance_m, 6 - 0.0366, 1e-3);
}

// (16) Instance ids: the nearest mover's id at each pixel centre, -1 elsewhere.
TEST(Visibility, InstanceIdImage) {
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 30);
  VisibilitySetup v;
  MovingSphere ball = Still({0.5, 6, 1.5}, 0.1, 0.85f);
  ball.instance_id = 3;
  const cv::Mat ids = renderer.RenderInstanceIds(v.cam, 0, {ball}, {v.wall});
  ASSERT_EQ(ids.type(), CV_32SC1);
  const Eigen::Vector2d on_ball = *v.cam.ProjectToPixel({0.5, 6, 1.5});
  const Eigen::Vector2d on_wall = *v.cam.ProjectToPixel({-0.5, 10, 1.5});
  auto id_at = [&](const Eigen::Vector2d& p) {
    return ids.at<int>(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x())));
  };
  EXPECT_EQ(id_at(on_ball), 3);
  EXPECT_EQ(id_at(on_wall), 7);
  EXPECT_EQ(ids.at<int>(5, 5), -1);
  // The capsule's pixel count is about its projected area less the ball's.
  const double px_per_m = v.cam.fx / 10.0;
  const double wall_area = (2 * 2 * 0.3 + kPi * 0.09) * px_per_m * px_per_m;
  const int wall_px = cv::countNonZero(ids == 7);
  EXPECT_GT(wall_px, 0.8 * wall_area);
  EXPECT_LT(wall_px, 1.05 * wall_area);
}

// (17) Several cameras with one timing see exactly what each sees alone; a
// camera with another exposure is refused, naming it.
TEST(Visibility, SeveralCamerasAnswerAsEachAlone) {
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 29);
  const VisibilitySetup v;
  Camera side = TestCamera("side", {6, 10, 1.5}, {0, 10, 1.5}, 40);
  side.fps = v.cam.fps;
  side.shutter_s = v.cam.shutter_s;
  const std::vector<Camera> cams = {v.cam, side};
  const double t = v.cam.FrameMidTime(0);
  const std::vector<Eigen::Vector3d> points = {
      {0, 15, 1.5}, {0, 5, 1.5}, {0, 10.3, 1.5}, {3, 20, -1}};
  const std::vector<double> radii = {0, 0, 0.3, 0};
  const auto both = renderer.PointsVisibleFromCameras(cams, 0, t, points, radii, {}, {v.wall});
  ASSERT_EQ(both.size(), 2u);
  for (size_t c = 0; c < cams.size(); ++c) {
    const auto alone = renderer.PointsVisible(cams[c], 0, t, points, radii, {}, {v.wall});
    ASSERT_EQ(both[c].size(), alone.size());
    for (size_t i = 0; i < alone.size(); ++i) {
      EXPECT_EQ(both[c][i].visible(), alone[i].visible()) << c << " " << i;
      EXPECT_EQ(both[c][i].occluder, alone[i].occluder) << c << " " << i;
      EXPECT_EQ(both[c][i].hit_distance_m, alone[i].hit_distance_m) << c << " " << i;
    }
  }
  // From the side the point behind the capsule (seen along y from the front)
  // is in the open: the two answers differ where the geometry says so.
  EXPECT_TRUE(both[0][0].occluded);
  EXPECT_FALSE(both[1][0].occluded);
  Camera slower = side;
  slower.fps = v.cam.fps / 2;
  try {
    renderer.PointsVisibleFromCameras({v.cam, slower}, 1, v.cam.FrameMidTime(1), points, radii, {},
                                      {v.wall});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cameras[1]"), std::string::npos) << e.what();
  }
}

// (18) The surface height: the field is at 0, the mound's flat top at the
// rubber's 10 in, and behind home the stands rise row by row to their top
// tier, stands_height_m, whether or not spectators sit on them.
TEST(Visibility, SurfaceHeightFollowsFieldMoundAndStands) {
  for (const double occupancy : {0.0, 1.0}) {
    StadiumOptions stadium;
    stadium.stands_height_m = 15;
    stadium.crowd_occupancy = occupancy;
    const StadiumRenderer renderer(stadium, RenderOptions(), 30);
    // (The infield grass lies 6 mm up, above the dirt, against z-fighting.)
    EXPECT_NEAR(renderer.SurfaceHeightAt(6, 8), 0.006, 1e-4);
    EXPECT_NEAR(renderer.SurfaceHeightAt(40, 60), 0.0, 1e-4);
    EXPECT_NEAR(renderer.SurfaceHeightAt(0, MoundGeometry::kRubberFrontYM + 0.1),
                MoundGeometry::kRubberTopZM, 2e-3);
    double highest = 0, previous = 0;
    int drops = 0;
    for (double y = -19; y > -80; y -= 0.25) {
      const double h = renderer.SurfaceHeightAt(0.3, y);
      if (h < previous - 1e-3 && h > 0) ++drops;
      if (h > 0) previous = h;
      highest = std::max(highest, h);
    }
    EXPECT_NEAR(highest, stadium.stands_height_m, 1e-3) << occupancy;
    EXPECT_EQ(drops, 0) << occupancy;
    EXPECT_THROW(renderer.SurfaceHeightAt(std::nan(""), 0), InputError);
  }
}

}  // namespace
}  // namespace lego
