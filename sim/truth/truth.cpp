#include "sim/truth/truth.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "sim/truth/image_leg_peak.h"
#include "tracker/core/event_names.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kPlateFrontY = 0.4318;

// Time at which a moving point is exposed on its own image row: rows open
// later by rolling_shutter_s * row / height, so solve t = open + rs * row(t) / h + dt.
double RowTime(const Camera& cam, const std::function<Eigen::Vector3d(double)>& position, int frame,
               double offset_in_exposure) {
  const double open = cam.FrameOpenTime(frame);
  double t = open + offset_in_exposure;
  if (cam.rolling_shutter_s <= 0) return t;
  for (int iter = 0; iter < 5; ++iter) {
    const auto px = cam.ProjectToPixel(position(t));
    const double row = px ? std::clamp(px->y(), 0.0, double(cam.height - 1)) : 0.0;
    t = open + cam.rolling_shutter_s * row / cam.height + offset_in_exposure;
  }
  return t;
}

Eigen::Vector2d ProjectOrNan(const Camera& cam, const Eigen::Vector3d& p) {
  const auto px = cam.ProjectToPixel(p);
  return px ? *px : Eigen::Vector2d(std::nan(""), std::nan(""));
}

bool Visible(const Camera& cam, const Eigen::Vector2d& px) {
  return std::isfinite(px.x()) && cam.InImage(px);
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json Vec(const Eigen::Vector2d& v) {
  if (!std::isfinite(v.x()) || !std::isfinite(v.y())) return nullptr;
  return {v.x(), v.y()};
}

Eigen::Vector2d ReadPixel(const JsonView& v, const std::string& key) {
  if (v.Has(key) && v.value()[key].is_null()) return {std::nan(""), std::nan("")};
  const auto p = v.Doubles(key, 2);
  return {p[0], p[1]};
}

// Projects world points into one frame of one block as they are imaged: by
// the nominal camera, or with jitter by the camera of the row the point
// lands on (found by two fixed-point steps: the jitter moves a point by a
// few pixels, so its row hardly changes).
class FrameProjector {
 public:
  FrameProjector(const Camera& cam, std::vector<Camera> rows) : cam_(cam), rows_(std::move(rows)) {}

  Eigen::Vector2d operator()(const Eigen::Vector3d& p) const {
    Eigen::Vector2d px = ProjectOrNan(cam_, p);
    if (rows_.empty()) return px;
    for (int iter = 0; iter < 2 && std::isfinite(px.y()); ++iter) {
      const int row = static_cast<int>(std::lround(std::clamp(px.y(), 0.0, cam_.height - 1.0)));
      px = ProjectOrNan(rows_[row], p);
    }
    return px;
  }

 private:
  const Camera& cam_;
  std::vector<Camera> rows_;
};

BallFrameTruth BallTruth(const Camera& cam, const FrameProjector& project, const Play& play,
                         int frame, double ball_radius_m) {
  const auto ball = [&play](double t) { return play.BallAt(t); };
  BallFrameTruth f;
  f.frame = frame;
  const double t_open = RowTime(cam, ball, frame, 0.0);
  const double t_close = RowTime(cam, ball, frame, cam.shutter_s);
  f.time_mid_s = RowTime(cam, ball, frame, 0.5 * cam.shutter_s);
  f.position_m = play.BallAt(f.time_mid_s);
  const Eigen::Vector3d p_in_cam = cam.cam_from_world * f.position_m;
  f.in_front = p_in_cam.z() > ball_radius_m;
  f.pixel = project(f.position_m);
  f.streak_start_px = project(play.BallAt(t_open));
  f.streak_end_px = project(play.BallAt(t_close));
  f.radius_px = f.in_front ? cam.fx * ball_radius_m / p_in_cam.z() : 0.0;
  f.in_image = f.in_front && Visible(cam, f.pixel);
  f.in_flight = t_open >= play.ReleaseTime() && t_close <= play.BallInFlightUntil();
  f.batted = play.EventTime(EventName(Event::kBatBallContact)).has_value() &&
             t_open > play.BallInFlightUntil();
  return f;
}

}  // namespace

