#include "sim/truth/truth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "sim/physics/air_density.h"
#include "sim/physics/pitch_launch.h"
#include "sim/scene/scene.h"
#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

// One block of 320x180 at 60 fps, 1/250 s shutter, its clock 3.7 ms late;
// release at 0.2137 s; 0.8 s of scene.
constexpr double kFps = 60.0;
constexpr double kShutter = 0.004;
constexpr double kOffset = 0.0037;
constexpr double kRelease = 0.2137;
constexpr double kReleaseMph = 92.0;

nlohmann::json SmallSceneDoc() {
  return nlohmann::json::parse(R"({
    "format": "legotracker.scene/1",
    "seed": 7,
    "duration_s": 0.8,
    "pitch": {"type": "FF", "release_time_s": 0.2137, "release_m": [-0.5, 16.7, 1.8],
              "release_speed_mph": 92.0, "spin_rpm": 2200, "spin_tilt_deg": -10,
              "spin_efficiency": 0.9,
              "plate_target_m": [0.1, 0.75]},
    "blocks": [{"name": "behind_home", "position_m": [0.8, -6.0, 2.5],
                "look_at_m": [0.0, 9.0, 1.3], "width_px": 320, "height_px": 180,
                "hfov_deg": 35, "distortion": [-0.05, 0.01, 0, 0, 0],
                "fps": 60, "shutter_s": 0.004, "clock_offset_s": 0.0037}]
  })");
}

struct Fixture {
  Scene scene;
  BallFlight flight;
  Truth truth;
};

const Fixture& Simulated() {
  static const Fixture* fixture = [] {
    Scene scene = ParseScene(SmallSceneDoc(), "small.json");
    BallFlight flight = SimulatePitch(scene.pitch, AirDensityKgPerM3(scene.weather), scene.flight);
    Truth truth = ComputeTruth(scene, Play(scene));
    return new Fixture{std::move(scene), std::move(flight), std::move(truth)};
  }();
  return *fixture;
}

