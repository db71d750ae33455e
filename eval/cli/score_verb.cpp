#include "eval/cli/verbs.h"
#include "eval/scoring/play_scores.h"
#include "tracker/core/json_reader.h"

namespace lego::cli {

Action AddScoreVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "score",
      "Score a track.json against a truth.json: ball precision/recall/F1 per block\n"
      "(a detection counts within --max-distance-px of the true streak), release-frame\n"
      "error, single-camera and multi-block speed errors. Writes scores.json.");
  auto truth = std::make_shared<std::string>();
  auto track = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto scoring = std::make_shared<BallScoringOptions>();
  cmd->add_option("--truth", *truth, "truth.json written by render")->required();
  cmd->add_option("--track", *track, "track.json written by track")->required();
  cmd->add_option("-o,--out", *out, "Output scores file (default: print only)");
  cmd->add_option("--max-distance-px", scoring->max_distance_px,
                  "Match distance to the true streak, px")
      ->capture_default_str();
  return [=] {
    const Truth truth_doc = ReadTruthFile(*truth);
    const TrackResult track_doc = ReadTrackFile(*track);
    CheckTrackMatchesTruth(truth_doc, *truth, track_doc, *track);
    const PlayScores scores = ScorePlay(truth_doc, track_doc, *scoring);
    if (!out->empty()) WriteJsonFileAtomic(*out, scores.ToJson());
    std::printf("%s", FormatScoreTable(scores).c_str());
  };
}

}  // namespace lego::cli
