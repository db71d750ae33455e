#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/scoring/ball_scoring.h"
#include "eval/scoring/pitch_scoring.h"
#include "eval/scoring/player_scoring.h"
#include "sim/truth/truth.h"
#include "tracker/pipeline/track_result.h"

namespace lego {

// One block's scores. Errors are estimate minus truth.
struct BlockScores {
  std::string name;
  double fps = 0;  // the block's frame rate (truth's), for tolerances in seconds
  BallDetectionScore ball;
  int release_frame_truth = -1;
  std::optional<int> release_frame_estimate;
  std::optional<int> release_frame_error;
  std::optional<int> single_camera_release_frame_error;  // this block's own estimate
  std::optional<double> plane_release_speed_mph;         // the paper's single-camera estimate
  std::optional<double> plane_release_speed_error_mph;
  // Not in ToJson (timings stay in track.json), so identical runs give
  // identical scores.json bytes; the terminal table shows it.
  double track_ms_per_frame = 0;
  // When the block was tracked with pose input.
  std::optional<PlayerModuleScores> players;
};

// Scores of one play ("legotracker.scores/1").
struct PlayScores {
  std::string play_id;  // the truth's; `evaluate` counts each play once
  std::vector<BlockScores> blocks;
  double truth_release_speed_mph = 0;
  double truth_start_speed_mph = 0;  // PITCHf/x start speed (y = 50 ft) of the true flight
  std::optional<double> multi_release_speed_mph;  // multi-block 3D fit
  std::optional<double> multi_release_speed_error_mph;
  std::optional<double> multi_start_speed_mph;
  std::optional<double> multi_start_speed_error_mph;
  // Clocks, plate location, extension and spin of the multi-block fit.
  std::optional<PitchScores> pitch;
  nlohmann::json ToJson() const;
};

// Refuses (InputError naming the files) a track that cannot be of the truth's
// play: no blocks, another play_id, or a block whose size, fps or frame count
// differs from the rendered one. `score` calls it before ScorePlay.
void CheckTrackMatchesTruth(const Truth& truth, const std::string& truth_file,
                            const TrackResult& track, const std::string& track_file);

// Matches the track to the truth block by block name. Throws InputError when
// a tracked block is not in the truth.
PlayScores ScorePlay(const Truth& truth, const TrackResult& track,
                     const BallScoringOptions& options);

// A short fixed-width table for the terminal: per block F1, release-frame
// error, plane speed; then the multi-block speed; every speed beside truth.
std::string FormatScoreTable(const PlayScores& scores);

}  // namespace lego