// First time in [lo, hi] where f changes sign, by bisection (f(lo) > 0 > f(hi)).
double Bisect(const std::function<double(double)>& f, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Scene time at which the simulated ball passes y (moving toward -y).
double TimeAtYByBisection(const BallFlight& flight, double y) {
  return Bisect([&](double t) { return flight.PositionAt(t).y() - y; }, kRelease, flight.EndTime());
}

TEST(Truth, FrameCountAndReleaseFrameHandWorked) {
  const Fixture& p = Simulated();
  ASSERT_EQ(p.truth.blocks.size(), 1u);
  const BlockTruth& b = p.truth.blocks[0];
  EXPECT_EQ(b.name, "behind_home");
  // Frame i closes at 0.0037 + i/60 + 0.004 <= 0.8: i <= 47.538, frames 0..47.
  EXPECT_EQ(b.frame_count, 48);
  ASSERT_EQ(b.frames.size(), 48u);
  // floor((0.2137 - 0.0037) * 60) = floor(12.6) = 12.
  EXPECT_EQ(b.release_frame, 12);
  EXPECT_EQ(b.release_frame, static_cast<int>(std::floor((kRelease - kOffset) * kFps)));
  EXPECT_EQ(p.truth.release_time_s, kRelease);
  EXPECT_EQ(p.truth.seed, 7u);
  EXPECT_EQ(p.truth.pitch_type, "FF");
  // The flight starts at the release point with exactly the release speed.
  EXPECT_NEAR((p.truth.release_m - Eigen::Vector3d(-0.5, 16.7, 1.8)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p.truth.release_speed_m_s, kReleaseMph * 0.44704, 1e-9);
}

TEST(Truth, PlateCrossingFrameMatchesBisectedCrossing) {
  const Fixture& p = Simulated();
  const double t_plate = TimeAtYByBisection(p.flight, 0.4318);
  EXPECT_NEAR(p.truth.plate_crossing_time_s, t_plate, 1e-8);
  EXPECT_EQ(p.truth.blocks[0].plate_crossing_frame,
            static_cast<int>(std::floor((t_plate - kOffset) * kFps)));
  // And the ball is where the scene aimed it.
  const Eigen::Vector3d at_plate = p.flight.PositionAt(t_plate);
  EXPECT_NEAR(at_plate.x(), 0.1, 1e-5);
  EXPECT_NEAR(at_plate.z(), 0.75, 1e-5);
}

TEST(Truth, StreakEndsAreProjectionsAtExposureOpenAndClose) {
  const Fixture& p = Simulated();
  const Camera& cam = p.scene.blocks[0];
  const BlockTruth& b = p.truth.blocks[0];
  for (int i : {0, 13, 20, 27, 33}) {
    SCOPED_TRACE("frame " + std::to_string(i));
    const BallFrameTruth& f = b.frames[i].ball;
    EXPECT_EQ(f.frame, i);
    // No rolling shutter: every row opens at offset + i/fps.
    const double open = kOffset + i / kFps;
    const double close = open + kShutter;
    const double mid = open + 0.5 * kShutter;
    EXPECT_NEAR(f.time_mid_s, mid, 1e-12);
    const auto start = cam.ProjectToPixel(p.flight.PositionAt(open));
    const auto end = cam.ProjectToPixel(p.flight.PositionAt(close));
    const auto centre = cam.ProjectToPixel(p.flight.PositionAt(mid));
    ASSERT_TRUE(start && end && centre);
    ASSERT_TRUE(f.in_front);
    EXPECT_NEAR((f.streak_start_px - *start).norm(), 0.0, 1e-9);
    EXPECT_NEAR((f.streak_end_px - *end).norm(), 0.0, 1e-9);
    EXPECT_NEAR((f.pixel - *centre).norm(), 0.0, 1e-9);
    EXPECT_NEAR((f.position_m - p.flight.PositionAt(mid)).norm(), 0.0, 1e-12);
    // Radius: the ball's radius over its depth, times the focal length.
    const double depth = (cam.cam_from_world * p.flight.PositionAt(mid)).z();
    EXPECT_NEAR(f.radius_px, cam.fx * p.scene.flight.ball_radius_m / depth, 1e-9);
  }
  // Before release the ball is held: a zero-length streak at the release point.
  const BallFrameTruth& held = b.frames[3].ball;
  EXPECT_NEAR((held.streak_start_px - held.streak_end_px).norm(), 0.0, 1e-12);
  EXPECT_NEAR((held.position_m - p.truth.release_m).norm(), 0.0, 1e-12);
  // In flight the streak is long: the ball covers ~0.16 m in 4 ms.
  EXPECT_GT((b.frames[20].ball.streak_end_px - b.frames[20].ball.streak_start_px).norm(), 0.5);
  // From behind home, looking toward the mound, the ball 5 m out of the hand
  // is well inside the 35 deg field of view.
  EXPECT_TRUE(b.frames[20].ball.in_image);
}

TEST(Truth, InFlightOnlyWhenTheWholeExposureIsBetweenReleaseAndCatch) {
  const Fixture& p = Simulated();
  const double catch_time = p.flight.EndTime();
  EXPECT_EQ(p.truth.catch_time_s, catch_time);
  for (const FrameTruth& fr : p.truth.blocks[0].frames) {
    const BallFrameTruth& f = fr.ball;
    const double open = kOffset + f.frame / kFps;
    const double close = open + kShutter;
    const bool expected = open >= kRelease && close <= catch_time;
    EXPECT_EQ(f.in_flight, expected) << "frame " << f.frame;
  }
  // By hand: frame 12 opens at 0.2037 s < 0.2137 s, frame 13 at 0.2204 s.
  EXPECT_FALSE(p.truth.blocks[0].frames[12].ball.in_flight);
  EXPECT_TRUE(p.truth.blocks[0].frames[13].ball.in_flight);
  for (int i = 0; i <= 12; ++i) EXPECT_FALSE(p.truth.blocks[0].frames[i].ball.in_flight) << i;
}

// Where a nominal pixel moves when the camera turns by `cam2_from_cam`
// about its centre: undistort, turn the ray, distort again.
Eigen::Vector2d TurnedPixel(const Camera& cam, const Eigen::Quaterniond& cam2_from_cam,
                            const Eigen::Vector2d& px) {
  const Eigen::Vector2d n = cam.Undistort({(px.x() - cam.cx) / cam.fx, (px.y() - cam.cy) / cam.fy});
  const Eigen::Vector3d r = cam2_from_cam * Eigen::Vector3d(n.x(), n.y(), 1.0);
  const Eigen::Vector2d d = cam.Distort(r.head<2>() / r.z());
  return {cam.fx * d.x() + cam.cx, cam.fy * d.y() + cam.cy};
}

// With row cameras (jitter), truth pixels are where the points are imaged:
// here the rows below `split` are turned by 0.3 deg of pan, those above are
// not, so a pixel in the lower part moves as the turned ray says and one in
// the upper part stays.
TEST(Truth, PixelsFollowTheRowCameras) {
  const Fixture& p = Simulated();
  const Camera& cam = p.scene.blocks[0];
  const int split = cam.height / 2;
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.3 * kPi / 180, Eigen::Vector3d::UnitY()));
  const RowCamerasFn rows = [&](const Camera& c, int) {
    std::vector<Camera> out(c.height, c);
    for (int y = split; y < c.height; ++y) {
      out[y].cam_from_world.rotation = turn * c.cam_from_world.rotation;
      out[y].cam_from_world.translation = turn * c.cam_from_world.translation;
    }
    return out;
  };
  const Truth jittered = ComputeTruth(p.scene, Play(p.scene), {}, rows);
  int moved = 0, kept = 0;
  for (size_t i = 0; i < p.truth.blocks[0].frames.size(); ++i) {
    const BallFrameTruth& nominal = p.truth.blocks[0].frames[i].ball;
    const BallFrameTruth& seen = jittered.blocks[0].frames[i].ball;
    if (!nominal.in_image) continue;
    SCOPED_TRACE("frame " + std::to_string(i));
    // Stay clear of the split, where a point's row could change sides.
    if (nominal.pixel.y() > split + 8) {
      const Eigen::Vector2d expected = TurnedPixel(cam, turn, nominal.pixel);
      EXPECT_NEAR((seen.pixel - expected).norm(), 0.0, 1e-6);
      // 0.3 deg at fx ~ 500 px is ~2.6 px.
      EXPECT_GT((seen.pixel - nominal.pixel).norm(), 1.5);
      ++moved;
    } else if (nominal.pixel.y() < split - 8) {
      EXPECT_NEAR((seen.pixel - nominal.pixel).norm(), 0.0, 1e-9);
      ++kept;
    }
    EXPECT_EQ(seen.position_m, nominal.position_m);  // the world does not move
  }
  EXPECT_GT(moved, 3);
  EXPECT_GT(kept, 3);
}

