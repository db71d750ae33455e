#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/place/layout_prediction.h"
#include "eval/place/placement_spec.h"

namespace lego {

// The scene of one play seen by one layout: the play's concrete scene with its
// "blocks" replaced by the layout's (CandidateBlockJson, named block1..K), so
// `run` renders exactly what `place` predicted for.
nlohmann::json LayoutScene(const PlacementSpec& spec, const nlohmann::json& play_scene,
                           const std::vector<PlacementCandidate>& candidates,
                           const std::vector<int>& layout);

// A scene set ("legotracker.scene_set/1") of the family at `family_path`
// (relative to where the set is written) with the layout's blocks as its
// patch: `regress`, `tune` and `set render` take it.
nlohmann::json LayoutSceneSet(const PlacementSpec& spec,
                              const std::vector<PlacementCandidate>& candidates,
                              const std::vector<int>& layout, const std::string& family_path,
                              uint64_t seed, int count);

// What the real tracker measured on one layout's renders.
struct LayoutMeasurement {
  int plays = 0;
  int fitted = 0;  // plays with a multi-block release speed
  double release_speed_rms_mph = 0, release_speed_mean_mph = 0;
  double plate_rms_in = 0;
  std::vector<double> release_speed_errors_mph;  // per fitted play
  nlohmann::json ToJson() const;
};

// Renders (through the render cache) `count` plays of the family drawn with
// `seed` for each layout, tracks and scores them; one measurement per layout.
std::vector<LayoutMeasurement> MeasureLayouts(const PlacementSpec& spec,
                                              const std::vector<PlacementCandidate>& candidates,
                                              const std::vector<LayoutPrediction>& layouts,
                                              uint64_t seed, int count,
                                              const std::string& cache_dir, int threads);

}  // namespace lego
