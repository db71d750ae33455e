#include "eval/cli/cli_common.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include "tracker/core/json_reader.h"
#include "tracker/pipeline/tracker_profiles.h"

namespace lego::cli {

void AddCommonOptions(CLI::App& cmd, CommonOptions& options) {
  cmd.add_option("-j,--threads", options.threads,
                 "Worker threads (-1: all cores). Results do not depend on it.")
      ->check(CLI::Range(-1, 1024));
}

void ApplyThreadLimit(int threads) {
  if (threads == 0 || threads < -1) throw InputError("--threads", "expected -1 or a count >= 1");
  if (threads > 0) {
    static std::unique_ptr<tbb::global_control> control;
    control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<size_t>(threads));
  }
}

void ApplyCommonOptions(const CommonOptions& options, Scene* scene) {
  ApplyThreadLimit(options.threads);
  if (options.threads > 0) scene->render.num_threads = options.threads;
}

Scene LoadSceneOrDefault(const std::string& path) {
  if (!path.empty()) return LoadScene(path);
  spdlog::info("no scene given: using the embedded default scene (scenes/default.json)");
  const std::string name = "<embedded default.json>";
  return ParseScene(ParseJsonText(EmbeddedDefaultSceneText(), name), name);
}

TrackerOptionsSource LoadTrackerOptions(const nlohmann::json& base, const std::string& base_where,
                                        const std::string& path, const std::string& profile) {
  TrackerOptionsSource source;
  if (!profile.empty()) source.profile = profile;
  source.Overlay(base, base_where);
  if (!path.empty()) source.Overlay(ReadJsonFile(path), path);
  // Bad keys fail now, before any long work, naming their file.
  source.Resolve(nullptr);
  return source;
}

void AddTrackerProfileOption(CLI::App& cmd, std::string& profile) {
  cmd.add_option("--tracker-profile", profile,
                 "Start from this tracker profile: \"default\" (this project's options; ball\n"
                 "thresholds camera-aware per block) or \"paper\" (the published method as its\n"
                 "authors' code runs it; scenes/profiles/paper.json). Options files and a scene's\n"
                 "tracker_options still apply over it; a \"profile\" key in them is ignored");
}

uint64_t SamplingRootSeed(const nlohmann::json& scene, const std::string& file, bool given,
                          int64_t seed) {
  if (given) {
    if (seed < 0) {
      throw InputError("--seed", fmt::format("expected an integer >= 0, got {}", seed));
    }
    return static_cast<uint64_t>(seed);
  }
  if (!scene.is_object() || !scene.contains("seed")) return 1;
  const nlohmann::json& s = scene["seed"];
  if (!s.is_number_integer() || (!s.is_number_unsigned() && s.get<int64_t>() < 0)) {
    throw InputError(
        file + ":/seed",
        "expected an integer >= 0 to seed the sampling (or pass --seed), got " + s.dump());
  }
  return s.get<uint64_t>();
}

}  // namespace lego::cli