TEST(Truth, JsonRoundTripPreservesPerFramePixels) {
  const Fixture& p = Simulated();
  const nlohmann::json doc = nlohmann::json::parse(TruthToJson(p.truth).dump(1));
  EXPECT_EQ(doc.at("format"), "legotracker.truth/1");
  const Truth back = TruthFromJson(doc, "truth.json");
  EXPECT_EQ(back.scene_file, "small.json");
  EXPECT_EQ(back.release_time_s, p.truth.release_time_s);
  EXPECT_EQ(back.release_m, p.truth.release_m);
  EXPECT_EQ(back.release_velocity_m_s, p.truth.release_velocity_m_s);
  EXPECT_EQ(back.plate_crossing_time_s, p.truth.plate_crossing_time_s);
  EXPECT_EQ(back.catch_time_s, p.truth.catch_time_s);
  EXPECT_NEAR(back.pitchfx.StartSpeed(), p.truth.pitchfx.StartSpeed(), 1e-12);
  ASSERT_EQ(back.blocks.size(), 1u);
  const BlockTruth& a = p.truth.blocks[0];
  const BlockTruth& b = back.blocks[0];
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.frame_count, a.frame_count);
  EXPECT_EQ(b.release_frame, a.release_frame);
  EXPECT_EQ(b.plate_crossing_frame, a.plate_crossing_frame);
  ASSERT_EQ(b.frames.size(), a.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(b.frames[i].ball.frame, a.frames[i].ball.frame);
    EXPECT_EQ(b.frames[i].ball.time_mid_s, a.frames[i].ball.time_mid_s);
    EXPECT_EQ(b.frames[i].ball.position_m, a.frames[i].ball.position_m);
    EXPECT_EQ(b.frames[i].ball.in_front, a.frames[i].ball.in_front);
    EXPECT_EQ(b.frames[i].ball.in_image, a.frames[i].ball.in_image);
    EXPECT_EQ(b.frames[i].ball.in_flight, a.frames[i].ball.in_flight);
    EXPECT_EQ(b.frames[i].ball.pixel, a.frames[i].ball.pixel);
    EXPECT_EQ(b.frames[i].ball.streak_start_px, a.frames[i].ball.streak_start_px);
    EXPECT_EQ(b.frames[i].ball.streak_end_px, a.frames[i].ball.streak_end_px);
    EXPECT_EQ(b.frames[i].ball.radius_px, a.frames[i].ball.radius_px);
    EXPECT_EQ(b.frames[i].ball.visible_share, a.frames[i].ball.visible_share);
  }
}

