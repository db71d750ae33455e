#include "tracker/pipeline/track_job.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "tracker/ball/gbcv_online.h"
#include "tracker/ball/pitch_track_selection.h"
#include "tracker/core/cameras_io.h"
#include "tracker/core/detections_io.h"
#include "tracker/core/elapsed.h"
#include "tracker/core/input_error.h"
#include "tracker/core/openpose_io.h"
#include "tracker/core/video_reader.h"

namespace lego {
namespace {

using Clock = std::chrono::steady_clock;

void CheckVideoMatchesCamera(const std::string& video, const VideoInfo& info, const Camera& cam,
                             const std::string& cameras_file) {
  if (info.width != cam.width || info.height != cam.height) {
    throw InputError(video,
                     fmt::format("video is {}x{} but block \"{}\" in {} expects {}x{}", info.width,
                                 info.height, cam.name, cameras_file, cam.width, cam.height));
  }
  if (info.fps > 0 && std::abs(info.fps - cam.fps) > 0.01 * cam.fps) {
    throw InputError(video,
                     fmt::format("video runs at {:f} fps but block \"{}\" in {} says fps = {:f}",
                                 info.fps, cam.name, cameras_file, cam.fps));
  }
}

// Extrapolates the first track points, placed on the vertical plane, back to
// y = release_y: a straight-line fit of y over time, solved for the release.
std::optional<double> ReleaseTimeFromPlane(const PlaneSpeedResult& plane, double release_y,
                                           int fit_points) {
  const int n = std::min<int>(fit_points, plane.points_m.size());
  if (n < 3) return std::nullopt;
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (int i = 0; i < n; ++i) {
    const double t = plane.times_s[i], y = plane.points_m[i].y();
    st += t;
    sy += y;
    stt += t * t;
    sty += t * y;
  }
  const double denom = n * stt - st * st;
  if (std::abs(denom) < 1e-15) return std::nullopt;
  const double slope = (n * sty - st * sy) / denom;
  const double intercept = (sy - slope * st) / n;
  if (slope > -1.0) return std::nullopt;  // not a pitch toward the plate
  return (release_y - intercept) / slope;
}

// The file given for video `index` in `files`, else the one beside the video
// with `suffix` when it exists, else "".
std::string SideFile(const std::vector<std::string>& files, size_t index, const std::string& video,
                     const std::string& suffix) {
  if (index < files.size() && !files[index].empty()) return files[index];
  const std::filesystem::path p(video);
  const std::filesystem::path beside = p.parent_path() / (p.stem().string() + suffix);
  std::error_code ec;
  return std::filesystem::is_regular_file(beside, ec) ? beside.string() : "";
}

// One block's side files, read and checked against its video before any
// decoding.
struct BlockSideInputs {
  std::optional<std::vector<PoseFrame>> poses;
  std::vector<Detection> detections;
  std::optional<StartHint> hint;
};

// The play every input names must be one: the first non-empty play_id seen
// is kept with the file that gave it; another one is an error naming both.
class PlayIdentity {
 public:
  void Add(const std::string& play_id, const std::string& file) {
    if (play_id.empty()) return;
    if (id_.empty()) {
      id_ = play_id;
      file_ = file;
    } else if (play_id != id_) {
      throw InputError(file, "belongs to rendered play " + play_id + " but " + file_ + " to play " +
                                 id_ + "; expected every input of one track from the same play");
    }
  }
  const std::string& id() const { return id_; }

