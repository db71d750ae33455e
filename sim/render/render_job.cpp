#include "sim/render/render_job.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <opencv2/imgproc.hpp>

#include "sim/people/crowd.h"
#include "sim/render/aux_buffers.h"
#include "sim/render/renderer.h"
#include "sim/render/video_writer.h"
#include "sim/sensors/calibration_error.h"
#include "sim/sensors/object_detector_model.h"
#include "sim/sensors/pose_detector_model.h"
#include "tracker/core/cameras_io.h"
#include "tracker/core/detections_io.h"
#include "tracker/core/elapsed.h"
#include "tracker/core/image_io.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/openpose_io.h"
#include "tracker/core/output_stage.h"
#include "tracker/core/roles.h"

namespace lego {
namespace {

constexpr int kBallInstanceId = 1;
constexpr int kGloveInstanceId = 2;
constexpr int kBatInstanceId = 3;
constexpr int kCrowdInstanceId = 4;  // every moving spectator of a block
constexpr int kFirstPersonInstanceId = 10;

// Uniform colours, linear RGB.
struct TeamColors {
  Eigen::Vector3f jersey, pants, socks, cap;
};

TeamColors ColorsForRole(const std::string& role_name) {
  const std::optional<Role> role = RoleFromName(role_name);
  if (role == Role::kBatter)
    return {
        {0.75f, 0.75f, 0.72f}, {0.75f, 0.75f, 0.72f}, {0.45f, 0.03f, 0.03f}, {0.45f, 0.03f, 0.03f}};
  if (role == Role::kUmpire)
    return {
        {0.03f, 0.04f, 0.08f}, {0.20f, 0.20f, 0.22f}, {0.02f, 0.02f, 0.02f}, {0.02f, 0.02f, 0.02f}};
  // The fielding team: grey road uniforms, navy trim.
  return {
      {0.40f, 0.40f, 0.42f}, {0.40f, 0.40f, 0.42f}, {0.03f, 0.05f, 0.20f}, {0.03f, 0.05f, 0.20f}};
}

Eigen::Vector3f CapsuleColor(const TeamColors& c, int a, int b) {
  const Eigen::Vector3f skin(0.45f, 0.30f, 0.22f);
  auto is = [&](CocoJoint j) { return a == static_cast<int>(j) || b == static_cast<int>(j); };
  if (is(CocoJoint::kNose) || is(CocoJoint::kRightEye) || is(CocoJoint::kLeftEye) ||
      is(CocoJoint::kRightEar) || is(CocoJoint::kLeftEar)) {
    return c.cap;
  }
  if (is(CocoJoint::kRightWrist) || is(CocoJoint::kLeftWrist)) return skin;
  if (is(CocoJoint::kRightAnkle) || is(CocoJoint::kLeftAnkle)) return c.socks;
  if (is(CocoJoint::kRightKnee) || is(CocoJoint::kLeftKnee)) return c.pants;
  return c.jersey;
}

using Clock = std::chrono::steady_clock;

// The start hint of one block, as the paper's metadata gives it: the true
// boxes of pitcher and batter in the first frame where both are mostly (half
// their joints) in view; failing that, whichever is in view in frame 0.
StartHint HintFromTruth(const BlockTruth& block) {
  auto box_of = [](const FrameTruth& f, Role role) -> std::optional<PixelBox> {
    for (const PersonFrameTruth& p : f.people) {
      if (p.role != RoleName(role)) continue;
      if (!MostlyInImage(p)) return std::nullopt;
      return PixelBox{p.box_px[0], p.box_px[1], p.box_px[2], p.box_px[3]};
    }
    return std::nullopt;
  };
  StartHint hint;
  for (size_t i = 0; i < block.frames.size(); ++i) {
    hint.pitcher = box_of(block.frames[i], Role::kPitcher);
    hint.batter = box_of(block.frames[i], Role::kBatter);
    if (hint.pitcher && hint.batter) {
      hint.frame = static_cast<int>(i);
      return hint;
    }
  }
  hint.frame = 0;
  hint.pitcher = block.frames.empty() ? std::nullopt : box_of(block.frames[0], Role::kPitcher);
  hint.batter = block.frames.empty() ? std::nullopt : box_of(block.frames[0], Role::kBatter);
  return hint;
}

// What a pose estimator and an object detector would report on each block's
// video, through the scene's error models: <block>.openpose.json,
// <block>.detections.json, and the start hint <block>.hint.json.
void WriteDetectorOutputs(const Scene& scene, const Truth& truth, OutputStage& stage,
                          RenderJobResult* result) {
  const PoseDetectorOptions& pose = scene.pose_detector;
  const ObjectDetectorOptions& objects = scene.object_detector;
  for (size_t b = 0; b < scene.blocks.size(); ++b) {
    const Camera& cam = scene.blocks[b];
    const BlockTruth& block = truth.blocks[b];
    const std::vector<PoseFrame> poses = SimulatePoseDetector(block, cam, pose, scene.seed);
    const std::vector<Detection> detections =
        SimulateObjectDetector(block, cam, objects, scene.seed);
    OpenPoseFileInfo info;
    info.block = cam.name;
    info.fps = cam.fps;
    info.width_px = cam.width;
    info.height_px = cam.height;
    info.play_id = scene.play_id;
    WriteOpenPoseFile(stage.Path(cam.name + ".openpose.json"), poses, info);
    WriteDetectionsFile(stage.Path(cam.name + ".detections.json"), detections, cam.name,
                        scene.play_id);
    result->openpose_files.push_back(stage.FinalPath(cam.name + ".openpose.json"));
    result->detection_files.push_back(stage.FinalPath(cam.name + ".detections.json"));
    // A block that never sees pitcher or batter gets no hint (nothing to track).
    const StartHint hint = HintFromTruth(block);
    if (hint.pitcher || hint.batter) {
      WriteStartHintFile(stage.Path(cam.name + ".hint.json"), hint, {cam.name, scene.play_id});
      result->hint_files.push_back(stage.FinalPath(cam.name + ".hint.json"));
    } else {
      result->hint_files.push_back("");
      spdlog::warn("render {}: neither pitcher nor batter is in view; no start hint written",
                   cam.name);
    }
  }
}

}  // namespace

std::vector<MovingSphere> PlaySpheres(const Play& play, double ball_radius_m) {
  std::vector<MovingSphere> spheres;
  MovingSphere ball;
  ball.position_m = [&play](double t) { return play.BallAt(t); };
  ball.radius_m = ball_radius_m;
  ball.instance_id = kBallInstanceId;
  spheres.push_back(ball);
  if (play.GloveAt(0.0)) {
    MovingSphere glove;
    glove.position_m = [&play](double t) { return *play.GloveAt(t); };
    glove.radius_m = Play::kGloveRadiusM;
    glove.albedo = {0.28f, 0.13f, 0.05f};  // brown leather
    glove.instance_id = kGloveInstanceId;
    spheres.push_back(glove);
  }
  return spheres;
}

std::vector<MovingBody> PlayBodies(const Play& play) {
  std::vector<MovingBody> bodies;
  int id = kFirstPersonInstanceId;
  for (const PlayPerson& person : play.people()) {
    const TeamColors colors = ColorsForRole(person.role);
    MovingBody body;
    body.instance_id = id++;
    const Pose3d rest = person.pose_at(0.0);
    body.albedo.clear();
    for (const BodyCapsule& c : BodyCapsules(person.proportions, rest)) {
      body.albedo.push_back(CapsuleColor(colors, c.joint_a, c.joint_b));
    }
    const PlayPerson* p = &person;
    body.segments_at = [p](double t) {
      std::vector<CapsuleSegment> segments;
      for (const BodyCapsule& c : BodyCapsules(p->proportions, p->pose_at(t))) {
        segments.push_back({c.a_m, c.b_m, c.radius_m, c.radius_m});
      }
      return segments;
    };
    bodies.push_back(std::move(body));
  }
  if (play.BatAt(0.0)) {
    MovingBody bat;
    bat.instance_id = kBatInstanceId;
    // Knob to the end of the handle, the taper, the barrel: light ash wood.
    bat.albedo = {{0.62f, 0.45f, 0.26f}, {0.62f, 0.45f, 0.26f}, {0.62f, 0.45f, 0.26f}};
    bat.segments_at = [&play](double t) {
      const BatState b = *play.BatAt(t);
      const double s[4] = {0.0, BatState::kTaperBeginS, BatState::kTaperEndS, 1.0};
      std::vector<CapsuleSegment> segments;
      for (int i = 0; i < 3; ++i) {
        segments.push_back(
            {b.PointAt(s[i]), b.PointAt(s[i + 1]), b.RadiusAt(s[i]), b.RadiusAt(s[i + 1])});
      }
      return segments;
    };
    bodies.push_back(std::move(bat));
  }
  return bodies;
}

std::vector<MovingBody> BlockBodies(const std::vector<MovingBody>& play_bodies,
                                    const std::vector<MovingSpectator>& crowd,
                                    const Camera& camera) {
  std::vector<MovingBody> bodies = play_bodies;
  const std::vector<MovingSpectator> in_view = SpectatorsInView(crowd, camera);
  if (!in_view.empty()) bodies.push_back(CrowdBody(in_view, kCrowdInstanceId));
  return bodies;
}

namespace {

BlockEffects EffectsOf(const Scene& scene, size_t b) {
  return b < scene.block_effects.size() ? scene.block_effects[b] : BlockEffects{};
}

// The truth of every block: visibility from the renderer's occlusion test,
// pixels where the points appear in the (jittered) frames.
Truth RenderTruth(const Scene& scene, const Play& play, const StadiumRenderer& renderer,
                  const std::vector<MovingSphere>& spheres, const std::vector<MovingBody>& bodies) {
  const VisibilityFn visibility = [&](const Camera& cam, int frame, double t,
                                      const std::vector<Eigen::Vector3d>& points,
                                      const std::vector<double>& radii) {
    const std::vector<PointVisibility> v =
        renderer.PointsVisible(cam, frame, t, points, radii, spheres, bodies);
    std::vector<bool> seen(v.size());
    for (size_t i = 0; i < v.size(); ++i) seen[i] = !v[i].occluded;
    return seen;
  };
  const RowCamerasFn row_cameras = [&renderer](const Camera& cam, int frame) {
    return renderer.JitteredRowCameras(cam, frame);
  };
  return ComputeTruth(scene, play, visibility, row_cameras);
}

// Renders block `b` into its video (and the PNG and EXR frames the scene asks
// for).
void RenderBlock(const Scene& scene, size_t b, StadiumRenderer& renderer,
                 const std::vector<MovingSphere>& spheres,
                 const std::vector<MovingBody>& block_bodies, size_t spectators_in_view,
                 bool brute_force, OutputStage& stage, RenderJobResult* result) {
  const Camera& cam = scene.blocks[b];
  const BlockEffects fx = EffectsOf(scene, b);
  VideoEncodingOptions video = scene.video;
  if (fx.crf) video.crf = *fx.crf;
  const int frames = scene.FrameCount(b);
  const std::string video_name = cam.name + ".mp4";
  VideoFileWriter writer(stage.Path(video_name), cam.fps, cv::Size(cam.width, cam.height), video);
  spdlog::info("render {}: {} frames {}x{} at {} fps, {} moving spectators in view", cam.name,
               frames, cam.width, cam.height, cam.fps, spectators_in_view);
  for (int i = 0; i < frames; ++i) {
    const auto t0 = Clock::now();
    const cv::Mat image = brute_force ? renderer.RenderFrameReference(cam, i, spheres, block_bodies)
                                      : renderer.RenderFrame(cam, i, spheres, block_bodies);
    result->render_seconds += SecondsSince(t0);
    writer.Write(image);
    if (scene.png_frames) {
      WriteBgrPng(stage.Path(fmt::format("{}/frame_{:06d}.png", cam.name, i)), image);
    }
    if (scene.aux_frames) {
      WriteAuxExr(stage.Path(fmt::format("{}/aux_{:06d}.exr", cam.name, i)),
                  renderer.RenderAux(cam, i, spheres, block_bodies, kBallInstanceId), cam.name, i);
    }
    ++result->frames_rendered;
    if ((i + 1) % 50 == 0 || i + 1 == frames) {
      spdlog::info("render {}: frame {}/{}", cam.name, i + 1, frames);
    }
  }
  writer.Close();
  result->video_files.push_back(stage.FinalPath(video_name));
}

// truth.json, and cameras.json: the tracker's cameras, each block's
// calibration error applied (truth keeps the exact cameras).
void WriteTruthAndCameras(const Scene& scene, OutputStage& stage, RenderJobResult* result) {
  WriteJsonFileAtomic(stage.Path("truth.json"), TruthToJson(result->truth));
  std::vector<Camera> calibrated;
  for (size_t b = 0; b < scene.blocks.size(); ++b) {
    calibrated.push_back(
        PerturbCalibration(scene.blocks[b], EffectsOf(scene, b).calibration_error, scene.seed));
  }
  WriteJsonFileAtomic(stage.Path("cameras.json"), CamerasToJson(calibrated, scene.play_id));
  result->truth_file = stage.FinalPath("truth.json");
  result->cameras_file = stage.FinalPath("cameras.json");
}

}  // namespace

RenderJobResult RunRenderJob(const Scene& scene, const std::string& out_dir, bool brute_force) {
  const auto job_start = Clock::now();
  RenderJobResult result;
  OutputStage stage(out_dir);

  const Play play(scene);
  StadiumRenderer renderer(scene.stadium, scene.render, scene.seed);
  const std::vector<MovingSphere> spheres = PlaySpheres(play, scene.flight.ball_radius_m);
  const std::vector<MovingBody> bodies = PlayBodies(play);
  for (size_t b = 0; b < scene.blocks.size(); ++b) {
    renderer.SetCameraEffects(scene.blocks[b].name, EffectsOf(scene, b).camera);
  }
  result.truth = RenderTruth(scene, play, renderer, spheres, bodies);

  // The moving spectators render with the players, each block with those it
  // may see (their pixels only; they never hide a player from these cameras,
  // so the truth's visibility leaves them out).
  const std::vector<MovingSpectator> crowd = MovingSpectators(scene.stadium, scene.seed);
  for (size_t b = 0; b < scene.blocks.size(); ++b) {
    const Camera& cam = scene.blocks[b];
    RenderBlock(scene, b, renderer, spheres, BlockBodies(bodies, crowd, cam),
                SpectatorsInView(crowd, cam).size(), brute_force, stage, &result);
  }

  if (play.has_people()) WriteDetectorOutputs(scene, result.truth, stage, &result);
  WriteTruthAndCameras(scene, stage, &result);
  stage.Commit();
  result.total_seconds = SecondsSince(job_start);
  return result;
}

}  // namespace lego
