#include "sim/physics/air_density.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"

namespace lego {

void Weather::Check() const {
  const OptionCheck check("Weather");
  check.Range("temperature_c", temperature_c, -60.0, 60.0);
  check.RangeAbove("pressure_inhg", pressure_inhg, 0.0, 40.0);
  check.Range("relative_humidity_pct", relative_humidity_pct, 0.0, 100.0);
  check.Range("elevation_m", elevation_m, -500.0, 9000.0);
}

double AirDensityKgPerM3(const Weather& weather) {
  weather.Check();
  constexpr double kMmHgPerInHg = 25.4;
  constexpr double kBetaPerM = 1.217e-4;
  const double t = weather.temperature_c;
  const double svp_mmhg = 4.5841 * std::exp((18.687 - t / 234.5) * t / (257.14 + t));
  const double p_mmhg = weather.pressure_inhg * kMmHgPerInHg;
  const double dry_mmhg = p_mmhg * std::exp(-kBetaPerM * weather.elevation_m);
  const double vapour_mmhg = 0.3783 * weather.relative_humidity_pct * svp_mmhg / 100.0;
  const double rho = 1.2929 * (273.0 / (t + 273.0)) * (dry_mmhg - vapour_mmhg) / 760.0;
  if (!(rho > 0.0)) {
    throw InputError("Weather", fmt::format("pressure_inhg {:g} at elevation_m {:g} is below the "
                                            "water-vapour term; the air density would be {:g} "
                                            "kg/m^3",
                                            weather.pressure_inhg, weather.elevation_m, rho));
  }
  return rho;
}

}  // namespace lego
