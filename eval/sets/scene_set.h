#pragma once

// A scene set: the fixed list of concrete plays that a regression gate or a
// tuning run scores ("legotracker.scene_set/1", docs/formats.md). Each entry
// is a scene family sampled with a seed and a count, or one scene file; an
// optional "patch" (a JSON merge patch, RFC 7396) is applied to the file
// before sampling, so a set can reuse a family with smaller images, other
// blocks or more noise without a copy of it:
//   {"format": "legotracker.scene_set/1",
//    "scenes": [
//      {"family": "../default.json", "seed": 11, "count": 4,
//       "patch": {"blocks": [...], "tracker_options": null}},
//      {"scene": "one_play.json"}]}
// Paths are relative to the set file. Expansion is deterministic: the same
// file gives the same concrete scenes, byte for byte.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lego {

struct SetScene {
  // "<entry>_<index>", e.g. "e0_0003": unique in the set, stable while the
  // entries before it do not change.
  std::string name;
  nlohmann::json scene;  // concrete: no distribution left
  std::string source;    // the file and entry it came from, for messages
};

struct SceneSet {
  std::string file;
  std::vector<SetScene> scenes;
};

// Parses and expands a set file. Throws InputError naming the file and JSON
// path on a bad entry, a missing scene file, or a patch that leaves a family
// that cannot be sampled; the concrete scenes are not yet checked as scenes
// (the renderer does that, naming the entry).
SceneSet LoadSceneSet(const std::string& path);
SceneSet SceneSetFromJson(const nlohmann::json& doc, const std::string& file);

}  // namespace lego
