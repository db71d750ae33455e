#include "tracker/pipeline/track_result.h"

#include <limits>

#include "tracker/core/event_names.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/roles.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json PlaneToJson(const PlaneSpeedResult& p) {
  nlohmann::json points = nlohmann::json::array();
  for (size_t i = 0; i < p.points_m.size(); ++i) {
    points.push_back({{"time_s", p.times_s[i]}, {"position_m", Vec(p.points_m[i])}});
  }
  nlohmann::json speeds = nlohmann::json::array();
  for (size_t i = 0; i < p.speeds_mps.size(); ++i) {
    speeds.push_back({{"time_s", p.speed_times_s[i]}, {"speed_mph", MpsToMph(p.speeds_mps[i])}});
  }
  return {{"ok", p.ok},
          {"reason", p.reason},
          {"release_time_s", p.release_time_s},
          {"release_speed_mph", MpsToMph(p.release_speed_mps)},
          {"release_speed_m_s", p.release_speed_mps},
          {"slope_m_s2", p.slope_mps2},
          {"points", points},
          {"speeds", speeds}};
}

nlohmann::json BoxJson(const PixelBox& b) { return {b.left, b.top, b.right, b.bottom}; }
nlohmann::json OptFrame(const std::optional<int>& f) {
  return f ? nlohmann::json(*f) : nlohmann::json(nullptr);
}

nlohmann::json PlayerToJson(const PlayerTrack& p) {
  nlohmann::json frames = nlohmann::json::array();
  for (const LocalizedFrame& f : p.localized.frames) {
    nlohmann::json jf = {{"frame", f.frame}, {"person_index", f.person_index}};
    if (f.Found()) {
      jf["box_px"] = BoxJson(f.box);
    } else {
      jf["miss"] = LocalizationMissName(f.miss);
    }
    frames.push_back(jf);
  }
  return {{"found_frames", p.localized.NumFound()},
          {"frames", frames},
          {"joints", JointTrajectoryToJson(p.joints)}};
}

nlohmann::json PlayTrackToJson(const PlayTrack& t) {
  nlohmann::json players = nlohmann::json::object();
  if (t.pitcher) players[RoleName(Role::kPitcher)] = PlayerToJson(*t.pitcher);
  if (t.batter) players[RoleName(Role::kBatter)] = PlayerToJson(*t.batter);
  std::optional<int> leg_lift, foot_down, first_step;
  if (t.batter_events.leg_lift) {
    leg_lift = t.batter_events.leg_lift->leg_lift_frame;
    foot_down = t.batter_events.leg_lift->foot_down_frame;
  }
  if (t.batter_events.first_step) first_step = t.batter_events.first_step->frame;
  nlohmann::json events = {
      {EventName(Event::kPitcherFirstMovement), OptFrame(t.first_movement.frame)},
      {"pitcher_first_movement_run_start", OptFrame(t.first_movement.run_first_frame)},
      {EventName(Event::kBatterLegLift), OptFrame(leg_lift)},
      {EventName(Event::kBatterFootDown), OptFrame(foot_down)},
      {"batter_leg_height", t.batter_leg_height},
      {EventName(Event::kBatterFirstStep), OptFrame(first_step)},
      {EventName(Event::kBallReleaseFromArm), OptFrame(t.release_from_arm.release_frame)}};
  if (t.release_from_arm.throwing_arm) {
    events["throwing_arm"] =
        *t.release_from_arm.throwing_arm == BodySide::kRight ? "right" : "left";
  }
  nlohmann::json bat = nlohmann::json::array();
  for (const BatObservation& b : t.bat.points) {
    nlohmann::json jb = {
        {"frame", b.frame},
        {"source", b.source == BatObservation::Source::kDetector ? "detector" : "motion"},
        {"box_px", BoxJson(b.box)}};
    if (b.ends) {
      jb["tip_px"] = {b.ends->tip_px.x(), b.ends->tip_px.y()};
      jb["base_px"] = {b.ends->base_px.x(), b.ends->base_px.y()};
    }
    bat.push_back(jb);
  }
  nlohmann::json glove = nlohmann::json::array();
  for (const GloveObservation& g : t.glove) {
    glove.push_back({{"frame", g.frame},
                     {"centre_px", {g.centre_px.x(), g.centre_px.y()}},
                     {"interpolated", g.interpolated}});
  }
  nlohmann::json run_view = nullptr;
  if (const auto& r = t.batter_run_view) {
    run_view = {{"stance_m", {r->stance_m.x(), r->stance_m.y(), r->stance_m.z()}},
                {"direction", {r->direction.x(), r->direction.y()}},
                {"px_per_m_along_run", r->px_per_m_along_run},
                {"px_per_m_upright", r->px_per_m_upright}};
  }
  return {{"players", players},
          {"events", events},
          {"batter_run_view", run_view},
          {"bat", bat},
          {"glove", glove},
          {"timings_ms",
           {{"localization", t.timings.localization_ms},
            {"filter", t.timings.filter_ms},
            {"first_movement_fmoc", t.timings.first_movement_fmoc_ms},
            {"events", t.timings.events_ms},
            {"bat_fmoc", t.timings.bat_fmoc_ms},
            {"bat", t.timings.bat_ms}}}};
}

