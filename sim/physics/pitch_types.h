#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lego {

// Statcast-like population statistics of one pitch type, for a right-handed
// pitcher (a left-hander mirrors the horizontal movement). Means follow the
// Statcast averages in shared/REFERENCE.md; spreads are typical league
// spreads. Movement is expressed as a spin tilt (direction of the Magnus
// break seen from the catcher, 0 = up, 90 = toward +x) and a spin efficiency
// (transverse share of the spin), which the flight model turns into break.
struct PitchTypeStats {
  std::string code;  // Statcast code
  std::string name;  // the paper's class name
  double speed_mph_mean, speed_mph_sd;
  double spin_rpm_mean, spin_rpm_sd;
  double tilt_deg_mean, tilt_deg_sd;
  double efficiency_mean, efficiency_sd;
};

// The paper's ten classes: FF, FT, FC, FS, SI, CU, SL, KC, KN, CH.
const std::vector<PitchTypeStats>& PitchTypeTable();

// Stats of a type code; throws InputError naming `where` and listing the
// known codes when the code is unknown.
const PitchTypeStats& PitchTypeByCode(const std::string& code, const std::string& where);

// One pitch's release speed, spin and movement, drawn for a pitch type.
struct PitchDraw {
  double release_speed_mph;
  double spin_rpm;
  double spin_tilt_deg;
  double spin_efficiency;
};

// Draws from the type's distributions (normal, clipped to physical ranges) on
// a PCG stream keyed by (seed, "pitch"); a left-hander's tilt is mirrored.
PitchDraw DrawPitch(const PitchTypeStats& stats, bool left_handed, uint64_t seed);

}  // namespace lego
