// Camera and sensor effects in the renderer, the auxiliary EXR and the
// calibration error: oracle tests (rolling shutter skew, jitter displacement,
// aux depth vs the analytic ray-plane distance) and byte equalities
// (effects off, fast path vs reference, thread counts).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "sim/render/aux_buffers.h"
#include "sim/render/renderer.h"
#include "sim/sensors/calibration_error.h"
#include "tests/support/render_test_support.h"
#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

using test::NoMoverShadows;

Camera LevelCamera(const std::string& name, int w = 320, int h = 180) {
  // At (0, 8, 1.5) looking along +y: image right = world +x, 30° wide.
  Camera c = Camera::LookAt(name, {0, 8, 1.5}, {0, 18, 1.5}, w, h, 30);
  c.fps = 30;
  c.shutter_s = 0.004;
  return c;
}

double SrgbToLinear(double v8) {
  const double s = v8 / 255.0;
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

// Coverage of a black mover per pixel: 1 - L(frame) / L(background), green channel.
cv::Mat BlackCoverage(const cv::Mat& frame, const cv::Mat& bg) {
  cv::Mat cov(frame.size(), CV_64FC1);
  for (int y = 0; y < frame.rows; ++y) {
    for (int x = 0; x < frame.cols; ++x) {
      const double b = SrgbToLinear(bg.at<cv::Vec3b>(y, x)[1]);
      const double f = SrgbToLinear(frame.at<cv::Vec3b>(y, x)[1]);
      cov.at<double>(y, x) = b > 0 ? std::clamp(1.0 - f / b, 0.0, 1.0) : 0.0;
    }
  }
  return cov;
}

// Centroid x of a row's coverage (NaN when empty).
double RowCentroid(const cv::Mat& cov, int y) {
  double sw = 0, sx = 0;
  for (int x = 0; x < cov.cols; ++x) {
    const double w = cov.type() == CV_64FC1 ? cov.at<double>(y, x) : cov.at<float>(y, x);
    sw += w;
    sx += w * x;
  }
  return sw > 0 ? sx / sw : std::nan("");
}

// A tall black vertical capsule at depth 10 m (world y = 18) whose axis moves
// along +x at v, through x = 0 at t_ref.
MovingBody MovingPole(double v, double t_ref, double r, int id) {
  MovingBody b;
  b.instance_id = id;
  b.albedo = {Eigen::Vector3f::Zero()};
  b.segments_at = [=](double t) {
    const double x = v * (t - t_ref);
    return std::vector<CapsuleSegment>{{{x, 18, -1.0}, {x, 18, 4.0}, r, r}};
  };
  return b;
}

MovingSphere StillBall(const Eigen::Vector3d& p, double r, float albedo, int id) {
  MovingSphere s;
  s.position_m = [p](double) { return p; };
  s.radius_m = r;
  s.albedo = Eigen::Vector3f::Constant(albedo);
  s.instance_id = id;
  return s;
}

RenderOptions Exact(int threads = -1) { return test::ExactTimeSampling(threads); }

CameraEffects AllEffects() {
  CameraEffects fx;
  JitterOptions j;
  j.std_deg = Eigen::Vector3d(0.2, 0.15, 0.1);
  j.correlation_time_s = 0.05;
  fx.jitter = j;
  SensorOptions s;
  s.full_well_e = 3000;
  s.read_noise_e = 6;
  s.white_balance = Eigen::Vector3d(1.1, 1.0, 0.85);
  s.gamma = 2.2;
  fx.sensor = s;
  return fx;
}

// Rolling shutter oracle: a vertical edge moving horizontally at image speed
// u = fx · v / depth is sheared, row y showing it rolling_shutter_s · y / height
// later, i.e. shifted by u · rolling_shutter_s · y / height pixels. Measured on
// the rendered image (black-pole coverage) and on the aux coverage.
TEST(RollingShutter, MovingVerticalEdgeSkewsByTheExpectedPixels) {
  StadiumRenderer renderer(NoMoverShadows(), RenderOptions(), 31);
  Camera cam = LevelCamera("rs");
  cam.shutter_s = 1e-4;  // 0.1 px of blur: the shear alone
  const int frame = 4;
  const double v = 20.0, depth = 10.0, r = 0.3;
  for (double rs : {0.0, 0.02}) {
    cam.rolling_shutter_s = rs;
    const double t_ref = cam.FrameOpenTime(frame) + 0.5 * rs + 0.5 * cam.shutter_s;
    const std::vector<MovingBody> bodies = {MovingPole(v, t_ref, r, 7)};
    const cv::Mat cov =
        BlackCoverage(renderer.RenderFrame(cam, frame, {}, bodies), renderer.RenderBackground(cam));
    const AuxFrame aux = renderer.RenderAux(cam, frame, {}, bodies, 7);
    const double u = cam.fx * v / depth;  // px/s
    std::vector<double> ys, xs;
    for (int y = 10; y < cam.height - 10; ++y) {
      // Expected: the axis's projection at the row's mid-exposure time.
      const double t = cam.FrameOpenTime(frame) + rs * y / cam.height + 0.5 * cam.shutter_s;
      const double expected = cam.ProjectToPixel({v * (t - t_ref), 18, 1.5})->x();
      EXPECT_NEAR(expected, cam.cx + u * (t - t_ref), 1e-6);
      const double measured = RowCentroid(cov, y);
      // 2 × 2 sub-pixel samples: each edge's coverage is exact to 1/2 pixel,
      // so a row's centroid to about a quarter pixel.
      EXPECT_NEAR(measured, expected, 0.35) << "row " << y << " rs " << rs;
      EXPECT_NEAR(RowCentroid(aux.coverage, y), expected, 0.35) << "row " << y << " rs " << rs;
      ys.push_back(y);
      xs.push_back(measured);
    }
    // Least-squares slope × height = the total skew u · rolling_shutter_s.
    double my = 0, mx = 0;
    for (size_t i = 0; i < ys.size(); ++i) {
      my += ys[i];
      mx += xs[i];
    }
    my /= ys.size();
    mx /= ys.size();
    double sxy = 0, syy = 0;
    for (size_t i = 0; i < ys.size(); ++i) {
      sxy += (ys[i] - my) * (xs[i] - mx);
      syy += (ys[i] - my) * (ys[i] - my);
    }
    const double skew_px = sxy / syy * cam.height;
    const double expected_skew = u * rs;
    EXPECT_NEAR(skew_px, expected_skew, 0.3 + 0.01 * expected_skew) << "rs " << rs;
    RecordProperty("skew_px_rs" + std::to_string(rs),
                   std::to_string(skew_px) + " expected " + std::to_string(expected_skew));
    if (rs > 0) {
      EXPECT_GT(expected_skew, 20);
    }
  }
}

// With every effect absent or neutral, the bytes are those of a renderer
// without effects; another camera's effects do not leak.
TEST(CameraEffects, OffOrNeutralGivesTheSameBytes) {
  Camera cam = LevelCamera("plain");
  cam.rolling_shutter_s = 0.01;
  const double t = cam.FrameMidTime(2);
  const std::vector<MovingSphere> spheres = {StillBall({0.3, 14, 1.6}, 0.2, 0.8f, 1)};
  const std::vector<MovingBody> bodies = {MovingPole(5, t, 0.2, 9)};
  StadiumRenderer plain(StadiumOptions(), Exact(), 5);
  const cv::Mat expected = plain.RenderFrame(cam, 2, spheres, bodies);
  StadiumRenderer with(StadiumOptions(), Exact(), 5);
  with.SetCameraEffects("other", AllEffects());
  EXPECT_EQ(cv::norm(with.RenderFrame(cam, 2, spheres, bodies), expected, cv::NORM_INF), 0);
  CameraEffects neutral;
  SensorOptions s;
  s.noise = false;
  neutral.sensor = s;
  with.SetCameraEffects("plain", neutral);
  EXPECT_EQ(cv::norm(with.RenderFrame(cam, 2, spheres, bodies), expected, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(with.RenderFrameReference(cam, 2, spheres, bodies), expected, cv::NORM_INF),
            0);
  // A zero-amplitude jitter is the identity rotation: the same image.
  CameraEffects still;
  JitterOptions j;
  j.std_deg = Eigen::Vector3d::Zero();
  still.jitter = j;
  with.SetCameraEffects("plain", still);
  EXPECT_EQ(cv::norm(with.RenderFrame(cam, 2, spheres, bodies), expected, cv::NORM_INF), 0);
  with.SetCameraEffects("plain", CameraEffects{});
  EXPECT_EQ(cv::norm(with.RenderFrame(cam, 2, spheres, bodies), expected, cv::NORM_INF), 0);
}

// Jitter rotates the camera: a still ball appears where the jittered row
// camera projects it, not where the nominal camera does.
TEST(CameraEffects, JitterMovesTheImageByTheRowRotation) {
  StadiumRenderer renderer(NoMoverShadows(), RenderOptions(), 32);
  const Camera cam = LevelCamera("shaky");
  CameraEffects fx;
  JitterOptions j;
  j.std_deg = Eigen::Vector3d(0.4, 0.4, 0.2);
  j.correlation_time_s = 0.3;
  fx.jitter = j;
  const Eigen::Vector3d p(0.4, 18, 1.3);
  const std::vector<MovingSphere> ball = {StillBall(p, 0.15, 0.0f, 4)};
  const cv::Mat bg_nominal = renderer.RenderBackground(cam);
  renderer.SetCameraEffects(cam.name, fx);
  double largest_shift = 0;
  for (int frame : {0, 5, 10, 15}) {
    const int row = static_cast<int>(std::lround(cam.ProjectToPixel(p)->y()));
    const Camera rc = renderer.JitteredRowCamera(cam, frame, row);
    const Eigen::Vector2d expected = *rc.ProjectToPixel(p);
    // The frame's own background: the same frame without movers.
    const std::vector<MovingSphere> away;
    const cv::Mat cov = BlackCoverage(renderer.RenderFrame(cam, frame, ball),
                                      renderer.RenderFrame(cam, frame, away));
    double sw = 0, sx = 0, sy = 0;
    for (int y = 0; y < cov.rows; ++y)
      for (int x = 0; x < cov.cols; ++x) {
        const double w = cov.at<double>(y, x);
        sw += w;
        sx += w * x;
        sy += w * y;
      }
    ASSERT_GT(sw, 10);
    EXPECT_NEAR(sx / sw, expected.x(), 0.4) << "frame " << frame;
    EXPECT_NEAR(sy / sw, expected.y(), 0.4) << "frame " << frame;
    largest_shift = std::max(largest_shift, (expected - *cam.ProjectToPixel(p)).norm());
    // The nominal background differs: the whole view moved.
    EXPECT_GT(cv::norm(renderer.RenderFrame(cam, frame, away), bg_nominal, cv::NORM_L1), 1000);
  }
  EXPECT_GT(largest_shift, 1.0);
}

// The fast path still equals brute force byte for byte with every effect on
// (rolling shutter, distortion, jitter, noise, white balance, gamma).
TEST(CameraEffects, FastPathEqualsReferenceWithAllEffects) {
  StadiumRenderer renderer(StadiumOptions(), Exact(), 33);
  Camera cam = Camera::LookAt("all", {0.5, -12, 3}, {0, 18, 1.2}, 200, 120, 30);
  cam.fps = 250;
  cam.shutter_s = 1.0 / 500;
  cam.distortion = {-0.05, 0.01, 0, 0, 0};
  cam.rolling_shutter_s = 0.003;
  renderer.SetCameraEffects(cam.name, AllEffects());
  const int frame = 3;
  const double t = cam.FrameMidTime(frame);
  MovingSphere ball;
  ball.position_m = [t](double s) { return Eigen::Vector3d(0.1, 9.0 - 40 * (s - t), 1.3); };
  ball.instance_id = 1;
  const std::vector<MovingSphere> spheres = {ball};
  const std::vector<MovingBody> bodies = {MovingPole(3, t, 0.25, 9)};
  const cv::Mat fast = renderer.RenderFrame(cam, frame, spheres, bodies);
  const cv::Mat ref = renderer.RenderFrameReference(cam, frame, spheres, bodies);
  EXPECT_EQ(cv::norm(fast, ref, cv::NORM_INF), 0);
  // And noise is really on: the next frame's noise differs everywhere.
  StadiumRenderer quiet(StadiumOptions(), Exact(), 33);
  EXPECT_GT(cv::norm(fast, quiet.RenderFrame(cam, frame, spheres, bodies), cv::NORM_L1),
            cam.width * cam.height);
}

// The default jitter path resamples the cached background through each
// row's rotation instead of casting it again. Its oracle is a converged
// render (8 x 8 samples per pixel, cast through the jittered rows): the warp
// must be at least as close to it as brute force at the same 2 x 2 samples
// is. (Warp and brute force differ from each other by a few levels on a
// textured stadium at this size: both are 4-sample estimates of each
// pixel, taken at different points.) And the warped view sits where the
// converged one is, to a tenth of a pixel (the jitter moves it by pixels).
TEST(CameraEffects, WarpedJitterBackgroundIsAsAccurateAsBruteForce) {
  RenderOptions warp = Exact();
  warp.exact_jitter_background = false;
  RenderOptions converged_options = Exact();
  converged_options.spatial_samples_per_axis = 8;
  converged_options.time_samples = 1;  // a static scene: time samples change nothing
  StadiumRenderer renderer(StadiumOptions(), warp, 35);
  StadiumRenderer converged(StadiumOptions(), converged_options, 35);
  Camera cam = Camera::LookAt("warp", {0.5, -12, 3}, {0, 18, 1.2}, 240, 136, 40);
  cam.fps = 250;
  cam.shutter_s = 1.0 / 500;
  cam.distortion = {-0.05, 0.01, 0, 0, 0};
  cam.rolling_shutter_s = 0.003;
  CameraEffects fx;
  JitterOptions j;
  j.std_deg = Eigen::Vector3d(0.3, 0.2, 0.15);
  j.correlation_time_s = 0.05;
  fx.jitter = j;
  renderer.SetCameraEffects(cam.name, fx);
  converged.SetCameraEffects(cam.name, fx);
  auto mean_abs = [](const cv::Mat& a, const cv::Mat& b) {
    cv::Mat d;
    cv::absdiff(a, b, d);
    const cv::Scalar m = cv::mean(d);
    return (m[0] + m[1] + m[2]) / 3;
  };
  auto grey64 = [](const cv::Mat& bgr) {
    cv::Mat g, f;
    cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
    g.convertTo(f, CV_64F);
    return f;
  };
  const cv::Mat nominal = renderer.RenderBackground(cam);
  for (const int frame : {0, 4}) {
    const cv::Mat fast = renderer.RenderFrame(cam, frame, {}, {});
    const cv::Mat ref = renderer.RenderFrameReference(cam, frame, {}, {});
    const cv::Mat truth = converged.RenderFrame(cam, frame, {}, {});
    const double warp_error = mean_abs(fast, truth), brute_error = mean_abs(ref, truth);
    EXPECT_LE(warp_error, brute_error) << "frame " << frame;
    const cv::Point2d shift = cv::phaseCorrelate(grey64(truth), grey64(fast));
    EXPECT_LT(std::hypot(shift.x, shift.y), 0.1) << "frame " << frame;
    // The jitter really moved the view: the nominal background is off by pixels.
    const cv::Point2d moved = cv::phaseCorrelate(grey64(truth), grey64(nominal));
    EXPECT_GT(std::hypot(moved.x, moved.y), 0.5) << "frame " << frame;
    RecordProperty("warp_error_frame" + std::to_string(frame), std::to_string(warp_error));
    RecordProperty("brute_error_frame" + std::to_string(frame), std::to_string(brute_error));
  }
}

// Every output with every effect on is independent of the thread count:
// frames (fast and reference) and the aux EXR bytes.
TEST(CameraEffects, SameBytesForAnyThreadCountWithAllEffects) {
  Camera cam = LevelCamera("threads", 240, 136);
  cam.rolling_shutter_s = 0.02;
  const double t = cam.FrameMidTime(3);
  const std::vector<MovingSphere> spheres = {StillBall({0.2, 13, 1.4}, 0.1, 0.9f, 1)};
  const std::vector<MovingBody> bodies = {MovingPole(8, t, 0.2, 9)};
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("lego_effects_threads_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  cv::Mat frames[2], refs[2];
  std::string exr[2];
  for (int k = 0; k < 2; ++k) {
    StadiumRenderer renderer(StadiumOptions(), Exact(k + 1), 77);
    renderer.SetCameraEffects(cam.name, AllEffects());
    frames[k] = renderer.RenderFrame(cam, 3, spheres, bodies);
    refs[k] = renderer.RenderFrameReference(cam, 3, spheres, bodies);
    const std::string path = (dir / ("aux_" + std::to_string(k) + ".exr")).string();
    WriteAuxExr(path, renderer.RenderAux(cam, 3, spheres, bodies, 1), cam.name, 3);
    std::ifstream in(path, std::ios::binary);
    exr[k].assign(std::istreambuf_iterator<char>(in), {});
  }
  EXPECT_EQ(cv::norm(frames[0], frames[1], cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(refs[0], refs[1], cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(frames[0], refs[0], cv::NORM_INF), 0);
  EXPECT_GT(exr[0].size(), 1000u);
  EXPECT_EQ(exr[0], exr[1]);
  std::filesystem::remove_all(dir);
}

// Aux depth oracle: over the outfield grass (the plane z = 0) the depth of
// each pixel is the analytic distance along its ray to the plane,
// -C_z / d_z; the file read back through OpenImageIO holds the same values.
// With jitter, the ray is the jittered row camera's.
TEST(AuxBuffers, DepthOfGroundPixelsIsTheRayPlaneDistance) {
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 34);
  Camera cam = Camera::LookAt("aux", {5, 30, 25}, {0, 80, 0}, 200, 120, 50);
  cam.fps = 60;
  cam.shutter_s = 0.002;
  cam.distortion = {-0.08, 0.01, 0, 0, 0};
  const std::vector<MovingSphere> spheres = {StillBall({0, 70, 1.0}, 1.0, 0.9f, 1)};
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("lego_aux_depth_test_" + std::to_string(::getpid()) + ".exr");
  for (bool jitter : {false, true}) {
    if (jitter) {
      CameraEffects fx;
      fx.jitter = AllEffects().jitter;
      renderer.SetCameraEffects(cam.name, fx);
    }
    const AuxFrame aux = renderer.RenderAux(cam, 2, spheres, {}, 1);
    WriteAuxExr(path.string(), aux, cam.name, 2);
    const AuxFrame back = ReadAuxExr(path.string());
    ASSERT_EQ(back.depth_m.size(), aux.depth_m.size());
    EXPECT_EQ(cv::norm(back.instance_id, aux.instance_id, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(back.coverage, aux.coverage, cv::NORM_INF), 0);
    int ground = 0, ball = 0;
    double max_err = 0;
    for (int y = 0; y < cam.height; ++y) {
      const Camera rc = renderer.JitteredRowCamera(cam, 2, y);
      for (int x = 0; x < cam.width; ++x) {
        const float d = back.depth_m.at<float>(y, x);
        EXPECT_EQ(d, aux.depth_m.at<float>(y, x));
        if (aux.instance_id.at<int>(y, x) == 1) {
          ++ball;
          continue;
        }
        const Ray3d ray = rc.RayThroughPixel(Eigen::Vector2d(x, y));
        if (ray.direction.z() >= -1e-6) continue;
        const double t = -ray.origin.z() / ray.direction.z();
        const Eigen::Vector3d p = ray.origin + t * ray.direction;
        // Fair-territory outfield grass, short of the warning track.
        const double r = std::hypot(p.x(), p.y());
        if (r < 45 || r > 95 || std::abs(p.x()) > p.y() - 5) continue;
        if (std::hypot(p.x(), p.y() - 70) < 1.5) continue;  // the ball's neighbourhood
        ++ground;
        max_err = std::max(max_err, std::abs(d - t));
        EXPECT_NEAR(d, t, 1e-4 * t + 0.011) << x << "," << y;
      }
    }
    EXPECT_GT(ground, cam.width * cam.height / 4);
    EXPECT_GT(ball, 10);
    RecordProperty(jitter ? "max_error_jitter_m" : "max_error_m", std::to_string(max_err));
    // Coverage of a still ball integrates to its disc area (within a pixel ring).
    const double cov_sum = cv::sum(aux.coverage)[0];
    EXPECT_NEAR(cov_sum, ball, 0.1 * ball + 5);
  }
  std::filesystem::remove(path);
  EXPECT_THROW(ReadAuxExr(path.string()), InputError);
}

TEST(AuxBuffers, InstanceIdsMatchRenderInstanceIds) {
  StadiumRenderer renderer(StadiumOptions(), RenderOptions(), 35);
  const Camera cam = LevelCamera("ids");
  const double t = cam.FrameMidTime(1);
  const std::vector<MovingSphere> spheres = {StillBall({0.5, 15, 1.4}, 0.2, 0.9f, 1)};
  const std::vector<MovingBody> bodies = {MovingPole(2, t, 0.2, 12)};
  const AuxFrame aux = renderer.RenderAux(cam, 1, spheres, bodies, 1);
  const cv::Mat ids = renderer.RenderInstanceIds(cam, 1, spheres, bodies);
  EXPECT_EQ(cv::norm(aux.instance_id, ids, cv::NORM_INF), 0);
  EXPECT_GT(cv::countNonZero(ids == 12), 100);
  // Where the pole is in front, the depth is about its distance (10 m, minus the radius).
  const int cx = static_cast<int>(std::lround(cam.ProjectToPixel({0, 18, 1.5})->x()));
  EXPECT_NEAR(aux.depth_m.at<float>(90, cx), 10.0 - 0.2, 0.05);
}

// Calibration error: deterministic per (seed, block), zero error is the
// identity, and over many blocks the errors have the given spread.
TEST(CalibrationError, PerturbsKAndPoseWithTheGivenSpread) {
  const Camera cam = LevelCamera("cal", 960, 540);
  CalibrationError e;
  EXPECT_TRUE(e.IsZero());
  const Camera same = PerturbCalibration(cam, e, 1);
  EXPECT_EQ(same.fx, cam.fx);
  EXPECT_TRUE(same.cam_from_world.rotation.coeffs() == cam.cam_from_world.rotation.coeffs());
  e.focal_px = 8;
  e.principal_point_px = 3;
  e.rotation_deg = 0.1;
  e.translation_m = 0.05;
  const int n = 4000;
  double sf = 0, scx = 0, srot = 0, spos = 0;
  for (int i = 0; i < n; ++i) {
    Camera c = cam;
    c.name = "cal" + std::to_string(i);
    const Camera p = PerturbCalibration(c, e, 3);
    sf += (p.fx - c.fx) * (p.fx - c.fx);
    scx += (p.cx - c.cx) * (p.cx - c.cx);
    EXPECT_NEAR(p.fy / p.fx, c.fy / c.fx, 1e-12);
    const double angle = p.cam_from_world.rotation.angularDistance(c.cam_from_world.rotation);
    srot += angle * angle;  // χ² with 3 dof times σ²
    spos += (p.CenterInWorld() - c.CenterInWorld()).squaredNorm();
  }
  auto near_std = [n](double sum_sq, int dof, double sigma) {
    const double est = std::sqrt(sum_sq / (n * dof));
    EXPECT_NEAR(est, sigma, 4 * sigma / std::sqrt(2.0 * n * dof));
  };
  near_std(sf, 1, 8);
  near_std(scx, 1, 3);
  near_std(srot, 3, 0.1 * kPi / 180);
  near_std(spos, 3, 0.05);
  const Camera a = PerturbCalibration(cam, e, 3), b = PerturbCalibration(cam, e, 3);
  EXPECT_EQ(a.fx, b.fx);
  EXPECT_EQ(a.cam_from_world.translation, b.cam_from_world.translation);
  EXPECT_NE(PerturbCalibration(cam, e, 4).fx, a.fx);
  e.rotation_deg = -1;
  EXPECT_THROW(PerturbCalibration(cam, e, 3), InputError);
}

// The clock error is uniform in +-clock_offset_frames frames of the block
// (variance w^2 / 3), drawn after the geometric errors (which do not move),
// and clock_offset_known passes through to cameras.json's view.
TEST(CalibrationError, ClockErrorIsUniformInTheGivenFramesAndMarksTheClockUnknown) {
  Camera cam = LevelCamera("clock", 960, 540);
  cam.fps = 120;
  cam.clock_offset_s = 0.004;
  CalibrationError geometric;
  geometric.focal_px = 5;
  CalibrationError e = geometric;
  e.clock_offset_frames = 2;
  e.clock_offset_known = false;
  EXPECT_FALSE(e.IsZero());
  const int n = 4000;
  double sum = 0, sum_sq = 0, lo = 0, hi = 0;
  for (int i = 0; i < n; ++i) {
    Camera c = cam;
    c.name = "clock" + std::to_string(i);
    const Camera p = PerturbCalibration(c, e, 5);
    EXPECT_FALSE(p.clock_offset_known);
    EXPECT_EQ(p.fx, PerturbCalibration(c, geometric, 5).fx);
    const double frames = (p.clock_offset_s - c.clock_offset_s) * c.fps;
    ASSERT_LE(std::abs(frames), 2.0);
    sum += frames;
    sum_sq += frames * frames;
    lo = std::min(lo, frames);
    hi = std::max(hi, frames);
  }
  EXPECT_NEAR(sum / n, 0.0, 4 * std::sqrt(4.0 / 3 / n));
  EXPECT_NEAR(sum_sq / n, 4.0 / 3, 0.1);  // w^2 / 3 for w = 2
  EXPECT_LT(lo, -1.95);
  EXPECT_GT(hi, 1.95);
  CalibrationError only_unknown;
  only_unknown.clock_offset_known = false;
  const Camera p = PerturbCalibration(cam, only_unknown, 5);
  EXPECT_FALSE(p.clock_offset_known);
  EXPECT_EQ(p.clock_offset_s, cam.clock_offset_s);
}

}  // namespace
}  // namespace lego
