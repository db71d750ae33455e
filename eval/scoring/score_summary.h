#pragma once

// Scores of many plays aggregated per block and module: what `legotracker
// evaluate` prints. Reads the "legotracker.scores/1" documents that `score`
// and `run` write, one per play, and gives for every event the number of
// plays within a frame tolerance, for every per-frame module the pooled
// counts, and for every continuous error its mean, mean absolute value and
// RMS.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lego {

// Frame errors of one event over the plays.
// How far an event estimate may lie from the truth: a number of frames, or
// (seconds > 0) a time, turned into frames per block by the block's frame
// rate, so that 30 fps and 120 fps results compare on one time scale (the
// paper quotes 0.1 s).
struct EventTolerance {
  int frames = 0;
  double seconds = 0;
  bool InSeconds() const { return seconds > 0; }
  // |error_frames| within the tolerance at `fps` (used only in seconds; a
  // frame error e is within when |e| / fps <= seconds).
  bool Within(int error_frames, double fps) const;
  std::string ToString() const;  // "2" or "0.067s"
};

// "EVENT=FRAMES" or "EVENT=SECONDSs" (e.g. "first_movement=0.067s"): the
// event's name and tolerance. Throws InputError naming `arg` for anything
// else (a negative or non-finite value, a missing '=').
std::pair<std::string, EventTolerance> ParseEventTolerance(const std::string& arg);

struct EventSummary {
  std::string name;
  int tolerance_frames = 0;
  double tolerance_s = 0;  // > 0: the tolerance is this time, not tolerance_frames
  // Plays with a true event; of those the ones the tracker gave an estimate
  // for, and the ones whose |estimate - truth| <= tolerance_frames.
  int plays_with_truth = 0, estimated = 0, within = 0;
  // Plays with an estimate but no true event (e.g. a first step of a batter
  // who never ran).
  int false_estimates = 0;
  // Plays whose truth cannot judge an estimate (the score file marks the
  // event "scorable": false, e.g. the pitcher's legs out of view at his image
  // leg peak): in none of the counts above.
  int not_scorable = 0;
  // Over the estimated plays with truth (NaN when none).
  double mean_error_frames = 0, mean_abs_error_frames = 0;
  // within / plays_with_truth (NaN when no play has the event): a missed
  // event counts as outside the tolerance.
  double ShareWithin() const;
};

// A share pooled over plays: sum of `count` over sum of `total`.
struct CountSummary {
  std::string name;
  long count = 0, total = 0;
  int plays = 0;
  double Share() const;  // NaN when total == 0
};

// A continuous error over plays.
struct ValueSummary {
  std::string name;
  int plays = 0;
  double mean = 0, mean_abs = 0, rms = 0;  // NaN when plays == 0
};

// One camera block (by name) over all plays that have it.
struct BlockSummary {
  std::string name;
  int plays = 0;
  int plays_with_players = 0;
  std::vector<EventSummary> events;
  std::vector<CountSummary> counts;
  std::vector<ValueSummary> values;
};

struct ScoreSummary {
  std::vector<std::string> sources;  // the score files, in input order
  std::vector<BlockSummary> blocks;  // in order of first appearance
  ValueSummary multi_release_speed_error_mph, multi_start_speed_error_mph;
  // The multi-block pitch values beyond speed (clock offset error in frames,
  // plate location in inches, extension in feet, spin rate in percent, spin
  // axis in degrees), each over the plays that have it.
  std::vector<ValueSummary> multi_values;
  nlohmann::json ToJson() const;  // "legotracker.score_summary/1"
};

// Frame tolerance per event name. The defaults are the acceptance tolerances
// of the tracker issue: release frames +-1 (release_frame,
// single_camera_release_frame, release_from_arm), the pitcher's first
// movement +-2 (first_movement, first_movement_world, first_movement_run),
// the batter's events +-3
// (batter_leg_lift, batter_foot_down, batter_first_step).
std::map<std::string, EventTolerance> DefaultEventTolerances();

// DefaultEventTolerances with each of `args` (ParseEventTolerance, e.g. the
// repeated --tolerance of evaluate and ablate) over it. Throws InputError
// naming the argument, and listing the events, for an event not among them.
std::map<std::string, EventTolerance> EventTolerancesFromArgs(const std::vector<std::string>& args);

// Aggregates `scores` (parsed scores.json documents; `sources[i]` names
// scores[i] in error messages). Events missing from `tolerances` use 0
// frames. A tolerance in seconds needs each block's "fps" (score files
// written before it was stored have none: InputError).
// Throws InputError naming the source and the JSON path on a document that
// is not "legotracker.scores/1" or has a field of the wrong type. A score file
// without the per-event "events" object (written before it existed) counts a
// play for an event only when its *_error_frames field is a number.
ScoreSummary SummarizeScores(const std::vector<nlohmann::json>& scores,
                             const std::vector<std::string>& sources,
                             const std::map<std::string, EventTolerance>& tolerances);

// The table for the terminal: per block one line per event (within/plays,
// share, mean, mean |error|, missed, false), per count and per value.
std::string FormatScoreSummary(const ScoreSummary& summary);

// The score files under `paths`: a file is taken as is; a directory holding
// scores.json gives that file; any other directory gives the scores.json of
// its immediate subdirectories, sorted by name. Throws InputError for a path
// that does not exist or yields no score file.
std::vector<std::string> FindScoreFiles(const std::vector<std::string>& paths);

}  // namespace lego
