// Shadows, texture, lighting presets and the crowd of the stadium renderer,
// against analytic oracles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

#include "sim/people/crowd.h"
#include "sim/render/renderer.h"
#include "sim/scene/stadium_geometry.h"
#include "tests/support/render_test_support.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

using test::ExactTimeSampling;

int Srgb8(double linear) {
  const double v = std::clamp(linear, 0.0, 1.0);
  const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
  return static_cast<int>(std::lround(s * 255));
}

Camera SmallCamera(const std::string& name, const Eigen::Vector3d& pos, const Eigen::Vector3d& at,
                   double hfov_deg, int w = 160, int h = 90) {
  Camera c = Camera::LookAt(name, pos, at, w, h, hfov_deg);
  c.fps = 30;
  c.shutter_s = 0.004;
  return c;
}

// Albedo of the topmost upward-facing triangle under (x, y) and whether the
// albedo is the same within 0.3 m around it (brute force over the mesh).
bool FlatAlbedoAround(const StadiumMesh& mesh, double x, double y, Eigen::Vector3f* albedo) {
  // Ground layers only (below 0.5 m).
  auto top = [&](double px, double py) { return test::TopTriangleAt(mesh, px, py, 0.5); };
  const int t = top(x, y);
  if (t < 0) return false;
  *albedo = mesh.albedo[t];
  for (double dx : {-0.3, 0.3}) {
    for (double dy : {-0.3, 0.3}) {
      const int o = top(x + dx, y + dy);
      if (o < 0 || mesh.albedo[o] != *albedo) return false;
    }
  }
  return true;
}

cv::Vec3b PixelAt(const cv::Mat& img, const Camera& cam, const Eigen::Vector3d& p) {
  const auto px = cam.ProjectToPixel(p);
  EXPECT_TRUE(px && cam.InImage(*px));
  if (!px || !cam.InImage(*px)) return cv::Vec3b(0, 0, 0);
  return img.at<cv::Vec3b>(static_cast<int>(std::lround(px->y())),
                           static_cast<int>(std::lround(px->x())));
}

