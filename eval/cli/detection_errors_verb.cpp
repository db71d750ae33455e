#include <fmt/format.h>

#include <filesystem>

#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "eval/place/detection_error_model.h"
#include "eval/scoring/ball_scoring.h"
#include "eval/sets/render_cache.h"
#include "eval/sets/scene_set.h"
#include "eval/sets/set_scoring.h"
#include "tracker/core/json_reader.h"

namespace lego::cli {

namespace {

namespace fs = std::filesystem;

struct DetectionErrorArgs {
  std::vector<std::string> sets;
  std::string out, cache;
  CommonOptions common;
};

void RunDetectionErrors(const DetectionErrorArgs& args) {
  std::vector<DetectionSample> samples;
  int plays = 0, blocks = 0;
  const BallScoringOptions scoring;
  for (const std::string& file : args.sets) {
    const SceneSet set = LoadSceneSet(file);
    std::vector<std::vector<DetectionSample>> per_play(set.scenes.size());
    SetScoringOptions options;
    options.cache_dir = RenderCacheDir(args.cache);
    options.threads = args.common.threads;
    options.on_tracked = [&](int play, const Truth& truth, const TrackResult& track) {
      for (const BlockTrack& b : track.blocks) {
        for (const BlockTruth& bt : truth.blocks) {
          if (bt.name != b.name) continue;
          const auto s = DetectionSamplesOfBlock(bt, b.ball, scoring.max_distance_px,
                                                 scoring.min_visible_share);
          per_play[play].insert(per_play[play].end(), s.begin(), s.end());
        }
      }
    };
    const std::vector<ScoredPlay> scored = ScoreSceneSet(set, options);
    for (const auto& s : per_play) samples.insert(samples.end(), s.begin(), s.end());
    plays += static_cast<int>(scored.size());
    for (const ScoredPlay& p : scored) blocks += static_cast<int>(p.scores.at("blocks").size());
  }
  DetectionErrorModel model = FitDetectionErrorModel(samples, DetectionErrorModel{});
  model.provenance = {
      {"sets", args.sets}, {"plays", plays}, {"blocks", blocks}, {"frames", samples.size()}};
  model.Check();
  const fs::path parent = fs::path(args.out).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  WriteJsonFileAtomic(args.out, model.ToJson());
  fmt::print(
      "detection errors from {} frames of {} plays: per cell sigma_px / detect_share "
      "(frames)\n",
      samples.size(), plays);
  // A bin's range; the last holds everything from its lower edge up.
  auto bin_label = [](const std::vector<double>& edges, size_t i) {
    return i + 2 < edges.size() ? fmt::format("{:g}-{:g}", edges[i], edges[i + 1])
                                : fmt::format(">={:g}", edges[i]);
  };
  fmt::print("{:>12}", "radius\\blur");
  for (size_t b = 0; b + 1 < model.blur_edges_px.size(); ++b) {
    fmt::print("  {:>16}", bin_label(model.blur_edges_px, b));
  }
  fmt::print("\n");
  for (size_t r = 0; r < model.cells.size(); ++r) {
    fmt::print("{:>12}", bin_label(model.radius_edges_px, r));
    for (const auto& c : model.cells[r]) {
      fmt::print("  {:>16}",
                 c.frames ? fmt::format("{:.2f}/{:.2f} ({})", c.sigma_px, c.detect_share, c.frames)
                          : std::string("-"));
    }
    fmt::print("\n");
  }
  fmt::print("wrote {}\n", args.out);
}

}  // namespace

Action AddDetectionErrorsVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "detection-errors",
      "Measure the tracker's 2D ball detection error model that `place` uses: renders (through\n"
      "the cache) and tracks every play of the scene sets, and per frame with the ball visible\n"
      "in flight bins the ball's image radius and blur streak; per bin the share of frames\n"
      "detected (within the scoring distance) and the per-axis sd of the detections about the\n"
      "true centre. Writes legotracker.detection_error_model/1 to --out.");
  auto args = std::make_shared<DetectionErrorArgs>();
  cmd->add_option("sets", args->sets, "Scene sets (legotracker.scene_set/1)")->required();
  cmd->add_option("-o,--out", args->out, "Output model file")->required();
  cmd->add_option("--cache", args->cache, "Render cache folder (default: see `set --help`)");
  AddCommonOptions(*cmd, args->common);
  return [=] {
    ApplyThreadLimit(args->common.threads);
    RunDetectionErrors(*args);
  };
}

}  // namespace lego::cli
