#pragma once

#include <Eigen/Core>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tracker/ball/gbcv.h"
#include "tracker/ball/plane_speed.h"
#include "tracker/ball/track_extension.h"
#include "tracker/core/pitchfx_model.h"
#include "tracker/fit3d/statcast_pitch.h"
#include "tracker/pipeline/play_tracking.h"

namespace lego {

// Wall-clock cost of each tracker stage on one block, milliseconds.
struct StageTimings {
  double decode_ms = 0;
  double fmoc_ms = 0;
  double gbcv_ms = 0;
  double speed_ms = 0;
  int frames = 0;
  double PerFrameMs() const {
    return frames ? (decode_ms + fmoc_ms + gbcv_ms + speed_ms) / frames : 0.0;
  }
  // Without decoding: what the tracker's options change.
  double TrackPerFrameMs() const { return frames ? (fmoc_ms + gbcv_ms + speed_ms) / frames : 0.0; }
};

// What the tracker found in one block's video.
struct BlockTrack {
  std::string name;   // block name (the video's file stem)
  std::string video;  // path as given
  int width = 0;
  int height = 0;
  double fps = 0;
  int frame_count = 0;
  bool has_camera = false;  // calibrated: metric results below are present
  BallTrack2d ball;
  // How `ball` was chosen among GBCV's tracks (PitchTrackChoice::method) and
  // how many tracks there were.
  std::string ball_selection;
  int ball_tracks_found = 0;
  // What ExtendBallTrack added to the chosen track.
  TrackExtensionStats ball_extension;
  // Best release estimate: from the multi-block fit when this block took part
  // in one, else this block's own estimate below.
  std::optional<int> release_frame;
  std::optional<double> release_time_s;
  std::string release_method;
  // This block alone: the ball track on the vertical plane extrapolated back
  // to the release distance (with a camera), else the first detection.
  std::optional<int> single_camera_release_frame;
  std::string single_camera_release_method;
  // Single-camera vertical-plane speed (the paper's approximation).
  std::optional<PlaneSpeedResult> plane;
  // Players, events, bat and glove, when the block had pose input and a hint.
  std::string pose_file, detections_file, hint_file;
  std::optional<PlayTrack> players;
  StageTimings timings;
  // The options this block was tracked with (TrackerOptionsToJson; they
  // differ between blocks by the camera-aware defaults), and those derived
  // thresholds with the ball image they came from (ViewBallThresholdsToJson;
  // null when none were derived).
  nlohmann::json options;
  nlohmann::json view_defaults;
};

// One block's clock in the multi-block fit.
struct BlockClock {
  std::string block;
  // True when the offset was estimated (cameras.json's clock_offset_known
  // false, or track --estimate-clock-offsets); otherwise used as given.
  bool estimated = false;
  double given_offset_s = 0;  // cameras.json's clock_offset_s
  double offset_s = 0;        // the offset used: given_offset_s + correction_s
  double correction_s = 0;
  double sd_s = std::numeric_limits<double>::quiet_NaN();  // of correction_s
  int coarse_frames = 0;  // the whole frames the coarse search chose
};

// The physical (Nathan) fit of the same observations: spin.
struct PhysicalFitTrack {
  bool ok = false;
  std::string reason;
  double air_density_kg_m3 = 0;
  double spin_rate_transverse_rpm = std::numeric_limits<double>::quiet_NaN();
  double spin_rate_transverse_sd_rpm = std::numeric_limits<double>::quiet_NaN();
  double spin_axis_deg = std::numeric_limits<double>::quiet_NaN();
  double spin_axis_sd_deg = std::numeric_limits<double>::quiet_NaN();
  // |gyro spin| and its sd (spin_model "full"; NaN otherwise): weakly
  // observable in the flight model only, through the drag and the lift's
  // saturation; in real air not at all.
  double spin_rate_gyro_rpm = std::numeric_limits<double>::quiet_NaN();
  double spin_rate_gyro_sd_rpm = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d spin_rad_s = Eigen::Vector3d::Zero();
  // Where the fitted flight crosses the front of the plate (x, z), m.
  Eigen::Vector2d plate_crossing_m =
      Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::vector<double> rms_px;  // per block of MultiBlockTrack::blocks
  double fit_ms = 0;
};

// The multi-block 3D fit (PITCHf/x nine parameters on all blocks' pixels).
struct MultiBlockTrack {
  bool ok = false;
  std::string reason;  // why not, when !ok
  PitchFx9 pitchfx;
  int observations = 0;
  std::vector<std::string> blocks;
  std::vector<double> rms_px;  // per block, same order as `blocks`
  double release_time_s = 0;
  double release_speed_m_s = 0;
  double fit_ms = 0;
  // The block whose clock the others were put on, and every block's clock.
  std::string clock_reference;
  std::vector<BlockClock> clocks;
  std::optional<PhysicalFitTrack> physical;
  // The pitch in Statcast's columns (absent when the fit failed): the row of
  // pitches.csv.
  std::optional<StatcastPitch> statcast;
};

// Output of `legotracker track` ("legotracker.track/1").
struct TrackResult {
  // The rendered play the inputs came from (cameras.json's and the side
  // files' "play_id"), "" for real footage; score and overlay refuse a truth
  // of another play.
  std::string play_id;
  std::vector<BlockTrack> blocks;
  std::optional<MultiBlockTrack> multi_block;
  // The options before any camera-aware default (what an uncalibrated block
  // gets and the multi-block fit uses), as JSON.
  nlohmann::json options;
};

nlohmann::json TrackResultToJson(const TrackResult& result);
// The rows of pitches.csv: one per pitch with a multi-block Statcast record
// (play_id, the fit's blocks joined by "+"); none without one.
std::vector<PitchesCsvRow> PitchesCsvRows(const TrackResult& result);
// Where `track` and `run` put pitches.csv: beside the track file.
std::string PitchesCsvPathBeside(const std::string& track_file);
// Reads what scoring needs back (tracks, release, speeds); errors name the path.
TrackResult TrackResultFromJson(const nlohmann::json& doc, const std::string& file);
TrackResult ReadTrackFile(const std::string& path);

}  // namespace lego