nlohmann::json PhysicalFitToJson(const PhysicalFitTrack& p,
                                 const std::vector<std::string>& blocks) {
  nlohmann::json rms = nlohmann::json::object();
  for (size_t i = 0; i < blocks.size() && i < p.rms_px.size(); ++i) rms[blocks[i]] = p.rms_px[i];
  return {{"ok", p.ok},
          {"reason", p.reason},
          {"model", "nathan"},
          {"air_density_kg_m3", p.air_density_kg_m3},
          {"spin_rate_transverse_rpm", p.spin_rate_transverse_rpm},
          {"spin_rate_transverse_sd_rpm", p.spin_rate_transverse_sd_rpm},
          {"spin_axis_deg", p.spin_axis_deg},
          {"spin_axis_sd_deg", p.spin_axis_sd_deg},
          {"spin_rate_gyro_rpm", p.spin_rate_gyro_rpm},
          {"spin_rate_gyro_sd_rpm", p.spin_rate_gyro_sd_rpm},
          {"spin_rad_s", {p.spin_rad_s.x(), p.spin_rad_s.y(), p.spin_rad_s.z()}},
          {"plate_crossing_m", {p.plate_crossing_m.x(), p.plate_crossing_m.y()}},
          {"rms_px", rms},
          {"fit_ms", p.fit_ms}};
}

PhysicalFitTrack PhysicalFitFromJson(const JsonView& v) {
  PhysicalFitTrack p;
  p.ok = v.Bool("ok", false);
  p.reason = v.String("reason", "");
  p.air_density_kg_m3 = v.DoubleOrNaN("air_density_kg_m3");
  p.spin_rate_transverse_rpm = v.DoubleOrNaN("spin_rate_transverse_rpm");
  p.spin_rate_transverse_sd_rpm = v.DoubleOrNaN("spin_rate_transverse_sd_rpm");
  p.spin_axis_deg = v.DoubleOrNaN("spin_axis_deg");
  p.spin_axis_sd_deg = v.DoubleOrNaN("spin_axis_sd_deg");
  p.spin_rate_gyro_rpm = v.DoubleOrNaN("spin_rate_gyro_rpm");
  p.spin_rate_gyro_sd_rpm = v.DoubleOrNaN("spin_rate_gyro_sd_rpm");
  if (v.Has("spin_rad_s")) p.spin_rad_s = v.Vector3("spin_rad_s");
  return p;
}

std::optional<int> ReadOptFrame(const JsonView& v, const std::string& key) {
  if (!v.Has(key) || v.value().at(key).is_null()) return std::nullopt;
  return v.Int(key);
}

PlayerTrack PlayerFromJson(const JsonView& v, const std::string& role) {
  PlayerTrack p;
  p.role = role;
  const JsonView frames = v.Array("frames");
  for (size_t i = 0; i < frames.Size(); ++i) {
    const JsonView f = frames.Element(i);
    LocalizedFrame lf;
    lf.frame = f.Int("frame");
    lf.person_index = f.Int("person_index", -1);
    if (f.Has("box_px")) {
      const auto b = f.Doubles("box_px", 4);
      lf.box = {b[0], b[1], b[2], b[3]};
      lf.miss = LocalizationMiss::kNone;
    }
    p.localized.frames.push_back(lf);
  }
  const JsonView joints = v.Object("joints");
  p.joints.fps = joints.Double("fps", 0);
  p.joints.first_frame = joints.Int("first_frame", 0);
  const JsonView jf = joints.Array("frames");
  for (size_t i = 0; i < jf.Size(); ++i) {
    const JsonView f = jf.Element(i).Object("joints_px");
    std::array<Eigen::Vector2d, 12> px;
    std::array<bool, 12> valid{};
    for (int j = 0; j < 12; ++j) {
      const std::string name(CocoJointName(kBodyJoints[j]));
      if (f.Has(name) && !f.value().at(name).is_null()) {
        const auto xy = f.Doubles(name, 2);
        px[j] = {xy[0], xy[1]};
        valid[j] = true;
      } else {
        px[j] = Eigen::Vector2d::Zero();
      }
    }
    p.joints.px.push_back(px);
    p.joints.valid.push_back(valid);
  }
  return p;
}