// The sun (azimuth 135°, elevation 50°) shines from beyond the first-base side
// wall, straight across it (the wall runs along +45°): a ground point 1 m
// inside the 3 m wall sees the sun through the wall (its ray is 1.19 m high
// there), one 6 m inside passes 7.2 m above the wall and rises faster (50°)
// than the stands (33°). The shaded point is darker by exactly the sun term
// albedo/π · E_sun · sin 50°; the open one has it; without shadow rays both have it.
TEST(StadiumLighting, WallShadowRemovesExactlyTheSunTerm) {
  StadiumOptions so;
  so.texture_contrast = 0;  // flat albedos for the oracle
  const Eigen::Vector2d u1 = Eigen::Vector2d(1, 1).normalized();
  const Eigen::Vector2d n1 = Eigen::Vector2d(1, -1).normalized();  // outward, first-base side
  auto ground = [&](double along, double out) {
    const Eigen::Vector2d p = along * u1 + out * n1;
    return Eigen::Vector3d(p.x(), p.y(), 0.0);
  };
  const Eigen::Vector3d sun = SunDirection(so);
  ASSERT_NEAR(sun.head<2>().normalized().dot(n1), 1.0, 1e-9);  // the geometry above
  const Camera cam =
      SmallCamera("shadow", ground(40, 4) + Eigen::Vector3d(0, 0, 9), ground(40, 15), 70);
  const double e_sun = so.sun_irradiance * std::sin(so.sun_elevation_deg * kPi / 180);
  int checked = 0;
  for (double along : {37.0, 39.0, 41.0, 43.0}) {
    const Eigen::Vector3d shade = ground(along, 17.0), open = ground(along, 12.0);
    Eigen::Vector3f a_shade, a_open;
    if (!FlatAlbedoAround(BuildStadiumMesh(so), shade.x(), shade.y(), &a_shade)) continue;
    if (!FlatAlbedoAround(BuildStadiumMesh(so), open.x(), open.y(), &a_open)) continue;
    for (bool shadows : {true, false}) {
      StadiumOptions o = so;
      o.sun_shadows = shadows;
      StadiumRenderer renderer(o, RenderOptions(), 5);
      const cv::Mat img = renderer.RenderBackground(cam);
      const cv::Vec3b got_shade = PixelAt(img, cam, shade), got_open = PixelAt(img, cam, open);
      for (int c = 0; c < 3; ++c) {
        const double sky_shade = a_shade[2 - c] / kPi * so.sky_irradiance;
        const double sun_shade = a_shade[2 - c] / kPi * e_sun;
        EXPECT_NEAR(got_shade[c], Srgb8(sky_shade + (shadows ? 0.0 : sun_shade)), 1)
            << along << " channel " << c << " shadows " << shadows;
        EXPECT_NEAR(got_open[c], Srgb8(a_open[2 - c] / kPi * (so.sky_irradiance + e_sun)), 1)
            << along << " channel " << c;
      }
    }
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

// Night: no sun, the floodlight (sky) term alone on the ground, a near-black
// sky; day: sun plus sky. The same ground point's radiance ratio is the ratio
// of the irradiances, and the night sky is darker than the day sky by far.
TEST(StadiumLighting, DayAndNightPresets) {
  StadiumOptions day, night;
  day.texture_contrast = night.texture_contrast = 0;
  ApplyLightingPreset(Lighting::kDay, &day);
  ApplyLightingPreset(Lighting::kNight, &night);
  EXPECT_EQ(night.sun_irradiance, 0);
  EXPECT_GT(night.sky_irradiance, day.sky_irradiance);
  const Eigen::Vector3d p(12, 40, 0);  // outfield grass, far from walls and shadows
  Eigen::Vector3f albedo;
  ASSERT_TRUE(FlatAlbedoAround(BuildStadiumMesh(day), p.x(), p.y(), &albedo));
  const Camera cam = SmallCamera("dn", {12, 25, 6}, p, 40);
  const double e_day =
      day.sun_irradiance * std::sin(day.sun_elevation_deg * kPi / 180) + day.sky_irradiance;
  const double e_night = night.sky_irradiance;
  const cv::Mat img_day = StadiumRenderer(day, RenderOptions(), 1).RenderBackground(cam);
  const cv::Mat img_night = StadiumRenderer(night, RenderOptions(), 1).RenderBackground(cam);
  const cv::Vec3b d = PixelAt(img_day, cam, p), n = PixelAt(img_night, cam, p);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(d[c], Srgb8(albedo[2 - c] / kPi * e_day), 1);
    EXPECT_NEAR(n[c], Srgb8(albedo[2 - c] / kPi * e_night), 1);
    EXPECT_LT(n[c], d[c]);  // e_night = 1.5 < e_day = 2.69
  }
  const Eigen::Vector3d up(0, 0, 1), horizon = Eigen::Vector3d(0, 1, 0.02).normalized();
  for (const Eigen::Vector3d& dir : {up, horizon}) {
    const Eigen::Vector3f sd = SkyRadiance(dir, day), sn = SkyRadiance(dir, night);
    EXPECT_LT(sn.maxCoeff(), 0.05f);
    EXPECT_GT(sd.minCoeff(), 0.1f);
  }
}

// A still ball of 0.5 m radius 2 m above open grass casts its shadow where
// the sun ray through its centre meets the ground: there the grass has the
// sky term alone; 1.5 m beside the shadow it keeps the sun; the fast path
// equals the reference; without mover shadows the ground is the background.
TEST(StadiumLighting, MoverShadowOnTheGround) {
  StadiumOptions so;
  so.texture_contrast = 0;
  const Eigen::Vector3d sun = SunDirection(so);
  const Eigen::Vector3d centre(14, 44, 2.0);
  const Eigen::Vector3d shade = centre - sun * (centre.z() / sun.z());
  const Eigen::Vector3d beside = shade + 1.5 * Eigen::Vector3d(sun.y(), -sun.x(), 0).normalized();
  Eigen::Vector3f a_shade, a_beside;
  ASSERT_TRUE(FlatAlbedoAround(BuildStadiumMesh(so), shade.x(), shade.y(), &a_shade));
  ASSERT_TRUE(FlatAlbedoAround(BuildStadiumMesh(so), beside.x(), beside.y(), &a_beside));
  const Camera cam = SmallCamera("shadow_ball", shade + Eigen::Vector3d(-3, -9, 5), shade, 50);
  MovingSphere ball;
  ball.position_m = [centre](double) { return centre; };
  ball.radius_m = 0.5;
  StadiumRenderer renderer(so, ExactTimeSampling(), 9);
  const cv::Mat frame = renderer.RenderFrame(cam, 1, {ball});
  const double e_sun = so.sun_irradiance * sun.z();
  const cv::Vec3b got_shade = PixelAt(frame, cam, shade), got_beside = PixelAt(frame, cam, beside);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(got_shade[c], Srgb8(a_shade[2 - c] / kPi * so.sky_irradiance), 1) << c;
    EXPECT_NEAR(got_beside[c], Srgb8(a_beside[2 - c] / kPi * (so.sky_irradiance + e_sun)), 1) << c;
  }
  EXPECT_EQ(cv::norm(frame, renderer.RenderFrameReference(cam, 1, {ball}), cv::NORM_INF), 0);
  // A swinging capsule (a bat-like body) through a distorting rolling-shutter
  // lens: its blurred shadow too is the same in both paths, and it changes
  // the ground beyond the capsule's own box.
  Camera lens = cam;
  lens.distortion = {-0.08, 0.02, 0, 0, 0};
  lens.rolling_shutter_s = 0.01;
  lens.shutter_s = 0.008;
  MovingBody bat;
  bat.segments_at = [centre](double t) {
    const double a = 40.0 * t;
    const Eigen::Vector3d pivot = centre + Eigen::Vector3d(0, 0, -0.8);
    return std::vector<CapsuleSegment>{
        {pivot, pivot + 0.9 * Eigen::Vector3d(std::cos(a), std::sin(a), 0.2), 0.03, 0.05}};
  };
  const cv::Mat swing = renderer.RenderFrame(lens, 3, {}, {bat});
  EXPECT_EQ(cv::norm(swing, renderer.RenderFrameReference(lens, 3, {}, {bat}), cv::NORM_INF), 0);
  StadiumOptions off = so;
  off.mover_shadows = false;
  {
    StadiumRenderer plain(off, RenderOptions(), 9);
    const cv::Mat own = plain.RenderFrame(lens, 3, {}, {bat});
    cv::Mat d;
    cv::absdiff(swing, own, d);
    cv::Mat gray;
    cv::transform(d, gray, cv::Matx13f(1, 1, 1));
    // The shadow darkens pixels outside the capsule's own boxes.
    cv::Mat outside(lens.height, lens.width, CV_8U, cv::Scalar(255));
    for (const cv::Rect& r : plain.MoverBoxes(lens, 3, {}, {bat})) outside(r).setTo(0);
    EXPECT_GT(cv::countNonZero((gray > 10) & outside), 5);
    // And nothing changes outside the shadowing renderer's boxes.
    cv::Mat rest(lens.height, lens.width, CV_8U, cv::Scalar(255));
    for (const cv::Rect& r : renderer.MoverBoxes(lens, 3, {}, {bat})) rest(r).setTo(0);
    cv::Mat bg_diff;
    cv::absdiff(swing, renderer.RenderBackground(lens), bg_diff);
    cv::transform(bg_diff, gray, cv::Matx13f(1, 1, 1));
    EXPECT_EQ(cv::countNonZero(gray & rest), 0);
  }
  StadiumRenderer no_shadows(off, RenderOptions(), 9);
  const cv::Vec3b bg_shade = PixelAt(no_shadows.RenderFrame(cam, 1, {ball}), cam, shade);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(bg_shade[c], Srgb8(a_shade[2 - c] / kPi * (so.sky_irradiance + e_sun)), 1) << c;
  }
}

