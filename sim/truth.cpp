#include "sim/truth.h"

#include <cmath>

#include "tracker/core/json_reader.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kPlateFrontY = 0.4318;

// Time at which the ball is exposed on its own image row: rows open later by
// rolling_shutter_s * row / height, so solve t = open + rs * row(t) / h + dt.
double RowTime(const Camera& cam, const BallFlight& flight, int frame, double offset_in_exposure) {
  const double open = cam.FrameOpenTime(frame);
  double t = open + offset_in_exposure;
  if (cam.rolling_shutter_s <= 0) return t;
  for (int iter = 0; iter < 5; ++iter) {
    const auto px = cam.ProjectToPixel(flight.PositionAt(t));
    const double row = px ? std::clamp(px->y(), 0.0, double(cam.height - 1)) : 0.0;
    t = open + cam.rolling_shutter_s * row / cam.height + offset_in_exposure;
  }
  return t;
}

Eigen::Vector2d ProjectOrZero(const Camera& cam, const Eigen::Vector3d& p) {
  const auto px = cam.ProjectToPixel(p);
  return px ? *px : Eigen::Vector2d(std::nan(""), std::nan(""));
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json Vec(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

}  // namespace

Truth ComputeTruth(const Scene& scene, const BallFlight& flight) {
  Truth truth;
  truth.scene_file = scene.file;
  truth.seed = scene.seed;
  truth.pitch_type = scene.pitch.type;
  truth.release_time_s = flight.StartTime();
  truth.release_m = flight.PositionAt(flight.StartTime());
  truth.release_velocity_m_s = flight.VelocityAt(flight.StartTime());
  truth.release_speed_m_s = truth.release_velocity_m_s.norm();
  truth.spin_rpm = scene.pitch.spin_rpm;
  truth.catch_time_s = flight.EndTime();
  truth.ball_radius_m = scene.flight.ball_radius_m;
  const auto crossing = flight.TimeAtY(kPlateFrontY);
  truth.plate_crossing_time_s = crossing ? *crossing : std::nan("");

  // Nine-parameter fit of the true flight from y0 = 50 ft to the plate front,
  // sampled every millisecond, as PITCHf/x would report it with perfect data.
  const auto t50 = flight.TimeAtY(50 * kMetersPerFoot);
  if (t50 && crossing) {
    std::vector<double> times;
    std::vector<Eigen::Vector3d> positions;
    for (double t = *t50; t <= *crossing; t += 1e-3) {
      times.push_back(t);
      positions.push_back(flight.PositionAt(t));
    }
    truth.pitchfx = FitPitchFxToPositions(times, positions);
  }

  for (size_t b = 0; b < scene.blocks.size(); ++b) {
    const Camera& cam = scene.blocks[b];
    BlockTruth bt;
    bt.name = cam.name;
    bt.frame_count = scene.FrameCount(b);
    bt.release_frame = cam.FrameAtTime(truth.release_time_s);
    if (crossing) bt.plate_crossing_frame = cam.FrameAtTime(*crossing);
    for (int i = 0; i < bt.frame_count; ++i) {
      BallFrameTruth f;
      f.frame = i;
      const double t_open = RowTime(cam, flight, i, 0.0);
      const double t_close = RowTime(cam, flight, i, cam.shutter_s);
      f.time_mid_s = RowTime(cam, flight, i, 0.5 * cam.shutter_s);
      f.position_m = flight.PositionAt(f.time_mid_s);
      const Eigen::Vector3d p_in_cam = cam.cam_from_world * f.position_m;
      f.in_front = p_in_cam.z() > truth.ball_radius_m;
      f.pixel = ProjectOrZero(cam, f.position_m);
      f.streak_start_px = ProjectOrZero(cam, flight.PositionAt(t_open));
      f.streak_end_px = ProjectOrZero(cam, flight.PositionAt(t_close));
      f.radius_px = f.in_front ? cam.fx * truth.ball_radius_m / p_in_cam.z() : 0.0;
      f.in_image = f.in_front && cam.InImage(f.pixel);
      f.in_flight = t_open >= truth.release_time_s && t_close <= truth.catch_time_s;
      bt.frames.push_back(f);
    }
    truth.blocks.push_back(std::move(bt));
  }
  return truth;
}

nlohmann::json TruthToJson(const Truth& t) {
  nlohmann::json pitch = {
      {"type", t.pitch_type},
      {"release_time_s", t.release_time_s},
      {"release_m", Vec(t.release_m)},
      {"release_velocity_m_s", Vec(t.release_velocity_m_s)},
      {"release_speed_m_s", t.release_speed_m_s},
      {"release_speed_mph", MpsToMph(t.release_speed_m_s)},
      {"spin_rpm", t.spin_rpm},
      {"plate_crossing_time_s", t.plate_crossing_time_s},
      {"catch_time_s", t.catch_time_s},
      {"ball_radius_m", t.ball_radius_m},
      {"pitchfx", t.pitchfx.ToJson()}};
  nlohmann::json events = nlohmann::json::array();
  auto event = [&](const std::string& name, double time, auto frame_of) {
    nlohmann::json frames = nlohmann::json::object();
    for (const auto& b : t.blocks) frames[b.name] = frame_of(b);
    events.push_back({{"name", name}, {"time_s", time}, {"frames", frames}});
  };
  event("ball_release", t.release_time_s, [](const BlockTruth& b) { return b.release_frame; });
  event("ball_plate_crossing", t.plate_crossing_time_s,
        [](const BlockTruth& b) { return b.plate_crossing_frame; });
  nlohmann::json blocks = nlohmann::json::array();
  for (const auto& b : t.blocks) {
    nlohmann::json frames = nlohmann::json::array();
    for (const auto& f : b.frames) {
      nlohmann::json ball = {{"position_m", Vec(f.position_m)},
                             {"in_front", f.in_front},
                             {"in_image", f.in_image},
                             {"in_flight", f.in_flight}};
      if (f.in_front) {
        ball["pixel"] = Vec(f.pixel);
        ball["streak_px"] = {Vec(f.streak_start_px), Vec(f.streak_end_px)};
        ball["radius_px"] = f.radius_px;
      }
      frames.push_back({{"frame", f.frame}, {"time_mid_s", f.time_mid_s}, {"ball", ball}});
    }
    blocks.push_back({{"name", b.name},
                      {"frame_count", b.frame_count},
                      {"release_frame", b.release_frame},
                      {"plate_crossing_frame", b.plate_crossing_frame},
                      {"frames", frames}});
  }
  return {{"format", "legotracker.truth/1"},
          {"scene", t.scene_file},
          {"seed", t.seed},
          {"pitch", pitch},
          {"events", events},
          {"blocks", blocks}};
}

Truth TruthFromJson(const nlohmann::json& doc, const std::string& file) {
  const JsonView root(doc, file);
  root.RequireFormat("legotracker.truth/1");
  Truth t;
  t.scene_file = root.String("scene", "");
  const int seed = root.Int("seed", 0);
  if (seed < 0) root.Fail("seed", "expected an integer >= 0");
  t.seed = static_cast<uint64_t>(seed);
  const JsonView pitch = root.Object("pitch");
  t.pitch_type = pitch.String("type");
  t.release_time_s = pitch.Double("release_time_s");
  t.release_m = pitch.Vector3("release_m");
  t.release_velocity_m_s = pitch.Vector3("release_velocity_m_s");
  t.release_speed_m_s = pitch.PositiveDouble("release_speed_m_s");
  t.spin_rpm = pitch.Double("spin_rpm");
  t.plate_crossing_time_s = pitch.Double("plate_crossing_time_s");
  t.catch_time_s = pitch.Double("catch_time_s");
  t.ball_radius_m = pitch.PositiveDouble("ball_radius_m");
  t.pitchfx = PitchFx9::FromJson(pitch.Object("pitchfx"));
  const JsonView blocks = root.Array("blocks");
  for (size_t i = 0; i < blocks.Size(); ++i) {
    const JsonView bv = blocks.Element(i);
    BlockTruth b;
    b.name = bv.String("name");
    b.frame_count = bv.Int("frame_count");
    b.release_frame = bv.Int("release_frame");
    b.plate_crossing_frame = bv.Int("plate_crossing_frame");
    const JsonView frames = bv.Array("frames");
    for (size_t j = 0; j < frames.Size(); ++j) {
      const JsonView fv = frames.Element(j);
      const JsonView ball = fv.Object("ball");
      BallFrameTruth f;
      f.frame = fv.Int("frame");
      f.time_mid_s = fv.Double("time_mid_s");
      f.position_m = ball.Vector3("position_m");
      f.in_front = ball.Bool("in_front", false);
      f.in_image = ball.Bool("in_image", false);
      f.in_flight = ball.Bool("in_flight", false);
      if (f.in_front) {
        const auto px = ball.Doubles("pixel", 2);
        f.pixel = {px[0], px[1]};
        const JsonView streak = ball.Array("streak_px");
        if (streak.Size() != 2) ball.Fail("streak_px", "expected two end points");
        const auto s0 = streak.value()[0].get<std::vector<double>>();
        const auto s1 = streak.value()[1].get<std::vector<double>>();
        if (s0.size() != 2 || s1.size() != 2) ball.Fail("streak_px", "expected [[x,y],[x,y]]");
        f.streak_start_px = {s0[0], s0[1]};
        f.streak_end_px = {s1[0], s1[1]};
        f.radius_px = ball.Double("radius_px");
      }
      b.frames.push_back(f);
    }
    t.blocks.push_back(std::move(b));
  }
  return t;
}

Truth ReadTruthFile(const std::string& path) { return TruthFromJson(ReadJsonFile(path), path); }

}  // namespace lego
