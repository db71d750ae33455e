#include "eval/sets/render_cache.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "sim/render/render_job.h"
#include "sim/scene/scene.h"
#include "tracker/core/cameras_io.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/output_stage.h"

namespace lego {

namespace fs = std::filesystem;

std::string RenderCacheKey(const nlohmann::json& concrete_scene) {
  return fmt::format("{}-r{}", PlayIdOf(concrete_scene), kRenderOutputVersion);
}

namespace {

CachedRender DescribeEntry(const std::string& key, const fs::path& dir) {
  CachedRender out;
  out.key = key;
  out.dir = dir.string();
  out.cameras_file = (dir / "cameras.json").string();
  out.truth_file = (dir / "truth.json").string();
  for (const Camera& cam : ReadCamerasFile(out.cameras_file)) {
    out.videos.push_back((dir / (cam.name + ".mp4")).string());
  }
  return out;
}

// An entry is complete when its last-written file is there: the staging
// folder is renamed only after everything is written, so this is a guard
// against a folder made by hand, not against a partial render.
bool EntryComplete(const fs::path& dir) {
  return fs::is_regular_file(dir / "scene.json") && fs::is_regular_file(dir / "truth.json") &&
         fs::is_regular_file(dir / "cameras.json");
}

}  // namespace

CachedRender EnsureCachedRender(const std::string& cache_dir, const nlohmann::json& concrete_scene,
                                const std::string& source, int threads) {
  const std::string key = RenderCacheKey(concrete_scene);
  const fs::path entry = fs::path(cache_dir) / key;
  if (EntryComplete(entry)) return DescribeEntry(key, entry);

  Scene scene = ParseScene(concrete_scene, source);
  if (threads > 0) scene.render.num_threads = threads;
  std::error_code ec;
  fs::create_directories(cache_dir, ec);
  if (ec) throw InputError(cache_dir, "cannot create the render cache folder: " + ec.message());
  const fs::path staging =
      fs::path(cache_dir) / fmt::format(".{}.partial-{}", key, static_cast<long>(::getpid()));
  fs::remove_all(staging, ec);
  try {
    RunRenderJob(scene, staging.string());
    WriteJsonFileAtomic((staging / "scene.json").string(), concrete_scene);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  fs::rename(staging, entry, ec);
  if (ec) {
    // Another process finished the same entry first: keep theirs.
    fs::remove_all(staging, ec);
    if (!EntryComplete(entry)) {
      throw InputError(entry.string(), "cannot move the finished render into the cache");
    }
    return DescribeEntry(key, entry);
  }
  CachedRender out = DescribeEntry(key, entry);
  out.rendered_now = true;
  return out;
}

std::string RenderCacheDir(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* dir = std::getenv("LEGOTRACKER_CACHE"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    return (fs::path(xdg) / "legotracker" / "renders").string();
  }
  if (const char* home = std::getenv("HOME"); home && *home) {
    return (fs::path(home) / ".cache" / "legotracker" / "renders").string();
  }
  return (fs::temp_directory_path() / "legotracker-renders").string();
}

}  // namespace lego