 private:
  std::string id_, file_;
};

void CheckSideFileBlock(const std::string& file, const std::string& block_in_file,
                        const std::string& block) {
  if (!block_in_file.empty() && block_in_file != block) {
    throw InputError(file + ":/block", "names block \"" + block_in_file +
                                           "\" but its video is block \"" + block +
                                           "\"; expected the side file of this video");
  }
}

BlockSideInputs ReadSideInputs(const BlockTrack& block, const VideoInfo& probe,
                               PlayIdentity* identity) {
  BlockSideInputs in;
  VideoExtent extent;
  extent.width_px = probe.width;
  extent.height_px = probe.height;
  extent.frames = probe.declared_frame_count;
  if (!block.pose_file.empty()) {
    OpenPoseFileInfo info;
    in.poses = ReadPoses(block.pose_file, &info, extent);
    CheckSideFileBlock(block.pose_file, info.block, block.name);
    if (info.width_px > 0 && (info.width_px != probe.width || info.height_px != probe.height)) {
      throw InputError(block.pose_file + ":/width_px",
                       fmt::format("says {}x{} but its video is {}x{}", info.width_px,
                                   info.height_px, probe.width, probe.height));
    }
    if (info.fps > 0 && probe.fps > 0 && std::abs(info.fps - probe.fps) > 0.01 * probe.fps) {
      throw InputError(
          block.pose_file + ":/fps",
          fmt::format("says {:f} fps but its video runs at {:f}", info.fps, probe.fps));
    }
    identity->Add(info.play_id, block.pose_file);
  }
  if (!block.detections_file.empty()) {
    SideFileInfo info;
    in.detections = ReadDetections(block.detections_file, extent, &info);
    CheckSideFileBlock(block.detections_file, info.block, block.name);
    identity->Add(info.play_id, block.detections_file);
  }
  if (!block.hint_file.empty()) {
    SideFileInfo info;
    in.hint = ReadStartHint(block.hint_file, extent, &info);
    CheckSideFileBlock(block.hint_file, info.block, block.name);
    identity->Add(info.play_id, block.hint_file);
  }
  return in;
}

// After decoding: side files must not reach past the frames that decoded (a
// container that did not declare its length, or an allowed truncation).
void FitSideInputsToFrames(const BlockTrack& block, int frames, bool allow_truncated,
                           BlockSideInputs* in) {
  if (in->poses && static_cast<int>(in->poses->size()) > frames) {
    if (!allow_truncated) {
      throw InputError(block.pose_file,
                       fmt::format("holds poses of frame {}, past the video's last frame {}",
                                   in->poses->size() - 1, frames - 1));
    }
    in->poses->resize(frames);
  }
  auto past = [frames](const Detection& d) { return d.frame >= frames; };
  if (std::any_of(in->detections.begin(), in->detections.end(), past)) {
    if (!allow_truncated) {
      throw InputError(block.detections_file,
                       fmt::format("holds detections past the video's last frame {}", frames - 1));
    }
    in->detections.erase(std::remove_if(in->detections.begin(), in->detections.end(), past),
                         in->detections.end());
  }
  if (in->hint && in->hint->frame >= frames) {
    throw InputError(block.hint_file + ":/frame",
                     fmt::format("hint frame {} is past the video's last frame {}", in->hint->frame,
                                 frames - 1));
  }
}

// Players, events and bat of one block from its pose input (when there is
// one and a hint), anchored at the block's own release estimate.
void TrackPlayers(const std::vector<cv::Mat>& frames, const Camera* cam,
                  const TrackerOptions& options, const BlockSideInputs& in, BlockTrack* block) {
  if (!in.poses) return;
  if (!in.hint) {
    spdlog::warn(
        "track {}: poses in {} but no start hint (<block>.hint.json or --hint): "
        "players not tracked",
        block->name, block->pose_file);
    return;
  }
  block->players = TrackPlay(frames, *in.poses, in.detections, *in.hint, block->fps,
                             block->release_frame, cam, options.players);
  const PlayTrack& p = *block->players;
  spdlog::info("track {}: pitcher in {} frames, batter in {}, bat in {}, first movement {}",
               block->name, p.pitcher ? p.pitcher->localized.NumFound() : 0,
               p.batter ? p.batter->localized.NumFound() : 0, p.bat.points.size(),
               p.first_movement.frame ? fmt::format("{}", *p.first_movement.frame) : "none");
}

// The ball and release of one block; its decoded grey frames go to
// `frames` for the players, who are tracked once every block's release is
// known (the multi-block fit's, when there is one).
BlockTrack TrackOneBlock(BlockTrack block, const Camera* cam, const std::string& cameras_file,
                         const TrackerOptions& options, bool allow_truncated,
                         DecodedVideoCache* decoded_videos, std::vector<cv::Mat>* frames_out) {
  const std::string& video = block.video;
  auto t0 = Clock::now();
  VideoInfo info;
  std::vector<cv::Mat>& frames = *frames_out;
  VideoReadOptions read_options;
  read_options.allow_truncated = allow_truncated;
  if (decoded_videos) {
    const std::shared_ptr<const DecodedVideo> cached = decoded_videos->Get(video, read_options);
    info = cached->info;
    frames = cached->grey_frames;  // shares the buffers, which nothing writes
  } else {
    frames = ReadVideoGrey(video, &info, read_options);
  }
  block.timings.decode_ms = MsSince(t0);
  if (cam) CheckVideoMatchesCamera(video, info, *cam, cameras_file);
  block.width = info.width;
  block.height = info.height;
  block.fps = cam ? cam->fps : info.fps;
  block.frame_count = info.frame_count;
  block.timings.frames = info.frame_count;
  block.has_camera = cam != nullptr;

  t0 = Clock::now();
  std::vector<std::vector<MotionCandidate>> path_candidates;
  const auto candidates = DetectMotionCandidates(
      frames, options.fmoc, options.extension.enabled ? &path_candidates : nullptr);
  block.timings.fmoc_ms = MsSince(t0);

  t0 = Clock::now();
  std::vector<BallTrack2d> tracks;
  if (options.gbcv.method == GbcvOptions::Method::kOnline) {
    BallTrack2d online = TrackBallOnline(candidates, options.gbcv);
    if (!online.points.empty()) tracks.push_back(std::move(online));
  } else {
    tracks = TrackAllBallCandidates(candidates, options.gbcv);
  }
  const PitchTrackChoice pitch = SelectPitchTrack(tracks, cam, options.pitch_selection);
  // The extension searches only along the pitch's own path, so it looks at
  // FMO-C's more permissive path candidates.
  block.ball = ExtendBallTrack(pitch.track, path_candidates, options.extension, options.gbcv,
                               &block.ball_extension);
  block.ball_selection = pitch.method;
  block.ball_tracks_found = static_cast<int>(tracks.size());
  block.timings.gbcv_ms = MsSince(t0);
  spdlog::info("track {}: {} frames, ball in {} frames ({} of {} tracks, {} added on its path)",
               block.name, block.frame_count, block.ball.points.size(), pitch.method, tracks.size(),
               block.ball_extension.Total());
  if (block.ball.points.empty()) {
    block.release_method = "none: no ball track";
    return block;
  }

  t0 = Clock::now();
  block.release_frame = block.ball.points.front().frame;
  block.release_method = "first_detection";
  if (cam) {
    std::vector<TimedPixel> timed;
    for (const auto& p : block.ball.points) {
      timed.push_back({cam->PixelMidTime(p.frame, p.pixel), p.pixel});
    }
    PlaneSpeedResult plane = EstimatePlaneSpeed(timed, *cam, std::nullopt, options.plane);
    const auto release =
        ReleaseTimeFromPlane(plane, options.fit.release_y_m, options.release.fit_points);
    const int release_frame = release ? cam->FrameAtTime(*release) : 0;
    if (release && (release_frame < 0 || release_frame >= block.frame_count)) {
      // Not an estimate: it never enters a mean (the block keeps the first
      // detection as its release, for the players).
      block.release_method = fmt::format(
          "first_detection (plane extrapolation refused: release at frame {}, outside the video "
          "[0, {}])",
          release_frame, block.frame_count - 1);
      block.plane = plane;
      block.single_camera_release_frame.reset();
      block.single_camera_release_method =
          fmt::format("refused: plane extrapolation put the release at frame {}, outside the video",
                      release_frame);
      block.timings.speed_ms = MsSince(t0);
      return block;
    }
    if (release) {
      block.release_time_s = *release;
      block.release_frame = release_frame;
      block.release_method = "plane_extrapolation";
      // The speed line evaluated at the estimated release, where its speed
      // must lie in the plausible range too (the same points and fit).
      plane = EstimatePlaneSpeed(timed, *cam, *release, options.plane);
    }
    block.plane = plane;
  }
  block.single_camera_release_frame = block.release_frame;
  block.single_camera_release_method = block.release_method;
  block.timings.speed_ms = MsSince(t0);
  return block;
}

}  // namespace

TrackResult RunTrackJob(const TrackJobInput& input, const TrackerOptions& options) {
  return RunTrackJob(input, TrackerOptionsSource::Fixed(options));
}

namespace {

// What the long work needs per block, found and checked before any decoding.
struct PreparedBlocks {
  std::vector<const Camera*> cameras;  // nullptr: uncalibrated
  std::vector<TrackerOptions> options;
  std::vector<BlockSideInputs> side_inputs;
};

// The camera of the block named `name` in `cameras` (nullptr without a
// calibration); InputError naming the video when the file has no such block.
const Camera* CameraOfVideo(const std::vector<Camera>& cameras, const std::string& name,
                            const std::string& video, const std::string& cameras_file) {
  if (cameras.empty()) return nullptr;
  const Camera* cam = FindCamera(cameras, name);
  if (!cam) {
    std::string names;
    for (const auto& c : cameras) names += (names.empty() ? "" : ", ") + c.name;
    throw InputError(video, fmt::format("no block named \"{}\" in {}; expected the video's file "
                                        "stem to be one of: {}",
                                        name, cameras_file, names));
  }
  return cam;
}

// Every input checked before the long work: block names and cameras, the
// videos against them, each block's options (resolved for its camera) and
// side files. Fills result->blocks with their names, files and options.
PreparedBlocks PrepareBlocks(const TrackJobInput& input, const TrackerOptionsSource& source,
                             const std::vector<Camera>& cameras, PlayIdentity* identity,
                             TrackResult* result) {
  PreparedBlocks prepared;
  for (size_t index = 0; index < input.videos.size(); ++index) {
    const std::string& video = input.videos[index];
    BlockTrack block;
    block.name = std::filesystem::path(video).stem().string();
    block.video = video;
    block.pose_file = SideFile(input.openpose_files, index, video, ".openpose.json");
    block.detections_file = SideFile(input.detection_files, index, video, ".detections.json");
    block.hint_file = SideFile(input.hint_files, index, video, ".hint.json");
    const Camera* cam = CameraOfVideo(cameras, block.name, video, input.cameras_file);
    for (const auto& b : result->blocks) {
      if (b.name == block.name) {
        throw InputError(video, fmt::format("block \"{}\" given twice", block.name));
      }
    }
    const VideoInfo probe = ProbeVideo(video);
    if (cam) CheckVideoMatchesCamera(video, probe, *cam, input.cameras_file);
    std::optional<ViewBallThresholds> derived;
    prepared.options.push_back(source.Resolve(cam, &derived));
    prepared.options.back().CheckForBlock(block.name, cam ? cam->fps : probe.fps);
    const GbcvOptions& gbcv = prepared.options.back().gbcv;
    if (gbcv.confidence_threshold >= gbcv.slope_weight + gbcv.distance_weight) {
      spdlog::warn(
          "track {}: gbcv.confidence_threshold {:g} >= slope_weight + distance_weight ({:g}), "
          "the largest confidence: no ball triple can pass, no ball will be found",
          block.name, gbcv.confidence_threshold, gbcv.slope_weight + gbcv.distance_weight);
    }
    block.options = TrackerOptionsToJson(prepared.options.back());
    if (derived) block.view_defaults = ViewBallThresholdsToJson(*derived);
    prepared.side_inputs.push_back(ReadSideInputs(block, probe, identity));
    result->blocks.push_back(std::move(block));
    prepared.cameras.push_back(cam);
  }
  return prepared;
}

// The multi-block inputs: every calibrated block with a track, its camera
// (unsynchronised when `estimate_clocks` says so) and its observations.
struct FitInputs {
  std::vector<Camera> cameras;
  std::vector<size_t> block_index;  // into result->blocks
  std::vector<std::string> names;
  std::vector<BlockObservation> observations;
};

FitInputs CollectFitInputs(const std::vector<const Camera*>& block_cameras, bool estimate_clocks,
                           const TrackResult& result) {
  FitInputs in;
  for (size_t b = 0; b < result.blocks.size(); ++b) {
    if (!block_cameras[b] || result.blocks[b].ball.points.empty()) continue;
    const int index = static_cast<int>(in.cameras.size());
    in.cameras.push_back(*block_cameras[b]);
    if (estimate_clocks) in.cameras.back().clock_offset_known = false;
    in.block_index.push_back(b);
    in.names.push_back(result.blocks[b].name);
    for (const auto& p : result.blocks[b].ball.points) {
      in.observations.push_back({index, block_cameras[b]->PixelMidTime(p.frame, p.pixel), p.pixel});
    }
  }
  return in;
}

std::vector<BlockClock> ClocksOfFit(const FitInputs& in, const PitchFxFitResult& fit) {
  std::vector<BlockClock> clocks;
  for (size_t i = 0; i < in.cameras.size(); ++i) {
    BlockClock c;
    c.block = in.names[i];
    c.given_offset_s = in.cameras[i].clock_offset_s;
    if (i < fit.clock_offsets.size()) {
      const ClockOffsetEstimate& e = fit.clock_offsets[i];
      c.estimated = e.estimated;
      c.correction_s = e.correction_s;
      c.sd_s = e.sd_s;
      c.coarse_frames = e.coarse_frames;
    }
    c.offset_s = c.given_offset_s + c.correction_s;
    clocks.push_back(c);
  }
  return clocks;
}

// The physical fit of the observations on the reference clock.
PhysicalFitTrack FitPhysically(const std::vector<BlockObservation>& on_one_clock,
                               const FitInputs& in, const PitchFxFitResult& fit,
                               const NathanFitOptions& options) {
  const auto t0 = Clock::now();
  const NathanFitResult nathan = FitNathan(on_one_clock, in.cameras, fit.pitchfx, options);
  PhysicalFitTrack p;
  p.ok = nathan.ok;
  p.reason = nathan.reason;
  p.air_density_kg_m3 = options.air_density_kg_m3;
  p.spin_rate_transverse_rpm = nathan.spin_rate_transverse_rpm;
  p.spin_rate_transverse_sd_rpm = nathan.spin_rate_transverse_sd_rpm;
  p.spin_axis_deg = nathan.spin_axis_deg;
  p.spin_axis_sd_deg = nathan.spin_axis_sd_deg;
  p.spin_rate_gyro_rpm = nathan.spin_rate_gyro_rpm;
  p.spin_rate_gyro_sd_rpm = nathan.spin_rate_gyro_sd_rpm;
  p.spin_rad_s = nathan.spin_rad_s;
  if (nathan.ok) p.plate_crossing_m = nathan.CrossingAtY(options);
  p.rms_px = nathan.rms_px;
  p.fit_ms = MsSince(t0);
  return p;
}

// Statcast's columns of the fitted pitch. Its release is half a frame before
// the first moment a block saw the ball out of the hand (the earliest
// observation on the reference clock), when that is within 1 m in front of
// fit.release_y_m (54 ft); the release columns are empty otherwise.
StatcastPitch StatcastOfFit(const std::vector<BlockObservation>& on_one_clock, const FitInputs& in,
                            const PitchFxFitResult& fit,
                            const std::optional<PhysicalFitTrack>& physical, double release_y_m) {
  // A release seen at most this far in front of the nominal release distance.
  constexpr double max_release_gap_m = 1.0;
  PitchEstimate e;
  e.pitchfx = fit.pitchfx;
  e.covariance = fit.covariance;
  double first = std::numeric_limits<double>::infinity();
  double frame_s = 0;
  for (const BlockObservation& o : on_one_clock) {
    if (o.time_s < first) {
      first = o.time_s;
      frame_s = 1.0 / in.cameras[o.block].fps;
    }
  }
  // The ball left the hand during the frame before its first sighting:
  // uniform over that frame, so its middle, with that spread. A first
  // sighting far from the pitcher is no release: the release columns stay
  // empty rather than report a made-up extension.
  const double release = first - 0.5 * frame_s;
  if (fit.pitchfx.PositionAt(release).y() >= release_y_m - max_release_gap_m) {
    e.release_time_s = release;
    e.release_time_sd_s = frame_s / std::sqrt(12.0);
  }
  if (physical && physical->ok) {
    e.spin_rate_transverse_rpm = physical->spin_rate_transverse_rpm;
    e.spin_rate_transverse_sd_rpm = physical->spin_rate_transverse_sd_rpm;
    e.spin_axis_deg = physical->spin_axis_deg;
    e.spin_axis_sd_deg = physical->spin_axis_sd_deg;
  }
  return StatcastFromEstimate(e);
}

// The multi-block PITCHf/x fit on the pixels of every calibrated block with a
// track (when there are two or more), the clock offsets of unsynchronised
// blocks with it, then the physical fit and the Statcast columns. A
// successful fit gives those blocks its release; the estimated clocks are
// returned per block (by name) for the stages after it.
std::vector<BlockClock> FitAcrossBlocks(const std::vector<const Camera*>& block_cameras,
                                        const TrackerOptions& options, bool estimate_clocks,
                                        TrackResult* result) {
  const FitInputs in = CollectFitInputs(block_cameras, estimate_clocks, *result);
  if (in.cameras.size() < static_cast<size_t>(options.fit.min_blocks)) return {};
  const auto t0 = Clock::now();
  const PitchFxFitResult fit = FitPitchFx(in.observations, in.cameras, options.fit);
  MultiBlockTrack m;
  m.ok = fit.ok;
  m.reason = fit.reason;
  m.pitchfx = fit.pitchfx;
  m.observations = static_cast<int>(in.observations.size());
  m.blocks = in.names;
  m.rms_px = fit.rms_px;
  m.release_time_s = fit.release_time_s;
  m.release_speed_m_s = fit.release_speed_mps;
  m.clocks = ClocksOfFit(in, fit);
  if (fit.clock_reference >= 0) m.clock_reference = in.names[fit.clock_reference];
  m.fit_ms = MsSince(t0);
  if (fit.ok) {
    // Every observation on the reference clock, for the fits after this one.
    std::vector<BlockObservation> on_one_clock = in.observations;
    for (BlockObservation& o : on_one_clock) o.time_s += fit.clock_offsets[o.block].correction_s;
    if (options.physical_fit.enabled) {
      m.physical = FitPhysically(on_one_clock, in, fit, options.physical_fit);
    }
    m.statcast = StatcastOfFit(on_one_clock, in, fit, m.physical, options.fit.release_y_m);
  }
  result->multi_block = m;
  if (!fit.ok) return {};
  for (size_t i = 0; i < in.cameras.size(); ++i) {
    Camera on_reference_clock = in.cameras[i];
    on_reference_clock.clock_offset_s = m.clocks[i].offset_s;
    BlockTrack& block = result->blocks[in.block_index[i]];
    block.release_time_s = fit.release_time_s;
    block.release_frame = on_reference_clock.FrameAtTime(fit.release_time_s);
    block.release_method = "multi_block_fit";
  }
  return m.clocks;
}

}  // namespace

TrackResult RunTrackJob(const TrackJobInput& input, const TrackerOptionsSource& source) {
  // The options without a camera: uncalibrated blocks and the multi-block fit.
  const TrackerOptions options = source.Resolve(nullptr);
  options.Check();
  if (input.videos.empty()) throw InputError("track", "expected at least one video");
  std::vector<Camera> cameras;
  PlayIdentity identity;
  if (!input.cameras_file.empty()) {
    std::string play_id;
    cameras = ReadCamerasFile(input.cameras_file, &play_id);
    identity.Add(play_id, input.cameras_file);
  }
  TrackResult result;
  result.options = TrackerOptionsToJson(options);
  PreparedBlocks prepared = PrepareBlocks(input, source, cameras, &identity, &result);
  result.play_id = identity.id();

  std::vector<std::vector<cv::Mat>> block_frames(result.blocks.size());
  for (size_t b = 0; b < result.blocks.size(); ++b) {
    result.blocks[b] = TrackOneBlock(std::move(result.blocks[b]), prepared.cameras[b],
                                     input.cameras_file, prepared.options[b], input.allow_truncated,
                                     input.decoded_videos, &block_frames[b]);
    FitSideInputsToFrames(result.blocks[b], static_cast<int>(block_frames[b].size()),
                          input.allow_truncated, &prepared.side_inputs[b]);
  }
  const std::vector<BlockClock> clocks =
      FitAcrossBlocks(prepared.cameras, options, input.estimate_clock_offsets, &result);
  // The stages after the fit (the world leg height triangulates joints of
  // several blocks at one instant) see the clocks the fit estimated.
  for (const BlockClock& c : clocks) {
    for (Camera& camera : cameras) {
      if (camera.name == c.block) camera.clock_offset_s = c.offset_s;
    }
  }
  // The players last, with each block's final release frame: the batter's
  // event windows are anchored there, and a block's own estimate can be far
  // off (from behind home plate the plane extrapolation is useless).
  for (size_t b = 0; b < result.blocks.size(); ++b) {
    TrackPlayers(block_frames[b], prepared.cameras[b], prepared.options[b], prepared.side_inputs[b],
                 &result.blocks[b]);
    block_frames[b] = {};
  }
  std::vector<const PlayTrackingOptions*> play_options;
  std::vector<PlayTrack*> plays;
  for (size_t b = 0; b < result.blocks.size(); ++b) {
    play_options.push_back(&prepared.options[b].players);
    plays.push_back(result.blocks[b].players ? &*result.blocks[b].players : nullptr);
  }
  RefineBatterLegEventsInTheWorld(prepared.cameras, play_options, plays);
  return result;
}

}  // namespace lego
