#include <spdlog/spdlog.h>

#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "eval/sets/render_cache.h"
#include "eval/sets/scene_set.h"

namespace lego::cli {

Action AddSetVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "set",
      "Scene sets (legotracker.scene_set/1: scene families with seeds and counts, or scene\n"
      "files, each optionally patched) and their render cache.\n"
      "  set render SET [--cache DIR]  renders every play of SET that the cache lacks\n"
      "  set list SET                  prints each play's name, cache key and source\n"
      "The cache key is the play id of the concrete scene and the renderer's output version,\n"
      "so a changed scene or renderer renders anew. Default cache: $LEGOTRACKER_CACHE, else\n"
      "$XDG_CACHE_HOME/legotracker/renders, else ~/.cache/legotracker/renders.");
  cmd->require_subcommand(1);
  auto set_file = std::make_shared<std::string>();
  auto cache = std::make_shared<std::string>();
  auto common = std::make_shared<CommonOptions>();
  auto* render = cmd->add_subcommand("render", "Render every play of SET missing from the cache");
  render->add_option("set", *set_file, "Scene set file")->required();
  render->add_option("--cache", *cache, "Render cache folder (default: see `set --help`)");
  AddCommonOptions(*render, *common);
  auto* list = cmd->add_subcommand("list", "Print each play of SET: name, cache key, source");
  list->add_option("set", *set_file, "Scene set file")->required();
  list->add_option("--cache", *cache, "Render cache folder, to show which plays are cached");
  return [=] {
    ApplyThreadLimit(common->threads);
    const std::string cache_dir = RenderCacheDir(*cache);
    const SceneSet set = LoadSceneSet(*set_file);
    if (list->parsed()) {
      for (const SetScene& s : set.scenes) {
        const std::string key = RenderCacheKey(s.scene);
        const bool cached = std::filesystem::is_directory(std::filesystem::path(cache_dir) / key);
        std::printf("%s  %s  %s  %s\n", s.name.c_str(), key.c_str(), cached ? "cached" : "missing",
                    s.source.c_str());
      }
      return;
    }
    int rendered = 0;
    for (size_t i = 0; i < set.scenes.size(); ++i) {
      const SetScene& s = set.scenes[i];
      const CachedRender r = EnsureCachedRender(cache_dir, s.scene, s.source, common->threads);
      rendered += r.rendered_now ? 1 : 0;
      spdlog::info("set render: {}/{} {} {} ({})", i + 1, set.scenes.size(), s.name,
                   r.rendered_now ? "rendered" : "cached", r.key);
    }
    std::printf("%zu plays in %s: %d rendered, %zu already cached\n", set.scenes.size(),
                cache_dir.c_str(), rendered, set.scenes.size() - rendered);
  };
}

}  // namespace lego::cli