// The texture multiplies the albedo by a bounded, continuous, deterministic
// factor on grass and dirt only; texture_contrast 0 switches it off.
TEST(StadiumLighting, TextureIsBoundedContinuousAndVaries) {
  const StadiumOptions so;
  for (SurfaceKind kind : {SurfaceKind::kGrass, SurfaceKind::kDirt}) {
    double sum = 0, sum2 = 0, max_step = 0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p(0.37 * i, 11.0 + 0.013 * i, 0);
      const double f = TextureFactor(kind, p, so);
      EXPECT_GE(f, 1 - 0.3);
      EXPECT_LE(f, 1 + 0.3);
      EXPECT_EQ(f, TextureFactor(kind, p, so));
      sum += f;
      sum2 += f * f;
      max_step = std::max(max_step,
                          std::abs(TextureFactor(kind, p + Eigen::Vector3d(1e-4, 0, 0), so) - f));
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(mean, 1.0, 0.02);
    EXPECT_GT(sd, 0.03);
    EXPECT_LT(max_step, 0.01);  // value noise is continuous: 0.1 mm moves it little
  }
  StadiumOptions flat;
  flat.texture_contrast = 0;
  EXPECT_EQ(TextureFactor(SurfaceKind::kGrass, {3, 4, 0}, flat), 1.0);
  EXPECT_EQ(TextureFactor(SurfaceKind::kWall, {3, 4, 0}, so), 1.0);
}

// The seats: moving spectators are exactly min(count, occupied), favour the
// stands behind home, and their seats hold no static spectator (each static
// one is two 10-triangle boxes).
TEST(Crowd, SeatsAndStaticSpectators) {
  StadiumOptions so;
  so.moving_spectators = 150;
  const std::vector<SpectatorSeat> seats = StadiumSeats(so);
  int occupied = 0, moving = 0, behind = 0, behind_moving = 0;
  for (const SpectatorSeat& s : seats) {
    occupied += s.occupied;
    moving += s.moving;
    behind += s.behind_home;
    behind_moving += s.moving && s.behind_home;
    if (s.moving) {
      EXPECT_TRUE(s.occupied);
    }
    EXPECT_NEAR(s.toward_field.norm(), 1, 1e-9);
    EXPECT_NEAR(s.toward_field.dot(s.along_row), 0, 1e-9);
  }
  EXPECT_GT(seats.size(), 10000u);
  EXPECT_NEAR(static_cast<double>(occupied) / seats.size(), so.crowd_occupancy, 0.02);
  EXPECT_EQ(moving, 150);
  // Behind home is a small share of the seats but a large one of the movers.
  EXPECT_GT(static_cast<double>(behind_moving) / moving,
            3.0 * static_cast<double>(behind) / seats.size());
  const StadiumMesh mesh = BuildStadiumMesh(so);
  const int spectator_tris =
      static_cast<int>(std::count(mesh.kind.begin(), mesh.kind.end(), SurfaceKind::kSpectator));
  EXPECT_EQ(spectator_tris, 20 * (occupied - moving));
  StadiumOptions none = so;
  none.stands = false;
  EXPECT_TRUE(StadiumSeats(none).empty());
}

