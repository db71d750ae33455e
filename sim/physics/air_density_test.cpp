#include "sim/physics/air_density.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

TEST(AirDensity, NathanReferenceConditions) {
  // REFERENCE.md: 70 °F, 29.92 inHg, 50 % RH, 15 ft -> ≈ 1.194 kg/m³.
  Weather w;
  w.temperature_c = (70.0 - 32.0) * 5.0 / 9.0;
  w.pressure_inhg = 29.92;
  w.relative_humidity_pct = 50;
  w.elevation_m = 15 * 0.3048;
  EXPECT_NEAR(AirDensityKgPerM3(w), 1.194, 0.0005);
  // The defaults are those conditions.
  EXPECT_NEAR(AirDensityKgPerM3(Weather{}), 1.194, 0.0005);
}

TEST(AirDensity, DryAirAtStandardConditionsMatchesIdealGas) {
  // Independent oracle: dry air at 0 °C, 760 mmHg, sea level is 1.2929 kg/m³
  // (ideal gas, M = 28.96 g/mol); at 15 °C it is 1.2929·273/288.
  Weather w;
  w.temperature_c = 0;
  w.pressure_inhg = 760.0 / 25.4;
  w.relative_humidity_pct = 0;
  w.elevation_m = 0;
  EXPECT_NEAR(AirDensityKgPerM3(w), 1.2929, 1e-9);
  w.temperature_c = 15;
  EXPECT_NEAR(AirDensityKgPerM3(w), 1.2929 * 273.0 / 288.0, 1e-9);
}

TEST(AirDensity, Monotonic) {
  const Weather base;
  const double rho = AirDensityKgPerM3(base);
  Weather hot = base;
  hot.temperature_c = 35;
  EXPECT_LT(AirDensityKgPerM3(hot), rho);
  Weather high = base;
  high.elevation_m = 1609;  // Coors Field, Denver: ≈ 18 % thinner.
  EXPECT_LT(AirDensityKgPerM3(high), rho);
  EXPECT_NEAR(AirDensityKgPerM3(high) / rho, std::exp(-1.217e-4 * (1609 - 4.57)), 0.01);
  Weather humid = base;
  humid.relative_humidity_pct = 100;
  EXPECT_LT(AirDensityKgPerM3(humid), rho);
  Weather pressed = base;
  pressed.pressure_inhg = 30.5;
  EXPECT_GT(AirDensityKgPerM3(pressed), rho);
}

TEST(AirDensity, CheckNamesTheField) {
  Weather w;
  w.relative_humidity_pct = 120;
  try {
    w.Check();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("relative_humidity_pct"), std::string::npos) << e.what();
  }
  w = Weather{};
  w.pressure_inhg = -1;
  EXPECT_THROW(AirDensityKgPerM3(w), InputError);
}

}  // namespace
}  // namespace lego