std::string ImageLegPeakStatusName(ImageLegPeakTruth::Status status) {
  switch (status) {
    case ImageLegPeakTruth::Status::kScorable:
      return "scorable";
    case ImageLegPeakTruth::Status::kLegsOutOfView:
      return "legs_out_of_view";
    case ImageLegPeakTruth::Status::kPeakAtWindowEdge:
      return "peak_at_window_edge";
    case ImageLegPeakTruth::Status::kNoLegs:
      return "no_legs";
  }
  return "no_legs";
}

const PersonFrameTruth* RoleIn(const FrameTruth& frame, const std::string& role) {
  for (const PersonFrameTruth& p : frame.people) {
    if (p.role == role) return &p;
  }
  return nullptr;
}

std::optional<int> EventFrame(const Truth& truth, size_t block_index, const std::string& name) {
  for (const EventTruth& e : truth.events) {
    if (e.name == name && block_index < e.frames.size()) return e.frames[block_index];
  }
  return std::nullopt;
}

bool MostlyInImage(const PersonFrameTruth& person) {
  int in_image = 0;
  for (bool v : person.in_image) in_image += v;
  return 2 * in_image >= kNumCocoJoints;
}

std::optional<PitchFx9> FitTruePitchFx(const BallFlight& flight) {
  const auto t50 = flight.TimeAtY(50 * kMetersPerFoot);
  const auto crossing = flight.TimeAtY(kPitchFxPlateY);
  if (!t50 || !crossing) return std::nullopt;
  std::vector<double> times;
  std::vector<Eigen::Vector3d> positions;
  for (double t = *t50; t <= *crossing; t += 1e-3) {
    times.push_back(t);
    positions.push_back(flight.PositionAt(t));
  }
  if (times.size() < 3) return std::nullopt;
  return FitPitchFxToPositions(times, positions);
}