PlayTrack PlayTrackFromJson(const JsonView& v) {
  PlayTrack t;
  const JsonView players = v.Object("players");
  for (const Role role : {Role::kPitcher, Role::kBatter}) {
    if (!players.Has(RoleName(role))) continue;
    (role == Role::kPitcher ? t.pitcher : t.batter) =
        PlayerFromJson(players.Object(RoleName(role)), RoleName(role));
  }
  const JsonView e = v.Object("events");
  t.first_movement.frame = ReadOptFrame(e, EventName(Event::kPitcherFirstMovement));
  t.first_movement.run_first_frame = ReadOptFrame(e, "pitcher_first_movement_run_start");
  if (const auto ll = ReadOptFrame(e, EventName(Event::kBatterLegLift))) {
    BatterLegLift lift;
    lift.leg_lift_frame = *ll;
    lift.foot_down_frame = ReadOptFrame(e, EventName(Event::kBatterFootDown));
    t.batter_events.leg_lift = lift;
  }
  t.batter_leg_height = e.String("batter_leg_height", "image");
  if (const auto fs = ReadOptFrame(e, EventName(Event::kBatterFirstStep))) {
    BatterFirstStep step;
    step.frame = *fs;
    t.batter_events.first_step = step;
  }
  t.release_from_arm.release_frame = ReadOptFrame(e, EventName(Event::kBallReleaseFromArm));
  if (v.Has("batter_run_view") && !v.value().at("batter_run_view").is_null()) {
    const JsonView r = v.Object("batter_run_view");
    BatterRunView view;
    const auto stance = r.Doubles("stance_m", 3), dir = r.Doubles("direction", 2);
    view.stance_m = {stance[0], stance[1], stance[2]};
    view.direction = {dir[0], dir[1]};
    view.px_per_m_along_run = r.PositiveDouble("px_per_m_along_run");
    view.px_per_m_upright = r.PositiveDouble("px_per_m_upright");
    t.batter_run_view = view;
  }
  const JsonView bat = v.Array("bat");
  for (size_t i = 0; i < bat.Size(); ++i) {
    const JsonView b = bat.Element(i);
    BatObservation o;
    o.frame = b.Int("frame");
    o.source = b.String("source", "detector") == "motion" ? BatObservation::Source::kMotion
                                                          : BatObservation::Source::kDetector;
    const auto box = b.Doubles("box_px", 4);
    o.box = {box[0], box[1], box[2], box[3]};
    if (b.Has("tip_px") && b.Has("base_px")) {
      const auto tip = b.Doubles("tip_px", 2), base = b.Doubles("base_px", 2);
      o.ends = BatEnds{{tip[0], tip[1]}, {base[0], base[1]}};
    }
    t.bat.points.push_back(o);
  }
  const JsonView glove = v.Array("glove");
  for (size_t i = 0; i < glove.Size(); ++i) {
    const JsonView g = glove.Element(i);
    GloveObservation o;
    o.frame = g.Int("frame");
    const auto c = g.Doubles("centre_px", 2);
    o.centre_px = {c[0], c[1]};
    o.interpolated = g.Bool("interpolated", false);
    t.glove.push_back(o);
  }
  return t;
}

}  // namespace

