#include "sim/physics/pitch_types.h"

#include <algorithm>
#include <cmath>
#include <pcg_random.hpp>

#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"

namespace lego {

const std::vector<PitchTypeStats>& PitchTypeTable() {
  // Movement: REFERENCE gives induced vertical break (IVB) and horizontal
  // break (HB) means, with signs that mix conventions. The tilt is
  // atan2(|HB|, IVB - d) and the efficiency scales the Magnus break to
  // hypot(|HB|, IVB - d), where d ≈ 2 in is drag's own share of IVB (a
  // spinless pitch shows it) and the full-efficiency break of each type's
  // speed and spin was measured with `legotracker stats` (≈ 19-22 in). Signs
  // are a right-hander's seen from the catcher: fastballs, sinkers, splitters
  // and changeups to the arm side (-x), cutters, sliders and curves to the
  // glove side (+x). FS has no HB in REFERENCE: 6 in (a splitter's fade);
  // KN: almost no spin, any axis.
  static const std::vector<PitchTypeStats> table = {
      {"FF", "four-seam fastball", 94.2, 2.3, 2283, 150, -13.1, 10, 0.72, 0.05},
      {"FT", "two-seam fastball", 93.0, 2.4, 2150, 150, -50.0, 10, 0.45, 0.05},
      {"FC", "cutter", 89.2, 2.5, 2388, 170, 14.7, 15, 0.31, 0.06},
      {"FS", "split-finger", 86.0, 2.5, 1400, 200, -80.5, 15, 0.35, 0.07},
      {"SI", "sinker", 93.3, 2.4, 2150, 150, -50.0, 10, 0.45, 0.05},
      {"CU", "curveball", 79.3, 3.0, 2529, 220, 161.6, 12, 0.55, 0.08},
      {"SL", "slider", 85.1, 2.8, 2409, 200, 97.0, 15, 0.16, 0.05},
      {"KC", "knuckle curve", 81.5, 3.0, 2550, 220, 161.6, 12, 0.55, 0.08},
      {"KN", "knuckleball", 71.0, 3.5, 150, 80, 0.0, 90, 0.50, 0.20},
      {"CH", "changeup", 85.5, 2.8, 1789, 180, -52.0, 12, 0.33, 0.06},
  };
  return table;
}

const PitchTypeStats& PitchTypeByCode(const std::string& code, const std::string& where) {
  std::string known;
  for (const auto& s : PitchTypeTable()) {
    if (s.code == code) return s;
    known += (known.empty() ? "" : ", ") + s.code;
  }
  throw InputError(where, "unknown pitch type \"" + code + "\"; expected one of " + known);
}

PitchDraw DrawPitch(const PitchTypeStats& s, bool left_handed, uint64_t seed) {
  // Stream 0x7069746368 = "pitch": one purpose, one stream.
  pcg32 rng(seed, 0x7069746368ULL);
  // Our own normal draw: std::normal_distribution differs between standard
  // libraries, and the scene must give the same pitch everywhere.
  auto normal = [](pcg32& r) { return StandardNormal(r); };
  PitchDraw d;
  d.release_speed_mph = std::clamp(s.speed_mph_mean + s.speed_mph_sd * normal(rng), 50.0, 105.0);
  d.spin_rpm = std::max(0.0, s.spin_rpm_mean + s.spin_rpm_sd * normal(rng));
  d.spin_tilt_deg = s.tilt_deg_mean + s.tilt_deg_sd * normal(rng);
  if (left_handed) d.spin_tilt_deg = -d.spin_tilt_deg;
  d.spin_efficiency = std::clamp(s.efficiency_mean + s.efficiency_sd * normal(rng), 0.05, 1.0);
  return d;
}

}  // namespace lego