namespace {

// The pitch, labels and release of the truth, from the play's flight.
void FillPitchTruth(const Scene& scene, const Play& play, Truth* truth) {
  const BallFlight& flight = play.pitch_flight();
  truth->scene_file = scene.file;
  truth->play_id = scene.play_id;
  truth->seed = scene.seed;
  truth->pitch_type = play.pitch_type();
  truth->pitching_position = play.pitching_position();
  truth->outcome = play.outcome();
  truth->outcome_class = play.outcome_class();
  truth->release_time_s = flight.StartTime();
  truth->release_m = flight.PositionAt(flight.StartTime());
  truth->release_velocity_m_s = flight.VelocityAt(flight.StartTime());
  truth->release_speed_m_s = truth->release_velocity_m_s.norm();
  truth->spin_rpm = scene.pitch.spin_rpm;
  truth->spin_rad_s = flight.spin_rad_s();
  truth->catch_time_s = play.BallInFlightUntil();
  truth->ball_radius_m = scene.flight.ball_radius_m;
}

// One person at t_mid: joints in the world and the image, their bounding box;
// appends the joints and their radii to `points` and `radii` for the
// occlusion test.
PersonFrameTruth PersonTruth(const Camera& cam, const FrameProjector& project,
                             const PlayPerson& person, double t_mid,
                             std::vector<Eigen::Vector3d>* points, std::vector<double>* radii) {
  PersonFrameTruth p;
  p.role = person.role;
  const Pose3d pose = person.pose_at(t_mid);
  double left = std::numeric_limits<double>::infinity(), top = left;
  double right = -left, bottom = -left;
  for (int j = 0; j < kNumCocoJoints; ++j) {
    p.joints_m[j] = pose[j];
    p.joints_px[j] = project(pose[j]);
    p.in_image[j] = Visible(cam, p.joints_px[j]);
    if (std::isfinite(p.joints_px[j].x())) {
      left = std::min(left, p.joints_px[j].x());
      right = std::max(right, p.joints_px[j].x());
      top = std::min(top, p.joints_px[j].y());
      bottom = std::max(bottom, p.joints_px[j].y());
    }
    points->push_back(pose[j]);
    radii->push_back(JointRadius(person.proportions, j));
  }
  p.box_px = {left, top, right, bottom};
  return p;
}

// BallFrameTruth::visible_share of a ball in front of the camera: its centre
// and four points at 0.7 radius along the camera's x and y axes, each allowed
// the ball's own radius of surface in front of it.
double BallVisibleShare(const Camera& cam, int frame, const BallFrameTruth& ball,
                        double ball_radius_m, const VisibilityFn& visibility) {
  const Eigen::Matrix3d world_from_cam = cam.cam_from_world.RotationMatrix().transpose();
  const Eigen::Vector3d u = world_from_cam.col(0) * (0.7 * ball_radius_m);
  const Eigen::Vector3d v = world_from_cam.col(1) * (0.7 * ball_radius_m);
  const Eigen::Vector3d& c = ball.position_m;
  const std::vector<Eigen::Vector3d> points = {c, c + u, c - u, c + v, c - v};
  const std::vector<bool> seen = visibility(cam, frame, ball.time_mid_s, points,
                                            std::vector<double>(points.size(), ball_radius_m));
  const auto visible = std::count(seen.begin(), seen.end(), true);
  return static_cast<double>(visible) / static_cast<double>(points.size());
}

// Frame i of camera `cam`: the ball and the people (occlusion by
// `visibility`), the bat and the glove.
FrameTruth ComputeFrameTruth(const Camera& cam, int i, const Play& play,
                             const VisibilityFn& visibility, const RowCamerasFn& row_cameras,
                             double ball_radius_m) {
  FrameTruth f;
  const FrameProjector project(cam, row_cameras ? row_cameras(cam, i) : std::vector<Camera>{});
  f.ball = BallTruth(cam, project, play, i, ball_radius_m);
  if (visibility && f.ball.in_front) {
    f.ball.visible_share = BallVisibleShare(cam, i, f.ball, ball_radius_m, visibility);
  }
  const double t_mid = cam.FrameMidTime(i);
  std::vector<Eigen::Vector3d> points;
  std::vector<double> radii;
  for (const PlayPerson& person : play.people()) {
    f.people.push_back(PersonTruth(cam, project, person, t_mid, &points, &radii));
  }
  if (visibility && !points.empty()) {
    const std::vector<bool> seen = visibility(cam, i, t_mid, points, radii);
    for (size_t k = 0; k < f.people.size(); ++k) {
      for (int j = 0; j < kNumCocoJoints; ++j) {
        f.people[k].occluded[j] = !seen[k * kNumCocoJoints + j];
      }
    }
  }
  if (const auto bat = play.BatAt(t_mid)) {
    BatFrameTruth bat_truth;
    bat_truth.knob_m = bat->knob_m;
    bat_truth.tip_m = bat->tip_m;
    bat_truth.knob_px = project(bat->knob_m);
    bat_truth.tip_px = project(bat->tip_m);
    bat_truth.knob_in_image = Visible(cam, bat_truth.knob_px);
    bat_truth.tip_in_image = Visible(cam, bat_truth.tip_px);
    f.bat = bat_truth;
  }
  if (const auto glove = play.GloveAt(t_mid)) {
    GloveFrameTruth g;
    g.position_m = *glove;
    g.pixel = project(*glove);
    g.in_image = Visible(cam, g.pixel);
    f.glove = g;
  }
  return f;
}

}  // namespace

Truth ComputeTruth(const Scene& scene, const Play& play, const VisibilityFn& visibility,
                   const RowCamerasFn& row_cameras) {
  const BallFlight& flight = play.pitch_flight();
  Truth truth;
  FillPitchTruth(scene, play, &truth);
  const auto crossing = flight.TimeAtY(kPlateFrontY);
  truth.plate_crossing_time_s = crossing ? *crossing : std::nan("");
  if (crossing) {
    const Eigen::Vector3d at_plate = flight.PositionAt(*crossing);
    truth.plate_crossing_m = {at_plate.x(), at_plate.z()};
  }

  if (const auto fit = FitTruePitchFx(flight)) truth.pitchfx = *fit;

  for (const PlayEvent& e : play.events()) {
    EventTruth et{e.name, e.time_s, {}};
    for (const Camera& cam : scene.blocks) et.frames.push_back(cam.FrameAtTime(e.time_s));
    truth.events.push_back(et);
  }

  for (size_t b = 0; b < scene.blocks.size(); ++b) {
    const Camera& cam = scene.blocks[b];
    BlockTruth bt;
    bt.name = cam.name;
    bt.frame_count = scene.FrameCount(b);
    bt.width_px = cam.width;
    bt.height_px = cam.height;
    bt.fps = cam.fps;
    bt.clock_offset_s = cam.clock_offset_s;
    bt.release_frame = cam.FrameAtTime(truth.release_time_s);
    if (crossing) bt.plate_crossing_frame = cam.FrameAtTime(*crossing);
    for (int i = 0; i < bt.frame_count; ++i) {
      bt.frames.push_back(
          ComputeFrameTruth(cam, i, play, visibility, row_cameras, truth.ball_radius_m));
    }
    truth.blocks.push_back(std::move(bt));
  }
  for (size_t b = 0; b < truth.blocks.size(); ++b) {
    truth.blocks[b].pitcher_leg_peak_image = PitcherImageLegPeak(truth, b);
  }
  return truth;
}