// Moving spectators move, by at most kMaxPointSpeedMps, the same way for the
// same seed and differently for another.
TEST(Crowd, MotionIsBoundedAndDeterministic) {
  StadiumOptions so;
  so.moving_spectators = 80;
  const std::vector<MovingSpectator> a = MovingSpectators(so, 7), b = MovingSpectators(so, 7),
                                     c = MovingSpectators(so, 8);
  ASSERT_EQ(a.size(), 80u);
  ASSERT_EQ(c.size(), 80u);
  const double dt = 1.0 / 240;
  double max_speed = 0, differs = 0;
  int moved = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    for (double t = 0; t < 2.0; t += 0.05) {
      const auto s0 = a[i].SegmentsAt(t), s1 = a[i].SegmentsAt(t + dt), sb = b[i].SegmentsAt(t),
                 sc = c[i].SegmentsAt(t);
      ASSERT_EQ(s0.size(), 4u);
      bool any = false;
      for (size_t k = 0; k < s0.size(); ++k) {
        EXPECT_EQ(s0[k].a, sb[k].a);
        EXPECT_EQ(s0[k].b, sb[k].b);
        const double v = std::max((s1[k].a - s0[k].a).norm(), (s1[k].b - s0[k].b).norm()) / dt;
        max_speed = std::max(max_speed, v);
        any = any || v > 0.01;
        differs = std::max(differs, (s0[k].b - sc[k].b).norm());
        // The spectator stays in his seat: within 1.3 m of the hips.
        EXPECT_LT((s0[k].b - a[i].seat.hip_m).norm(), 1.3);
      }
      moved += any;
    }
  }
  EXPECT_LE(max_speed, MovingSpectator::kMaxPointSpeedMps);
  EXPECT_GT(max_speed, 0.5);  // some hands really move
  EXPECT_GT(moved, 0.9 * 80 * 40);
  EXPECT_GT(differs, 0.01);
}

// Rendered: a camera on the field looking at the stands behind home sees
// moving spectators; their pixels change between frames, pixels away from
// them keep the background exactly, and the fast path equals the reference.
TEST(Crowd, MovingSpectatorsChangePixelsBetweenFrames) {
  StadiumOptions so;
  so.moving_spectators = 300;
  StadiumRenderer renderer(so, ExactTimeSampling(), 3);
  Camera cam = SmallCamera("stands", {0, 8, 4}, {0, -20, 6}, 60, 320, 180);
  cam.fps = 30;
  cam.shutter_s = 1.0 / 120;
  const std::vector<MovingSpectator> in_view = SpectatorsInView(MovingSpectators(so, 3), cam);
  ASSERT_GT(in_view.size(), 20u);
  EXPECT_LT(in_view.size(), 300u);
  const std::vector<MovingBody> bodies = {CrowdBody(in_view, 4)};
  const cv::Mat bg = renderer.RenderBackground(cam);
  const cv::Mat f0 = renderer.RenderFrame(cam, 0, {}, bodies);
  const cv::Mat f3 = renderer.RenderFrame(cam, 3, {}, bodies);
  cv::Mat d;
  cv::absdiff(f0, f3, d);
  cv::Mat gray;
  cv::transform(d, gray, cv::Matx13f(1, 1, 1));
  EXPECT_GT(cv::countNonZero(gray > 6), 30);
  // Outside the mover boxes the frame is the background.
  cv::Mat mask(cam.height, cam.width, CV_8U, cv::Scalar(255));
  for (const cv::Rect& r : renderer.MoverBoxes(cam, 0, {}, bodies)) mask(r).setTo(0);
  cv::Mat outside;
  cv::absdiff(f0, bg, outside);
  cv::transform(outside, gray, cv::Matx13f(1, 1, 1));
  EXPECT_EQ(cv::countNonZero(gray & mask), 0);
  EXPECT_EQ(cv::norm(f0, renderer.RenderFrameReference(cam, 0, {}, bodies), cv::NORM_INF), 0);
}

}  // namespace
}  // namespace lego
