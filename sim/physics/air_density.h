#pragma once

namespace lego {

// Weather at the ballpark, in the units weather reports use. Defaults are Alan
// Nathan's reference conditions: 70 °F, 29.92 inHg, 50 % relative humidity,
// 15 ft above sea level (≈ 1.194 kg/m³).
struct Weather {
  double temperature_c = 21.1;
  // Barometric pressure reduced to sea level, as weather services report it;
  // AirDensityKgPerM3 converts it to station pressure with elevation_m.
  double pressure_inhg = 29.92;
  double relative_humidity_pct = 50;
  double elevation_m = 4.57;

  // Throws InputError naming the field when a value is not finite or out of
  // range: temperature_c in [-60, 60], pressure_inhg in (0, 40],
  // relative_humidity_pct in [0, 100], elevation_m in [-500, 9000].
  void Check() const;
};

// Moist-air density (kg/m³) by the formula in REFERENCE.md "Pitch flight":
//   ρ = 1.2929·[273/(T+273)]·[p_mmHg·e^(−βh) − 0.3783·RH·SVP/100]/760,
//   β = 1.217e−4 /m, SVP = 4.5841·exp((18.687 − T/234.5)·T/(257.14 + T)) mmHg.
// Calls weather.Check(); the result is always > 0 (throws InputError otherwise).
// Decreases with temperature, elevation and humidity; increases with pressure.
double AirDensityKgPerM3(const Weather& weather);

}  // namespace lego
