#include "eval/sets/scene_air_density.h"

#include "sim/physics/air_density.h"

namespace lego {

nlohmann::json AirDensityOverlay(const Scene& scene) {
  return {{"physical_fit", {{"air_density_kg_m3", AirDensityKgPerM3(scene.weather)}}}};
}

}  // namespace lego