nlohmann::json TrackResultToJson(const TrackResult& result) {
  nlohmann::json blocks = nlohmann::json::array();
  for (const auto& b : result.blocks) {
    nlohmann::json track = nlohmann::json::array();
    for (const auto& p : b.ball.points) {
      track.push_back({{"frame", p.frame},
                       {"pixel", {p.pixel.x(), p.pixel.y()}},
                       {"confidence", p.confidence},
                       {"box_px", {p.box.x, p.box.y, p.box.width, p.box.height}},
                       {"area_px", p.area_px},
                       {"contrast", p.contrast},
                       {"extended", p.extended}});
    }
    nlohmann::json jb = {{"name", b.name},
                         {"video", b.video},
                         {"width_px", b.width},
                         {"height_px", b.height},
                         {"fps", b.fps},
                         {"frame_count", b.frame_count},
                         {"has_camera", b.has_camera},
                         {"ball",
                          {{"track", track},
                           {"confidence", b.ball.confidence},
                           {"selection", b.ball_selection},
                           {"tracks_found", b.ball_tracks_found},
                           {"extension",
                            {{"filled_inner", b.ball_extension.filled_inner},
                             {"added_before", b.ball_extension.added_before},
                             {"added_after", b.ball_extension.added_after}}}}},
                         {"timings_ms",
                          {{"decode", b.timings.decode_ms},
                           {"fmoc", b.timings.fmoc_ms},
                           {"gbcv", b.timings.gbcv_ms},
                           {"speed", b.timings.speed_ms},
                           {"per_frame", b.timings.PerFrameMs()}}}};
    jb["release"] = {{"method", b.release_method}};
    if (b.release_frame) jb["release"]["frame"] = *b.release_frame;
    if (b.release_time_s) jb["release"]["time_s"] = *b.release_time_s;
    jb["release"]["single_camera_method"] = b.single_camera_release_method;
    if (b.single_camera_release_frame) {
      jb["release"]["single_camera_frame"] = *b.single_camera_release_frame;
    }
    if (b.plane) jb["plane_speed"] = PlaneToJson(*b.plane);
    if (!b.options.is_null()) jb["options"] = b.options;
    if (!b.view_defaults.is_null()) jb["view_defaults"] = b.view_defaults;
    jb["inputs"] = {
        {"openpose", b.pose_file}, {"detections", b.detections_file}, {"hint", b.hint_file}};
    if (b.players) jb["play"] = PlayTrackToJson(*b.players);
    blocks.push_back(jb);
  }
  nlohmann::json out = {{"format", "legotracker.track/1"}, {"blocks", blocks}};
  if (!result.play_id.empty()) out["play_id"] = result.play_id;
  if (result.multi_block) {
    const MultiBlockTrack& m = *result.multi_block;
    nlohmann::json rms = nlohmann::json::object();
    for (size_t i = 0; i < m.blocks.size(); ++i) rms[m.blocks[i]] = m.rms_px[i];
    out["multi_block"] = {{"ok", m.ok},
                          {"reason", m.reason},
                          {"observations", m.observations},
                          {"rms_px", rms},
                          {"release_time_s", m.release_time_s},
                          {"release_speed_mph", MpsToMph(m.release_speed_m_s)},
                          {"release_speed_m_s", m.release_speed_m_s},
                          {"fit_ms", m.fit_ms}};
    if (m.ok) out["multi_block"]["pitchfx"] = m.pitchfx.ToJson();
    out["multi_block"]["clock_reference"] = m.clock_reference;
    nlohmann::json clocks = nlohmann::json::array();
    for (const BlockClock& c : m.clocks) {
      clocks.push_back({{"block", c.block},
                        {"estimated", c.estimated},
                        {"given_offset_s", c.given_offset_s},
                        {"offset_s", c.offset_s},
                        {"correction_s", c.correction_s},
                        {"sd_s", c.sd_s},
                        {"coarse_frames", c.coarse_frames}});
    }
    out["multi_block"]["clocks"] = clocks;
    if (m.physical) out["multi_block"]["physical"] = PhysicalFitToJson(*m.physical, m.blocks);
    if (m.statcast) out["multi_block"]["statcast"] = StatcastPitchToJson(*m.statcast);
  }
  out["options"] = result.options;
  return out;
}