// A visibility test that hides every point on the camera's +x side of the
// plane through the ball's centre along the camera's y and z axes, i.e. an
// occluder edge that passes exactly through the ball's centre: of the five
// sample points only the one at +0.7 r along x is hidden.
TEST(Truth, BallVisibleShareCountsTheUnhiddenOfFivePoints) {
  const Fixture& p = Simulated();
  const double r = p.truth.ball_radius_m;
  int ball_queries = 0;
  const VisibilityFn half_hidden = [&](const Camera& cam, int frame, double t,
                                       const std::vector<Eigen::Vector3d>& points,
                                       const std::vector<double>& radii) {
    const Eigen::Vector3d centre = p.flight.PositionAt(t);
    const double centre_x = (cam.cam_from_world * centre).x();
    std::vector<bool> seen;
    for (size_t i = 0; i < points.size(); ++i) {
      EXPECT_LE((points[i] - centre).norm(), 0.7 * r + 1e-9) << "frame " << frame;
      EXPECT_EQ(radii[i], r);
      seen.push_back((cam.cam_from_world * points[i]).x() <= centre_x + 1e-9);
    }
    ++ball_queries;
    return seen;
  };
  const Truth truth = ComputeTruth(p.scene, Play(p.scene), half_hidden);
  int in_front = 0;
  for (const FrameTruth& f : truth.blocks[0].frames) {
    if (!f.ball.in_front) continue;
    ++in_front;
    EXPECT_DOUBLE_EQ(f.ball.visible_share, 4.0 / 5.0) << "frame " << f.ball.frame;
  }
  EXPECT_GT(in_front, 10);
  EXPECT_EQ(ball_queries, in_front);  // one query per frame with the ball in front; no people

  const VisibilityFn all_hidden =
      [](const Camera&, int, double, const std::vector<Eigen::Vector3d>& points,
         const std::vector<double>&) { return std::vector<bool>(points.size(), false); };
  const Truth hidden = ComputeTruth(p.scene, Play(p.scene), all_hidden);
  for (const FrameTruth& f : hidden.blocks[0].frames) {
    if (f.ball.in_front) {
      EXPECT_EQ(f.ball.visible_share, 0.0);
    }
  }
  // Without a visibility test the ball counts as fully visible.
  for (const FrameTruth& f : p.truth.blocks[0].frames) EXPECT_EQ(f.ball.visible_share, 1.0);
}

