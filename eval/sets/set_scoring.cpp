#include "eval/sets/set_scoring.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>

#include "eval/scoring/play_scores.h"
#include "eval/sets/render_cache.h"
#include "sim/truth/truth.h"
#include "tracker/core/input_error.h"
#include "tracker/pipeline/track_job.h"

namespace lego {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The scene's own tracker_options first, then the set-wide overlays.
TrackerOptionsSource PlayOptions(const SetScene& play, const SetScoringOptions& options) {
  TrackerOptionsSource source;
  if (play.scene.is_object() && play.scene.contains("tracker_options")) {
    source.Overlay(play.scene["tracker_options"], play.source + " (tracker_options)");
  }
  for (const TrackerOptionsOverlay& o : options.overlays) source.Overlay(o.doc, o.where);
  return source;
}

}  // namespace

std::vector<ScoredPlay> ScoreSceneSet(const SceneSet& set, const SetScoringOptions& options) {
  std::vector<ScoredPlay> out;
  const auto t0 = Clock::now();
  int rendered = 0;
  for (size_t i = 0; i < set.scenes.size(); ++i) {
    const SetScene& play = set.scenes[i];
    const CachedRender render =
        EnsureCachedRender(options.cache_dir, play.scene, play.source, options.threads);
    rendered += render.rendered_now ? 1 : 0;
    TrackJobInput input;
    input.videos = render.videos;
    input.cameras_file = render.cameras_file;
    const TrackResult track = RunTrackJob(input, PlayOptions(play, options));
    const Truth truth = ReadTruthFile(render.truth_file);
    ScoredPlay scored;
    scored.name = play.name;
    scored.source = play.source;
    scored.render_key = render.key;
    scored.rendered_now = render.rendered_now;
    scored.scores = ScorePlay(truth, track, options.scoring).ToJson();
    scored.timings = nlohmann::json::object();
    for (const BlockTrack& b : track.blocks) {
      scored.timings[b.name] = {{"decode_ms", b.timings.decode_ms},
                                {"fmoc_ms", b.timings.fmoc_ms},
                                {"gbcv_ms", b.timings.gbcv_ms},
                                {"per_frame_ms", b.timings.PerFrameMs()}};
    }
    out.push_back(std::move(scored));
    const double elapsed = SecondsSince(t0);
    const double eta = elapsed / static_cast<double>(i + 1) * (set.scenes.size() - i - 1);
    spdlog::info("set {}: play {}/{} ({}) done, {} rendered so far, {:.0f} s elapsed, ETA {:.0f} s",
                 set.file, i + 1, set.scenes.size(), play.name, rendered, elapsed, eta);
  }
  return out;
}

ScoreSummary SummarizeScoredPlays(const std::vector<ScoredPlay>& plays) {
  std::vector<nlohmann::json> scores;
  std::vector<std::string> sources;
  for (const ScoredPlay& p : plays) {
    scores.push_back(p.scores);
    sources.push_back(p.name);
  }
  return SummarizeScores(scores, sources, DefaultEventTolerances());
}

}  // namespace lego
