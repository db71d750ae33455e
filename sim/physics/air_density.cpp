#include "sim/physics/air_density.h"

#include <cmath>
#include <sstream>
#include <string>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

void CheckRange(const char* field, double value, double lo, double hi, bool lo_open = false) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (!ok) {
    std::ostringstream msg;
    msg << "must be finite and in " << (lo_open ? "(" : "[") << lo << ", " << hi << "] (got "
        << value << ")";
    throw InputError(std::string("Weather.") + field, msg.str());
  }
}

}  // namespace

void Weather::Check() const {
  CheckRange("temperature_c", temperature_c, -60.0, 60.0);
  CheckRange("pressure_inhg", pressure_inhg, 0.0, 40.0, /*lo_open=*/true);
  CheckRange("relative_humidity_pct", relative_humidity_pct, 0.0, 100.0);
  CheckRange("elevation_m", elevation_m, -500.0, 9000.0);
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
    std::ostringstream msg;
    msg << "pressure_inhg " << weather.pressure_inhg << " at elevation_m " << weather.elevation_m
        << " is below the water-vapour term; the air density would be " << rho << " kg/m^3";
    throw InputError("Weather", msg.str());
  }
  return rho;
}

}  // namespace lego