TEST(Truth, VisibleShareIsOptionalButChecked) {
  const Fixture& p = Simulated();
  nlohmann::json doc = TruthToJson(p.truth);
  nlohmann::json& ball = doc["blocks"][0]["frames"][5]["ball"];
  ball.erase("visible_share");  // a file written before render output version 2
  EXPECT_EQ(TruthFromJson(doc, "old.json").blocks[0].frames[5].ball.visible_share, 1.0);
  ball["visible_share"] = 1.5;
  try {
    TruthFromJson(doc, "bad.json");
    FAIL() << "visible_share 1.5 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("visible_share"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
}

// The simulated truth with a pitcher whose knees and ankles all move on the
// image parabola y = 300 + (n - 10)^2 (highest in frame 10), lifting between
// frames 3 and 20.
Truth WithParabolicPitcherLegs() {
  Truth t = Simulated().truth;
  for (size_t n = 0; n < t.blocks[0].frames.size(); ++n) {
    PersonFrameTruth p;
    p.role = "pitcher";
    for (int j = 0; j < kNumCocoJoints; ++j) {
      const double dn = static_cast<double>(n) - 10;
      p.joints_m[j] = {0, 18, 1};
      p.joints_px[j] = {100, 300 + dn * dn};
      p.in_image[j] = true;
    }
    t.blocks[0].frames[n].people = {p};
  }
  t.events.push_back({"pitcher_first_movement", 0.0, {3}});
  t.events.push_back({"pitcher_foot_plant", 0.0, {20}});
  return t;
}

TEST(Truth, ImageLegPeakIsWrittenAndReadBack) {
  Truth t = WithParabolicPitcherLegs();
  t.blocks[0].pitcher_leg_peak_image = {ImageLegPeakTruth::Status::kLegsOutOfView, 10};
  const nlohmann::json doc = TruthToJson(t);
  EXPECT_EQ(doc["blocks"][0]["pitcher_leg_peak_image"]["frame"], 10);
  EXPECT_EQ(doc["blocks"][0]["pitcher_leg_peak_image"]["status"], "legs_out_of_view");
  const Truth back = TruthFromJson(doc, "truth.json");
  EXPECT_EQ(back.blocks[0].pitcher_leg_peak_image.status,
            ImageLegPeakTruth::Status::kLegsOutOfView);
  EXPECT_EQ(back.blocks[0].pitcher_leg_peak_image.frame, std::optional<int>(10));
}

TEST(Truth, ImageLegPeakOfAnOlderFileIsComputedFromItsFrames) {
  nlohmann::json doc = TruthToJson(WithParabolicPitcherLegs());
  doc["blocks"][0].erase("pitcher_leg_peak_image");
  const Truth back = TruthFromJson(doc, "old_truth.json");
  EXPECT_EQ(back.blocks[0].pitcher_leg_peak_image.status, ImageLegPeakTruth::Status::kScorable);
  EXPECT_EQ(back.blocks[0].pitcher_leg_peak_image.frame, std::optional<int>(10));
}

TEST(Truth, BadImageLegPeakNamesTheField) {
  nlohmann::json doc = TruthToJson(WithParabolicPitcherLegs());
  doc["blocks"][0]["pitcher_leg_peak_image"]["status"] = "maybe";
  try {
    TruthFromJson(doc, "bad_truth.json");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_truth.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("status"), std::string::npos) << e.what();
  }
}

TEST(Truth, PitchFxStartSpeedMatchesFlightSpeedAtFiftyFeet) {
  const Fixture& p = Simulated();
  const double t50 = TimeAtYByBisection(p.flight, 50 * 0.3048);
  const double mph_per_mps = 3600.0 / 1609.344;
  const double true_mph = p.flight.VelocityAt(t50).norm() * mph_per_mps;
  EXPECT_NEAR(p.truth.pitchfx.StartSpeed() * mph_per_mps, true_mph, 0.5);
  // The fit is referenced at 50 ft, at about the time the flight is there.
  EXPECT_NEAR(p.truth.pitchfx.p0_m.y(), 50 * 0.3048, 1e-9);
  EXPECT_NEAR(p.truth.pitchfx.t0_s, t50, 2e-3);
  // Drag slows the ball: start speed below release speed, above 90 % of it.
  EXPECT_LT(true_mph, kReleaseMph);
  EXPECT_GT(true_mph, 0.9 * kReleaseMph);
}

}  // namespace
}  // namespace lego
