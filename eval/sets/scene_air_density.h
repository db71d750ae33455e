#pragma once
// What the tracker may take from a rendered scene besides its videos and
// cameras: the air density of its weather, which the physical (Nathan) fit
// needs (a real game's density comes from its weather report the same way).

#include <nlohmann/json.hpp>

#include "sim/scene/scene.h"

namespace lego {

// {"physical_fit": {"air_density_kg_m3": ρ}} with ρ = AirDensityKgPerM3 of
// the scene's weather: the lowest tracker-options overlay of `run` and of
// set scoring, so a scene's or the user's own value still wins.
nlohmann::json AirDensityOverlay(const Scene& scene);

}  // namespace lego
