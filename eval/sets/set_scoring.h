#pragma once

// Tracks and scores every play of a scene set on its cached renders: the
// shared first half of `regress` and `tune`. Renders only what the cache
// misses; never reads a timing into the scores, so the same set, options and
// code give the same scores bytes.

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/scoring/ball_scoring.h"
#include "eval/scoring/score_summary.h"
#include "eval/sets/scene_set.h"
#include "sim/truth/truth.h"
#include "tracker/core/decoded_video_cache.h"
#include "tracker/pipeline/track_result.h"
#include "tracker/pipeline/tracker_options_source.h"

namespace lego {

struct SetScoringOptions {
  std::string cache_dir;  // the render cache (eval/sets/render_cache.h)
  // Applied over each scene's own "tracker_options", in order (e.g. an
  // --tracker-options file).
  std::vector<TrackerOptionsOverlay> overlays;
  // --tracker-profile: every play starts from this profile (TrackerOptionsSource::profile).
  std::optional<std::string> profile;
  // Renderer threads, and how many plays are tracked at once (-1: all
  // cores). Scores do not depend on it.
  int threads = -1;
  BallScoringOptions scoring;
  // Keeps every play's decoded frames for the next call (tune's trials);
  // null: decode each time.
  DecodedVideoCache* decoded_videos = nullptr;
  // Called once per play with its set index, truth and track, from the
  // thread that tracked it (calls for different plays may run at once).
  std::function<void(int play, const Truth& truth, const TrackResult& track)> on_tracked;
};

struct ScoredPlay {
  std::string name;        // SetScene::name
  std::string source;      // the set entry it came from
  std::string render_key;  // its cache entry
  bool rendered_now = false;
  nlohmann::json scores;   // "legotracker.scores/1", no timings
  nlohmann::json timings;  // per block: track.json's timings_ms
};

// Plays in set order: first every missing render (one at a time, each on
// `threads`), then the plays tracked and scored on up to `threads` at once.
// Throws InputError naming the play's set entry for a scene that does not
// parse or options that do not suit its blocks.
std::vector<ScoredPlay> ScoreSceneSet(const SceneSet& set, const SetScoringOptions& options);

// The `evaluate` summary of the scored plays, with the default event
// tolerances.
ScoreSummary SummarizeScoredPlays(const std::vector<ScoredPlay>& plays);
// ... with these event tolerances (evaluate --tolerance).
ScoreSummary SummarizeScoredPlays(const std::vector<ScoredPlay>& plays,
                                  const std::map<std::string, EventTolerance>& tolerances);

}  // namespace lego
