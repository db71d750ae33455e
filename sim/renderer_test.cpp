#include "sim/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "sim/embree_device.h"
#include "sim/stadium_geometry.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Independent sRGB encoder for oracles.
int Srgb8(double linear) {
  const double v = std::clamp(linear, 0.0, 1.0);
  const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
  return static_cast<int>(std::lround(s * 255));
}

// Sum over channels of |a - b| per pixel, as doubles.
cv::Mat AbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  cv::Mat f;
  d.convertTo(f, CV_32FC3);
  cv::Mat channels[3];
  cv::split(f, channels);
  return channels[0] + channels[1] + channels[2];
}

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

// Topmost upward-facing triangle of the mesh containing (x, y) (brute force).
int TopTriangleAt(const StadiumMesh& mesh, double x, double y) {
  int best = -1;
  double best_z = -1e9;
  for (int i = 0; i < mesh.NumTriangles(); ++i) {
    if (mesh.normal[i].z() < 0.99f) continue;
    const Eigen::Vector3f& a = mesh.vertices[mesh.triangles[i][0]];
    const Eigen::Vector3f& b = mesh.vertices[mesh.triangles[i][1]];
    const Eigen::Vector3f& c = mesh.vertices[mesh.triangles[i][2]];
    auto edge = [&](const Eigen::Vector3f& p, const Eigen::Vector3f& q) {
      return (q.x() - p.x()) * (y - p.y()) - (q.y() - p.y()) * (x - p.x());
    };
    const double e0 = edge(a, b), e1 = edge(b, c), e2 = edge(c, a);
    const bool inside = (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
    if (inside && a.z() > best_z) {
      best_z = a.z();
      best = i;
    }
  }
  return best;
}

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

TEST(StadiumGeometry, FewThousandValidTriangles) {
  const StadiumMesh mesh = BuildStadiumMesh(StadiumOptions());
  EXPECT_GT(mesh.NumTriangles(), 1000);
  EXPECT_LT(mesh.NumTriangles(), 10000);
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
  Eigen::Vector3f rubber_lo = lo, rubber_hi = hi, mound_hi = hi;
  for (int i = 0; i < mesh.NumTriangles(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& v = mesh.vertices[mesh.triangles[i][k]];
      if (mesh.kind[i] == SurfaceKind::kHomePlate) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      } else if (mesh.kind[i] == SurfaceKind::kRubber) {
        rubber_lo = rubber_lo.cwiseMin(v);
        rubber_hi = rubber_hi.cwiseMax(v);
      } else if (mesh.kind[i] == SurfaceKind::kMound) {
        mound_hi = mound_hi.cwiseMax(v);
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
  EXPECT_LT(mound_hi.z(), 0.254);
  EXPECT_GT(mound_hi.z(), 0.24);
  // Grass, dirt and plate are where the rules put them.
  EXPECT_EQ(mesh.kind[TopTriangleAt(mesh, 0.0, 0.2)], SurfaceKind::kHomePlate);
  EXPECT_EQ(mesh.kind[TopTriangleAt(mesh, 0.0, 17.5)], SurfaceKind::kMound);
  EXPECT_EQ(mesh.kind[TopTriangleAt(mesh, 0.0, 45.0)], SurfaceKind::kDirt);  // behind 2B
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
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 11);
  Camera cam = TestCamera("down", {0, 15, 10}, {0, 15, 0}, 50);
  cam.distortion = {-0.25, 0.05, 0.001, -0.001, 0};
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(2.8, 13.2, 1.0), Eigen::Vector3d(-1.3, 16.2, 0.6)}) {
    // Albedo far above 1 saturates the ball to white, so |diff| is pure coverage.
    const std::vector<MovingSphere> movers = {Still(p, 0.15, 50.0f)};
    const cv::Mat diff = AbsDiff(renderer.RenderFrame(cam, 5, movers), renderer.RenderBackground(cam));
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
  const cv::Mat diff = AbsDiff(renderer.RenderFrame(cam, frame, movers), renderer.RenderBackground(cam));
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
  const cv::Mat diff_seed = AbsDiff(other.RenderFrame(cam, frame, movers), renderer.RenderFrame(cam, frame, movers));
  EXPECT_GT(cv::sum(diff_seed)[0], 0);
  EXPECT_LT(cv::sum(diff_seed)[0] / cv::sum(diff)[0], 0.25);
}

// (3) The fast path (cached background + swept box) equals brute force, also
// with rolling shutter, distortion and a ball close enough for the full-frame
// fallback.
TEST(RenderFrame, FastPathEqualsReference) {
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 13);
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
    cv::Mat d;
    cv::absdiff(fast, ref, d);
    double max_d = 0;
    cv::minMaxLoc(d.reshape(1), nullptr, &max_d);
    EXPECT_LT(cv::mean(d)[0], 0.5) << "case " << i;
    EXPECT_LE(max_d, 2) << "case " << i;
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
  const std::vector<MovingSphere> movers = {Linear({-0.3, 14, 1.7}, t, {0.8, -39, -3}, 0.0366, 0.85f)};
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
  const StadiumOptions so;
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
          uniform = uniform && other >= 0 && renderer.mesh().albedo[other] == renderer.mesh().albedo[tri];
        }
      }
      if (!uniform) continue;
      // Nothing standing (wall, stands) in front of it.
      const Eigen::Vector3d to_cam = cam.CenterInWorld() - Eigen::Vector3d(gx, gy, 0);
      if (to_cam.norm() > 60) continue;
      const Eigen::Vector3d p_cam = cam.cam_from_world * Eigen::Vector3d(gx, gy, 0);
      max_lens_shift = std::max(
          max_lens_shift, (*px - Eigen::Vector2d(cam.fx * p_cam.x() / p_cam.z() + cam.cx,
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

}  // namespace
}  // namespace lego
