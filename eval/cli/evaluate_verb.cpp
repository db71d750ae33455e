#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "eval/cli/verbs.h"
#include "eval/scoring/score_summary.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"

namespace lego::cli {

Action AddEvaluateVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "evaluate",
      "Aggregate the scores of many plays: per block, every event's plays within its frame\n"
      "tolerance (a missed event counts as outside), mean and mean |error|; pooled shares\n"
      "(ball, bat, glove, right person); means of continuous errors. PATHs are scores.json\n"
      "files, run folders holding one, or folders of run folders.");
  auto paths = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto tolerance_args = std::make_shared<std::vector<std::string>>();
  cmd->add_option("paths", *paths, "scores.json files or folders")->required();
  cmd->add_option("-o,--out", *out, "Write the summary JSON here (legotracker.score_summary/1)");
  cmd->add_option("--tolerance", *tolerance_args,
                  "EVENT=FRAMES or EVENT=SECONDSs, overriding a default tolerance (repeatable),\n"
                  "e.g. batter_first_step=12 or first_movement=0.067s (a time is turned into\n"
                  "frames by each block's frame rate, so 30 and 120 fps compare on one scale)");
  return [=] {
    const std::map<std::string, EventTolerance> tolerances =
        EventTolerancesFromArgs(*tolerance_args);
    const std::vector<std::string> files = FindScoreFiles(*paths);
    std::vector<nlohmann::json> docs;
    // Each play once: the same file reached twice (given twice, or as a file
    // and inside a folder) or two scores of one play would count it twice.
    std::map<std::string, std::string> seen_files, seen_plays;
    for (const std::string& f : files) {
      std::error_code ec;
      const std::string canonical = std::filesystem::weakly_canonical(f, ec).string();
      const auto [file_it, new_file] = seen_files.emplace(ec ? f : canonical, f);
      if (!new_file) {
        throw InputError(
            f, "given twice (also as " + file_it->second + "); expected each scores file once");
      }
      docs.push_back(ReadJsonFile(f));
      const nlohmann::json& doc = docs.back();
      if (doc.is_object() && doc.contains("play_id") && doc["play_id"].is_string()) {
        const auto [play_it, new_play] = seen_plays.emplace(doc["play_id"].get<std::string>(), f);
        if (!new_play) {
          throw InputError(f + ":/play_id", "play " + play_it->first + " is scored in " +
                                                play_it->second + " too; expected each play once");
        }
      }
    }
    const ScoreSummary summary = SummarizeScores(docs, files, tolerances);
    if (!out->empty()) WriteJsonFileAtomic(*out, summary.ToJson());
    std::printf("%s", FormatScoreSummary(summary).c_str());
  };
}

}  // namespace lego::cli
