#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "sim/scene/play.h"
#include "sim/scene/play_statistics.h"
#include "sim/scene/scene.h"
#include "sim/scene/scene_sampling.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"

namespace lego::cli {
namespace {

namespace fs = std::filesystem;

// The scene files PATHS name: files as given, directories as their *.json
// files in name order.
std::vector<std::string> SceneFiles(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> in_dir;
      for (const auto& entry : fs::directory_iterator(p)) {
        if (entry.is_regular_file() && entry.path().extension() == ".json") {
          in_dir.push_back(entry.path().string());
        }
      }
      if (in_dir.empty()) throw InputError(p, "expected a directory holding scene *.json files");
      std::sort(in_dir.begin(), in_dir.end());
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else if (fs::is_regular_file(p, ec)) {
      files.push_back(p);
    } else {
      throw InputError(p, "expected a scene file or a directory of scene files; none exists");
    }
  }
  return files;
}

}  // namespace

Action AddStatsVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "stats",
      "Simulate plays without rendering and summarise them per pitch type and pitching\n"
      "position: release speed, spin, induced vertical and horizontal break (release to plate,\n"
      "Statcast style, arm side negative) and PITCHf/x pfx, first movement to release and\n"
      "flight time, each as mean ± sd beside the Statcast means of REFERENCE.md; then checks\n"
      "the true event order of every play. PATHS are scene files or directories of them (the\n"
      "output of `sample`); with --count, PATHS is one scene with distributions, expanded in\n"
      "memory exactly as `sample --count N` would.");
  auto paths = std::make_shared<std::vector<std::string>>();
  auto count = std::make_shared<int>(0);
  auto seed = std::make_shared<int64_t>(0);
  auto out_file = std::make_shared<std::string>();
  cmd->add_option("paths", *paths, "Scene files or directories of scene files")->required();
  auto* count_option =
      cmd->add_option("-n,--count", *count, "Expand one scene with distributions into N plays");
  auto* seed_option =
      cmd->add_option("-s,--seed", *seed, "Sampling seed with --count (default: the scene's seed)");
  cmd->add_option("-o,--out", *out_file, "Also write every play and group as JSON here");
  return [=] {
    std::vector<std::pair<std::string, nlohmann::json>> docs;
    if (count_option->count() > 0) {
      if (*count < 1) throw InputError("--count", "expected an integer >= 1");
      if (paths->size() != 1) {
        throw InputError(
            "--count",
            fmt::format("expected exactly one scene file to expand, got {} paths", paths->size()));
      }
      const std::string& file = paths->front();
      const nlohmann::json family = ReadJsonFile(file);
      const uint64_t root = SamplingRootSeed(family, file, seed_option->count() > 0, *seed);
      for (int i = 0; i < *count; ++i) {
        // At most 63 bytes, as the char[64] buffer this replaced held (a
        // longer path is cut short; kept so the output does not change).
        docs.emplace_back(fmt::format("{}#{:04d}", file, i).substr(0, 63),
                          SampleConcreteScene(family, root, i, file));
      }
    } else {
      for (const std::string& f : SceneFiles(*paths)) docs.emplace_back(f, ReadJsonFile(f));
    }
    std::vector<PlaySummary> plays;
    for (size_t i = 0; i < docs.size(); ++i) {
      const Scene scene = ParseScene(docs[i].second, docs[i].first);
      plays.push_back(SummarisePlay(scene, Play(scene)));
      if ((i + 1) % 50 == 0 && i + 1 < docs.size()) {
        spdlog::info("simulated {} of {} plays", i + 1, docs.size());
      }
    }
    const std::vector<PlayGroupStats> groups = GroupPlays(plays);
    std::printf("%s", FormatPlayStatistics(plays, groups).c_str());
    if (!out_file->empty()) {
      WriteJsonFileAtomic(*out_file, PlayStatisticsToJson(plays, groups));
      std::printf("wrote %s\n", out_file->c_str());
    }
  };
}

}  // namespace lego::cli
