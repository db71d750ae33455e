#include "eval/sets/scene_set.h"

#include <fmt/format.h>

#include <filesystem>

#include "sim/scene/scene_sampling.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"

namespace lego {

namespace {

// Concrete scenes in one entry at most: a set is scored play by play, and
// a typo of an extra digit should not start a day of rendering.
constexpr int kMaxEntryCount = 10000;

std::string ResolveBeside(const std::string& set_file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return p.string();
  return (std::filesystem::path(set_file).parent_path() / p).lexically_normal().string();
}

nlohmann::json ReadPatchedScene(const JsonView& entry, const std::string& key,
                                const std::string& set_file) {
  const std::string path = ResolveBeside(set_file, entry.String(key));
  if (!std::filesystem::is_regular_file(path)) {
    entry.Fail(key, fmt::format("expected a scene file, but {} does not exist", path));
  }
  nlohmann::json scene = ReadJsonFile(path);
  if (entry.Has("patch")) {
    const JsonView patch = entry.Object("patch");
    scene.merge_patch(patch.value());
  }
  return scene;
}

}  // namespace

SceneSet SceneSetFromJson(const nlohmann::json& doc, const std::string& file) {
  const JsonView root(doc, file);
  if (!doc.is_object()) root.Fail("", "expected a JSON object (legotracker.scene_set/1)");
  root.RequireFormat("legotracker.scene_set/1");
  root.RequireOnlyKeys({"format", "description", "scenes"});
  SceneSet set;
  set.file = file;
  const JsonView entries = root.Array("scenes");
  if (entries.Size() == 0) root.Fail("scenes", "expected at least one entry");
  for (size_t e = 0; e < entries.Size(); ++e) {
    const JsonView entry = entries.Element(e);
    const std::string source = entry.Where();
    if (entry.Has("family") == entry.Has("scene")) {
      entry.Fail("",
                 "expected exactly one of \"family\" (with \"seed\" and \"count\") and "
                 "\"scene\"");
    }
    if (entry.Has("family")) {
      entry.RequireOnlyKeys({"family", "seed", "count", "patch", "description"});
      const nlohmann::json family = ReadPatchedScene(entry, "family", file);
      const int seed = entry.Int("seed");
      if (seed < 0) entry.Fail("seed", "expected an integer >= 0");
      const int count = entry.PositiveInt("count");
      if (count > kMaxEntryCount) {
        entry.Fail("count", fmt::format("expected at most {} scenes per entry", kMaxEntryCount));
      }
      for (int i = 0; i < count; ++i) {
        set.scenes.push_back(
            {fmt::format("e{}_{:04d}", e, i),
             SampleConcreteScene(family, static_cast<uint64_t>(seed), i, entry.String("family")),
             fmt::format("{} (draw {})", source, i)});
      }
    } else {
      entry.RequireOnlyKeys({"scene", "patch", "description"});
      nlohmann::json scene = ReadPatchedScene(entry, "scene", file);
      // A scene with distributions stands for its draw 0, as `run` takes it.
      if (ContainsDistribution(scene)) {
        const int seed = scene.contains("seed") && scene["seed"].is_number_unsigned()
                             ? scene["seed"].get<int>()
                             : 1;
        scene = SampleConcreteScene(scene, static_cast<uint64_t>(seed), 0, entry.String("scene"));
      }
      set.scenes.push_back({fmt::format("e{}_0000", e), std::move(scene), source});
    }
  }
  return set;
}

SceneSet LoadSceneSet(const std::string& path) {
  return SceneSetFromJson(ReadJsonFile(path), path);
}

}  // namespace lego