TrackResult TrackResultFromJson(const nlohmann::json& doc, const std::string& file) {
  const JsonView root(doc, file);
  root.RequireFormat("legotracker.track/1");
  TrackResult result;
  result.play_id = root.String("play_id", "");
  const JsonView blocks = root.Array("blocks");
  for (size_t i = 0; i < blocks.Size(); ++i) {
    const JsonView bv = blocks.Element(i);
    BlockTrack b;
    b.name = bv.String("name");
    b.video = bv.String("video", "");
    b.frame_count = bv.Int("frame_count", 0);
    b.width = bv.Int("width_px", 0);
    b.height = bv.Int("height_px", 0);
    b.fps = bv.Double("fps", 0);
    b.has_camera = bv.Bool("has_camera", false);
    const JsonView ball = bv.Object("ball");
    b.ball_selection = ball.String("selection", "");
    b.ball_tracks_found = ball.Int("tracks_found", 0);
    if (ball.Has("extension")) {
      const JsonView ext = ball.Object("extension");
      b.ball_extension.filled_inner = ext.Int("filled_inner", 0);
      b.ball_extension.added_before = ext.Int("added_before", 0);
      b.ball_extension.added_after = ext.Int("added_after", 0);
    }
    const JsonView track = ball.Array("track");
    for (size_t j = 0; j < track.Size(); ++j) {
      const JsonView pv = track.Element(j);
      BallObservation p;
      p.frame = pv.Int("frame");
      const auto px = pv.Doubles("pixel", 2);
      p.pixel = {px[0], px[1]};
      p.confidence = pv.Double("confidence", 0);
      p.extended = pv.Bool("extended", false);
      b.ball.points.push_back(p);
    }
    if (bv.Has("release")) {
      const JsonView rv = bv.Object("release");
      b.release_method = rv.String("method", "");
      if (rv.Has("frame")) b.release_frame = rv.Int("frame");
      if (rv.Has("time_s")) b.release_time_s = rv.Double("time_s");
      b.single_camera_release_method = rv.String("single_camera_method", "");
      if (rv.Has("single_camera_frame"))
        b.single_camera_release_frame = rv.Int("single_camera_frame");
    }
    if (bv.Has("play")) b.players = PlayTrackFromJson(bv.Object("play"));
    if (bv.Has("plane_speed")) {
      const JsonView pv = bv.Object("plane_speed");
      PlaneSpeedResult p;
      p.ok = pv.Bool("ok", false);
      p.reason = pv.String("reason", "");
      // A failed estimate carries no speed (null), only its reason.
      p.release_speed_mps =
          p.ok ? pv.Double("release_speed_m_s") : std::numeric_limits<double>::quiet_NaN();
      // No release time either when there was no observation at all.
      p.release_time_s = pv.DoubleOrNaN("release_time_s");
      b.plane = p;
    }
    if (bv.Has("options")) b.options = bv.Object("options").value();
    if (bv.Has("view_defaults")) b.view_defaults = bv.Object("view_defaults").value();
    if (bv.Has("timings_ms")) {
      const JsonView tv = bv.Object("timings_ms");
      b.timings.decode_ms = tv.Double("decode", 0);
      b.timings.fmoc_ms = tv.Double("fmoc", 0);
      b.timings.gbcv_ms = tv.Double("gbcv", 0);
      b.timings.speed_ms = tv.Double("speed", 0);
      b.timings.frames = b.frame_count;
    }
    result.blocks.push_back(std::move(b));
  }
  if (root.Has("multi_block")) {
    const JsonView mv = root.Object("multi_block");
    MultiBlockTrack m;
    m.ok = mv.Bool("ok", false);
    m.reason = mv.String("reason", "");
    m.observations = mv.Int("observations", 0);
    // A failed fit writes NaN (null) for what it could not estimate.
    m.release_time_s = mv.DoubleOrNaN("release_time_s");
    m.release_speed_m_s = mv.DoubleOrNaN("release_speed_m_s");
    if (m.ok) {
      const JsonView fx = mv.Object("pitchfx");
      m.pitchfx = PitchFx9::FromJson(fx);
    }
    m.clock_reference = mv.String("clock_reference", "");
    if (mv.Has("clocks")) {
      const JsonView clocks = mv.Array("clocks");
      for (size_t i = 0; i < clocks.Size(); ++i) {
        const JsonView c = clocks.Element(i);
        BlockClock clock;
        clock.block = c.String("block");
        clock.estimated = c.Bool("estimated", false);
        clock.given_offset_s = c.Double("given_offset_s", 0.0);
        clock.offset_s = c.Double("offset_s", clock.given_offset_s);
        clock.correction_s = c.Double("correction_s", 0.0);
        clock.sd_s = c.DoubleOrNaN("sd_s");
        clock.coarse_frames = c.Int("coarse_frames", 0);
        m.clocks.push_back(clock);
      }
    }
    if (mv.Has("physical")) m.physical = PhysicalFitFromJson(mv.Object("physical"));
    if (mv.Has("statcast")) m.statcast = StatcastPitchFromJson(mv.Object("statcast"));
    result.multi_block = m;
  }
  if (root.Has("options")) result.options = root.Object("options").value();
  return result;
}

TrackResult ReadTrackFile(const std::string& path) {
  return TrackResultFromJson(ReadJsonFile(path), path);
}

std::vector<PitchesCsvRow> PitchesCsvRows(const TrackResult& result) {
  std::vector<PitchesCsvRow> rows;
  if (!result.multi_block || !result.multi_block->statcast) return rows;
  std::string blocks;
  for (const std::string& b : result.multi_block->blocks) blocks += (blocks.empty() ? "" : "+") + b;
  rows.push_back({result.play_id, blocks, *result.multi_block->statcast});
  return rows;
}

std::string PitchesCsvPathBeside(const std::string& track_file) {
  return (std::filesystem::path(track_file).parent_path() / "pitches.csv").string();
}

}  // namespace lego