namespace {

nlohmann::json PitchToJson(const Truth& t) {
  return {{"type", t.pitch_type},
          {"release_time_s", t.release_time_s},
          {"release_m", Vec(t.release_m)},
          {"release_velocity_m_s", Vec(t.release_velocity_m_s)},
          {"release_speed_m_s", t.release_speed_m_s},
          {"release_speed_mph", MpsToMph(t.release_speed_m_s)},
          {"spin_rpm", t.spin_rpm},
          {"spin_rad_s", Vec(t.spin_rad_s)},
          {"plate_crossing_time_s", t.plate_crossing_time_s},
          {"plate_crossing_m", Vec(t.plate_crossing_m)},
          {"catch_time_s", t.catch_time_s},
          {"ball_radius_m", t.ball_radius_m},
          {"pitchfx", t.pitchfx.ToJson()}};
}

// Every event with its time and its frame in each block.
nlohmann::json EventsToJson(const Truth& t) {
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : t.events) {
    nlohmann::json frames = nlohmann::json::object();
    for (size_t b = 0; b < t.blocks.size(); ++b) frames[t.blocks[b].name] = e.frames[b];
    events.push_back({{"name", e.name}, {"time_s", e.time_s}, {"frames", frames}});
  }
  return events;
}

// One frame of a block: the ball, and the people, bat and glove when present.
nlohmann::json FrameToJson(const FrameTruth& fr) {
  const BallFrameTruth& f = fr.ball;
  nlohmann::json ball = {{"position_m", Vec(f.position_m)},
                         {"in_front", f.in_front},
                         {"in_image", f.in_image},
                         {"in_flight", f.in_flight},
                         {"batted", f.batted},
                         {"visible_share", f.visible_share}};
  if (f.in_front) {
    ball["pixel"] = Vec(f.pixel);
    ball["streak_px"] = {Vec(f.streak_start_px), Vec(f.streak_end_px)};
    ball["radius_px"] = f.radius_px;
  }
  nlohmann::json jf = {{"frame", f.frame}, {"time_mid_s", f.time_mid_s}, {"ball", ball}};
  if (!fr.people.empty()) {
    nlohmann::json people = nlohmann::json::array();
    for (const auto& p : fr.people) {
      nlohmann::json jm = nlohmann::json::array(), jp = nlohmann::json::array();
      for (int j = 0; j < kNumCocoJoints; ++j) {
        jm.push_back(Vec(p.joints_m[j]));
        jp.push_back(Vec(p.joints_px[j]));
      }
      people.push_back({{"role", p.role},
                        {"joints_m", jm},
                        {"joints_px", jp},
                        {"in_image", p.in_image},
                        {"occluded", p.occluded},
                        {"box_px", p.box_px}});
    }
    jf["people"] = people;
  }
  if (fr.bat) {
    jf["bat"] = {{"knob_m", Vec(fr.bat->knob_m)},          {"tip_m", Vec(fr.bat->tip_m)},
                 {"knob_px", Vec(fr.bat->knob_px)},        {"tip_px", Vec(fr.bat->tip_px)},
                 {"knob_in_image", fr.bat->knob_in_image}, {"tip_in_image", fr.bat->tip_in_image}};
  }
  if (fr.glove) {
    jf["glove"] = {{"position_m", Vec(fr.glove->position_m)},
                   {"pixel", Vec(fr.glove->pixel)},
                   {"in_image", fr.glove->in_image}};
  }
  return jf;
}

