#pragma once

// The project's constants, and baseball units beside SI. Code works in SI (m,
// s, m/s, rad); these convert at the edges (reports, file keys with _mph, _ft,
// _in, _deg). All unit factors are exact by the international definitions
// (1 ft = 0.3048 m, 1 in = 0.0254 m, 1 mile = 1609.344 m).

namespace lego {

// π to double precision (the same double as M_PI and std::acos(-1.0)).
inline constexpr double kPi = 3.14159265358979323846;

// Exact: one international foot in metres.
inline constexpr double kMetersPerFoot = 0.3048;
// Exact: one inch in metres.
inline constexpr double kMetersPerInch = 0.0254;
// Exact: one international mile in metres.
inline constexpr double kMetersPerMile = 1609.344;
// Miles per hour in one metre per second (3600 / 1609.344 ≈ 2.2369362921).
inline constexpr double kMphPerMps = 3600.0 / kMetersPerMile;
// Standard gravity, m/s^2 (exact by definition; PITCHf/x's 32.174 ft/s^2).
inline constexpr double kStandardGravity = 9.80665;

// m/s -> mph.
constexpr double MpsToMph(double speed_mps) { return speed_mps * kMphPerMps; }
// mph -> m/s (1 mph = 0.44704 m/s exactly).
constexpr double MphToMps(double speed_mph) { return speed_mph / kMphPerMps; }
// ft -> m.
constexpr double FeetToMeters(double feet) { return feet * kMetersPerFoot; }
// m -> in.
constexpr double MetersToInches(double meters) { return meters / kMetersPerInch; }

}  // namespace lego
