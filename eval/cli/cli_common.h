#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "sim/scene/scene.h"
#include "tracker/pipeline/tracker_options_source.h"

namespace lego::cli {

// A check the user asked for did not pass (e.g. `regress` found a metric
// worse than its baseline): the CLI prints the message and exits 1.
class GateFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Options every heavy verb takes.
struct CommonOptions {
  int threads = -1;  // -1: all cores
};

void AddCommonOptions(CLI::App& cmd, CommonOptions& options);
// Caps TBB's worker count for the rest of the process (-1: leave as is).
void ApplyThreadLimit(int threads);
void ApplyCommonOptions(const CommonOptions& options, Scene* scene);

// Loads SCENE, or the embedded default scene when the path is empty.
Scene LoadSceneOrDefault(const std::string& path);

// Tracker options: defaults (camera-aware per block), overlaid by `base`
// (e.g. a scene's tracker_options), overlaid by the file at `path` when not
// empty. Throws InputError on a bad key in either.
// With `profile` not empty, the options start from that profile
// (--tracker-profile; it wins over a "profile" key in `base` or the file).
TrackerOptionsSource LoadTrackerOptions(const nlohmann::json& base, const std::string& base_where,
                                        const std::string& path, const std::string& profile = "");

// --tracker-profile NAME (tracker/pipeline/tracker_profiles.h).
void AddTrackerProfileOption(CLI::App& cmd, std::string& profile);

// Root seed of `sample`-style expansion: `seed` when `given` (must be >= 0),
// else the scene's own integer "seed" (1 when absent). Throws InputError
// naming --seed or the file's /seed.
uint64_t SamplingRootSeed(const nlohmann::json& scene, const std::string& file, bool given,
                          int64_t seed);

}  // namespace lego::cli