nlohmann::json BlockToJson(const BlockTruth& b) {
  nlohmann::json frames = nlohmann::json::array();
  for (const auto& fr : b.frames) frames.push_back(FrameToJson(fr));
  const ImageLegPeakTruth& peak = b.pitcher_leg_peak_image;
  return {{"name", b.name},
          {"frame_count", b.frame_count},
          {"width_px", b.width_px},
          {"height_px", b.height_px},
          {"fps", b.fps},
          {"clock_offset_s", b.clock_offset_s},
          {"release_frame", b.release_frame},
          {"plate_crossing_frame", b.plate_crossing_frame},
          {"pitcher_leg_peak_image",
           {{"frame", peak.frame ? nlohmann::json(*peak.frame) : nlohmann::json(nullptr)},
            {"status", ImageLegPeakStatusName(peak.status)}}},
          {"frames", frames}};
}

}  // namespace

nlohmann::json TruthToJson(const Truth& t) {
  const nlohmann::json pitch = PitchToJson(t);
  const nlohmann::json events = EventsToJson(t);
  nlohmann::json blocks = nlohmann::json::array();
  for (const auto& b : t.blocks) blocks.push_back(BlockToJson(b));
  nlohmann::json labels = {{"pitch_type", t.pitch_type},
                           {"pitching_position", t.pitching_position},
                           {"outcome", t.outcome},
                           {"outcome_class", t.outcome_class}};
  return {{"format", "legotracker.truth/1"},
          {"scene", t.scene_file},
          {"play_id", t.play_id},
          {"seed", t.seed},
          {"labels", labels},
          {"pitch", pitch},
          {"events", events},
          {"joint_order", kCocoJointNames},
          {"blocks", blocks}};
}

