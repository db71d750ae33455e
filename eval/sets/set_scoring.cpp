#include "eval/sets/set_scoring.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>

#include "eval/scoring/play_scores.h"
#include "eval/sets/render_cache.h"
#include "eval/sets/scene_air_density.h"
#include "sim/truth/truth.h"
#include "tracker/core/elapsed.h"
#include "tracker/core/input_error.h"
#include "tracker/core/parallel.h"
#include "tracker/pipeline/track_job.h"

namespace lego {

namespace {

using Clock = std::chrono::steady_clock;

// The scene's own tracker_options first, then the set-wide overlays.
TrackerOptionsSource PlayOptions(const SetScene& play, const SetScoringOptions& options) {
  TrackerOptionsSource source;
  source.profile = options.profile;
  source.Overlay(AirDensityOverlay(ParseScene(play.scene, play.source)),
                 play.source + " (weather)");
  if (play.scene.is_object() && play.scene.contains("tracker_options")) {
    source.Overlay(play.scene["tracker_options"], play.source + " (tracker_options)");
  }
  for (const TrackerOptionsOverlay& o : options.overlays) source.Overlay(o.doc, o.where);
  return source;
}

}  // namespace

std::vector<ScoredPlay> ScoreSceneSet(const SceneSet& set, const SetScoringOptions& options) {
  const auto t0 = Clock::now();
  const int num_plays = static_cast<int>(set.scenes.size());
  std::vector<CachedRender> renders;
  int rendered = 0;
  for (const SetScene& play : set.scenes) {
    renders.push_back(
        EnsureCachedRender(options.cache_dir, play.scene, play.source, options.threads));
    rendered += renders.back().rendered_now ? 1 : 0;
  }
  if (rendered > 0) {
    spdlog::info("set {}: {} of {} plays rendered in {:.0f} s", set.file, rendered, num_plays,
                 SecondsSince(t0));
  }
  std::vector<ScoredPlay> out(num_plays);
  std::atomic<int> done{0};
  const auto t1 = Clock::now();
  ParallelRunner runner(options.threads);
  runner.For(0, num_plays, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const SetScene& play = set.scenes[i];
      const CachedRender& render = renders[i];
      TrackJobInput input;
      input.videos = render.videos;
      input.cameras_file = render.cameras_file;
      input.decoded_videos = options.decoded_videos;
      const TrackResult track = RunTrackJob(input, PlayOptions(play, options));
      const Truth truth = ReadTruthFile(render.truth_file);
      if (options.on_tracked) options.on_tracked(i, truth, track);
      ScoredPlay& scored = out[i];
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
                                  {"per_frame_ms", b.timings.PerFrameMs()},
                                  {"track_per_frame_ms", b.timings.TrackPerFrameMs()}};
      }
      const int finished = ++done;
      const double elapsed = SecondsSince(t1);
      const double eta = elapsed / finished * (num_plays - finished);
      spdlog::info("set {}: {}/{} plays tracked ({} just now), {:.0f} s, ETA {:.0f} s", set.file,
                   finished, num_plays, play.name, elapsed, eta);
    }
  });
  return out;
}

ScoreSummary SummarizeScoredPlays(const std::vector<ScoredPlay>& plays) {
  return SummarizeScoredPlays(plays, DefaultEventTolerances());
}

ScoreSummary SummarizeScoredPlays(const std::vector<ScoredPlay>& plays,
                                  const std::map<std::string, EventTolerance>& tolerances) {
  std::vector<nlohmann::json> scores;
  std::vector<std::string> sources;
  for (const ScoredPlay& p : plays) {
    scores.push_back(p.scores);
    sources.push_back(p.name);
  }
  return SummarizeScores(scores, sources, tolerances);
}

}  // namespace lego
