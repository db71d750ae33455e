#pragma once

// Renders kept on disk so that a set is rendered once and tracked many times
// (regress, tune). An entry is the folder CACHE/<key>/ with what `render`
// writes (videos, truth.json, cameras.json, side files) and the concrete
// scene as scene.json. The key is the play id of the concrete scene (a hash
// of its JSON) and the renderer's output version, so a changed scene or
// renderer never reuses a stale render. Entries appear atomically (rendered
// into a hidden staging folder, then renamed), so a killed render leaves no
// half entry and two processes filling one cache do not corrupt it.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lego {

// Bump whenever the renderer's output for a given scene changes (pixels,
// encoding, truth or side-file contents): old cache entries then miss.
inline constexpr int kRenderOutputVersion =
    3;  // 2: truth ball visible_share; 3: truth spin, plate crossing, block clocks

struct CachedRender {
  std::string key;
  std::string dir;
  std::vector<std::string> videos;  // <dir>/<block>.mp4, in the scene's block order
  std::string cameras_file, truth_file;
  bool rendered_now = false;  // false: found in the cache
};

// "<play id>-r<version>".
std::string RenderCacheKey(const nlohmann::json& concrete_scene);

// The cache entry of `concrete_scene`, rendering it first when missing.
// `source` names the scene in errors; `threads` caps the renderer (-1: all
// cores). Throws InputError for a scene that does not parse (naming
// `source`) or a cache folder that cannot be written.
CachedRender EnsureCachedRender(const std::string& cache_dir, const nlohmann::json& concrete_scene,
                                const std::string& source, int threads);

// The cache folder: `given` when not empty (a --cache option), else
// $LEGOTRACKER_CACHE, else $XDG_CACHE_HOME/legotracker/renders, else
// ~/.cache/legotracker/renders.
std::string RenderCacheDir(const std::string& given);

}  // namespace lego