namespace {

// The pitch record: type, release, speed and spin, plate crossing, catch, the
// PITCHf/x fit; throws on the first missing or malformed field, in file order.
void ReadPitchTruth(const JsonView& pitch, Truth* t) {
  t->pitch_type = pitch.String("type");
  t->release_time_s = pitch.Double("release_time_s");
  t->release_m = pitch.Vector3("release_m");
  t->release_velocity_m_s = pitch.Vector3("release_velocity_m_s");
  t->release_speed_m_s = pitch.PositiveDouble("release_speed_m_s");
  t->spin_rpm = pitch.Double("spin_rpm");
  if (pitch.Has("spin_rad_s")) t->spin_rad_s = pitch.Vector3("spin_rad_s");
  t->plate_crossing_time_s = pitch.Double("plate_crossing_time_s");
  if (pitch.Has("plate_crossing_m")) t->plate_crossing_m = ReadPixel(pitch, "plate_crossing_m");
  t->catch_time_s = pitch.Double("catch_time_s");
  t->ball_radius_m = pitch.PositiveDouble("ball_radius_m");
  t->pitchfx = PitchFx9::FromJson(pitch.Object("pitchfx"));
}

// The events (optional array): name, time and one frame index per block, in
// the order of `blocks`.
void ReadEventsTruth(const JsonView& root, const JsonView& blocks, Truth* t) {
  if (!root.Has("events")) return;
  const JsonView events = root.Array("events");
  for (size_t i = 0; i < events.Size(); ++i) {
    const JsonView ev = events.Element(i);
    EventTruth e{ev.String("name"), ev.Double("time_s"), {}};
    const JsonView frames = ev.Object("frames");
    for (size_t b = 0; b < blocks.Size(); ++b) {
      e.frames.push_back(frames.Int(blocks.Element(b).String("name")));
    }
    t->events.push_back(e);
  }
}

// One end of a ball streak: [x, y], or NaNs for null.
Eigen::Vector2d ReadStreakEnd(const JsonView& s) {
  if (s.value().is_null()) return {std::nan(""), std::nan("")};
  if (!s.value().is_array() || s.value().size() != 2 || !s.value()[0].is_number() ||
      !s.value()[1].is_number()) {
    s.Fail("", "expected [x, y] or null");
  }
  return {s.value()[0].get<double>(), s.value()[1].get<double>()};
}

// The ball of one frame (`ball` is fv's "ball" object); pixel, streak and
// radius only when it is in front of the camera.
void ReadBallFrameTruth(const JsonView& fv, const JsonView& ball, const std::string& file,
                        BallFrameTruth* f) {
  f->frame = fv.Int("frame");
  f->time_mid_s = fv.Double("time_mid_s");
  f->position_m = ball.Vector3("position_m");
  f->in_front = ball.Bool("in_front", false);
  f->in_image = ball.Bool("in_image", false);
  f->in_flight = ball.Bool("in_flight", false);
  f->batted = ball.Bool("batted", false);
  // Absent in truth files older than render output version 2: taken as
  // fully visible, as they were scored then.
  f->visible_share = ball.Double("visible_share", 1.0);
  if (!(f->visible_share >= 0 && f->visible_share <= 1)) {
    ball.Fail("visible_share", "expected a share in [0, 1]");
  }
  if (f->in_front) {
    f->pixel = ReadPixel(ball, "pixel");
    const JsonView streak = ball.Array("streak_px");
    if (streak.Size() != 2) ball.Fail("streak_px", "expected two end points [[x,y],[x,y]]");
    const JsonView s0(streak.value()[0], file, streak.path() + "/0");
    const JsonView s1(streak.value()[1], file, streak.path() + "/1");
    f->streak_start_px = ReadStreakEnd(s0);
    f->streak_end_px = ReadStreakEnd(s1);
    f->radius_px = ball.Double("radius_px");
  }
}

// One person of a frame: role, the 18 COCO joints (world, pixel or null,
// in-image and occluded flags) and the box.
PersonFrameTruth ReadPersonFrameTruth(const JsonView& pv) {
  PersonFrameTruth p;
  p.role = pv.String("role");
  const JsonView jm = pv.Array("joints_m");
  const JsonView jp = pv.Array("joints_px");
  const JsonView ii = pv.Array("in_image");
  const JsonView oc = pv.Array("occluded");
  if (jm.Size() != kNumCocoJoints || jp.Size() != kNumCocoJoints || ii.Size() != kNumCocoJoints ||
      oc.Size() != kNumCocoJoints) {
    pv.Fail("joints_m", "expected 18 joints (COCO-18) in joints_m, joints_px, in_image, occluded");
  }
  for (int jj = 0; jj < kNumCocoJoints; ++jj) {
    const auto& m = jm.value()[jj];
    const auto& px = jp.value()[jj];
    if (!m.is_array() || m.size() != 3) jm.Fail(fmt::format("{}", jj), "expected [x, y, z]");
    p.joints_m[jj] = {m[0].get<double>(), m[1].get<double>(), m[2].get<double>()};
    if (px.is_null()) {
      p.joints_px[jj] = {std::nan(""), std::nan("")};
    } else {
      if (!px.is_array() || px.size() != 2)
        jp.Fail(fmt::format("{}", jj), "expected [x, y] or null");
      p.joints_px[jj] = {px[0].get<double>(), px[1].get<double>()};
    }
    if (!ii.value()[jj].is_boolean() || !oc.value()[jj].is_boolean()) {
      pv.Fail("in_image", "expected booleans in in_image and occluded");
    }
    p.in_image[jj] = ii.value()[jj].get<bool>();
    p.occluded[jj] = oc.value()[jj].get<bool>();
  }
  const auto box = pv.Doubles("box_px", 4);
  p.box_px = {box[0], box[1], box[2], box[3]};
  return p;
}

// The bat of one frame: knob and tip in the world and in the image.
BatFrameTruth ReadBatFrameTruth(const JsonView& bat) {
  BatFrameTruth bt;
  bt.knob_m = bat.Vector3("knob_m");
  bt.tip_m = bat.Vector3("tip_m");
  bt.knob_px = ReadPixel(bat, "knob_px");
  bt.tip_px = ReadPixel(bat, "tip_px");
  bt.knob_in_image = bat.Bool("knob_in_image", false);
  bt.tip_in_image = bat.Bool("tip_in_image", false);
  return bt;
}

// The catcher's glove of one frame.
GloveFrameTruth ReadGloveFrameTruth(const JsonView& glove) {
  GloveFrameTruth g;
  g.position_m = glove.Vector3("position_m");
  g.pixel = ReadPixel(glove, "pixel");
  g.in_image = glove.Bool("in_image", false);
  return g;
}

// One frame: the ball, then the optional people, bat and glove.
FrameTruth ReadFrameTruth(const JsonView& fv, const std::string& file) {
  const JsonView ball = fv.Object("ball");
  FrameTruth fr;
  ReadBallFrameTruth(fv, ball, file, &fr.ball);
  if (fv.Has("people")) {
    const JsonView people = fv.Array("people");
    for (size_t k = 0; k < people.Size(); ++k) {
      fr.people.push_back(ReadPersonFrameTruth(people.Element(k)));
    }
  }
  if (fv.Has("bat")) fr.bat = ReadBatFrameTruth(fv.Object("bat"));
  if (fv.Has("glove")) fr.glove = ReadGloveFrameTruth(fv.Object("glove"));
  return fr;
}

// One block without its leg peak: name, size, rate, key frames and frames.
BlockTruth ReadBlockTruth(const JsonView& bv, const std::string& file) {
  BlockTruth b;
  b.name = bv.String("name");
  b.frame_count = bv.Int("frame_count");
  b.width_px = bv.Int("width_px", 0);
  b.height_px = bv.Int("height_px", 0);
  b.fps = bv.NonNegativeDouble("fps", 0.0);
  b.clock_offset_s = bv.Double("clock_offset_s", 0.0);
  b.release_frame = bv.Int("release_frame");
  b.plate_crossing_frame = bv.Int("plate_crossing_frame");
  const JsonView frames = bv.Array("frames");
  for (size_t j = 0; j < frames.Size(); ++j) {
    b.frames.push_back(ReadFrameTruth(frames.Element(j), file));
  }
  return b;
}

// A block's pitcher_leg_peak_image record: a frame (or null) and a known
// status; a scorable status needs a frame.
void ReadLegPeakTruth(const JsonView& peak, ImageLegPeakTruth* out) {
  if (!peak.value().contains("frame") || !peak.value()["frame"].is_null()) {
    out->frame = peak.Int("frame");
  }
  const std::string status = peak.String("status");
  bool known = false;
  for (auto s :
       {ImageLegPeakTruth::Status::kScorable, ImageLegPeakTruth::Status::kLegsOutOfView,
        ImageLegPeakTruth::Status::kPeakAtWindowEdge, ImageLegPeakTruth::Status::kNoLegs}) {
    if (status == ImageLegPeakStatusName(s)) out->status = s, known = true;
  }
  if (!known) {
    peak.Fail("status", "one of scorable, legs_out_of_view, peak_at_window_edge, no_legs");
  }
  if (out->status == ImageLegPeakTruth::Status::kScorable && !out->frame) {
    peak.Fail("frame", "a frame index when status is scorable");
  }
}

}  // namespace

