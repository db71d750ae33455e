#include "tracker/track_result.h"

#include "tracker/core/json_reader.h"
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
                       {"area_px", p.area_px}});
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
                           {"tracks_found", b.ball_tracks_found}}},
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
    blocks.push_back(jb);
  }
  nlohmann::json out = {{"format", "legotracker.track/1"}, {"blocks", blocks}};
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
  }
  out["options"] = result.options;
  return out;
}

TrackResult TrackResultFromJson(const nlohmann::json& doc, const std::string& file) {
  const JsonView root(doc, file);
  root.RequireFormat("legotracker.track/1");
  TrackResult result;
  const JsonView blocks = root.Array("blocks");
  for (size_t i = 0; i < blocks.Size(); ++i) {
    const JsonView bv = blocks.Element(i);
    BlockTrack b;
    b.name = bv.String("name");
    b.video = bv.String("video", "");
    b.frame_count = bv.Int("frame_count", 0);
    b.fps = bv.Double("fps", 0);
    b.has_camera = bv.Bool("has_camera", false);
    const JsonView ball = bv.Object("ball");
    b.ball_selection = ball.String("selection", "");
    b.ball_tracks_found = ball.Int("tracks_found", 0);
    const JsonView track = ball.Array("track");
    for (size_t j = 0; j < track.Size(); ++j) {
      const JsonView pv = track.Element(j);
      BallObservation p;
      p.frame = pv.Int("frame");
      const auto px = pv.Doubles("pixel", 2);
      p.pixel = {px[0], px[1]};
      p.confidence = pv.Double("confidence", 0);
      b.ball.points.push_back(p);
    }
    if (bv.Has("release")) {
      const JsonView rv = bv.Object("release");
      b.release_method = rv.String("method", "");
      if (rv.Has("frame")) b.release_frame = rv.Int("frame");
      if (rv.Has("time_s")) b.release_time_s = rv.Double("time_s");
      b.single_camera_release_method = rv.String("single_camera_method", "");
      if (rv.Has("single_camera_frame")) b.single_camera_release_frame = rv.Int("single_camera_frame");
    }
    if (bv.Has("plane_speed")) {
      const JsonView pv = bv.Object("plane_speed");
      PlaneSpeedResult p;
      p.ok = pv.Bool("ok", false);
      p.reason = pv.String("reason", "");
      p.release_speed_mps = pv.Double("release_speed_m_s");
      p.release_time_s = pv.Double("release_time_s", 0);
      b.plane = p;
    }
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
    m.release_time_s = mv.Double("release_time_s", 0);
    m.release_speed_m_s = mv.Double("release_speed_m_s", 0);
    if (m.ok) {
      const JsonView fx = mv.Object("pitchfx");
      m.pitchfx = PitchFx9::FromJson(fx);
    }
    result.multi_block = m;
  }
  if (root.Has("options")) result.options = root.Object("options").value();
  return result;
}

TrackResult ReadTrackFile(const std::string& path) {
  return TrackResultFromJson(ReadJsonFile(path), path);
}

}  // namespace lego