Truth TruthFromJson(const nlohmann::json& doc, const std::string& file) {
  const JsonView root(doc, file);
  root.RequireFormat("legotracker.truth/1");
  Truth t;
  t.scene_file = root.String("scene", "");
  t.play_id = root.String("play_id", "");
  const int seed = root.Int("seed", 0);
  if (seed < 0) root.Fail("seed", "expected an integer >= 0");
  t.seed = static_cast<uint64_t>(seed);
  if (root.Has("labels")) {
    const JsonView labels = root.Object("labels");
    t.pitching_position = labels.String("pitching_position", "");
    t.outcome = labels.String("outcome", "");
    t.outcome_class = labels.String("outcome_class", "");
  }
  ReadPitchTruth(root.Object("pitch"), &t);
  const JsonView blocks = root.Array("blocks");
  ReadEventsTruth(root, blocks, &t);
  for (size_t i = 0; i < blocks.Size(); ++i) {
    t.blocks.push_back(ReadBlockTruth(blocks.Element(i), file));
  }
  for (size_t i = 0; i < blocks.Size(); ++i) {
    const JsonView bv = blocks.Element(i);
    if (!bv.Has("pitcher_leg_peak_image")) {
      // Written before the field existed: the same definition on its frames.
      t.blocks[i].pitcher_leg_peak_image = PitcherImageLegPeak(t, i);
      continue;
    }
    ReadLegPeakTruth(bv.Object("pitcher_leg_peak_image"), &t.blocks[i].pitcher_leg_peak_image);
  }
  return t;
}

Truth ReadTruthFile(const std::string& path) { return TruthFromJson(ReadJsonFile(path), path); }

}  // namespace lego
