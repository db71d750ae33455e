#pragma once

#include <algorithm>
#include <cmath>

namespace lego {

// The pitcher's mound by the official rules, shared by the renderer's mesh and
// the pitcher's feet so that a planted foot stands on the surface the camera
// sees. World frame (origin at the plate's rear point, +y toward the pitcher).
//
// Rules: an 18 ft circle centred 18 in in front of the rubber; the rubber's
// top 10 in above the plate level; flat at that height from behind the rubber
// to 6 in in front of it, then sloping toward home by 1 in per ft, which meets
// the field exactly at the circle's front edge. The rules leave the sides and
// back free; here they fall off linearly from 1.5 m around the centre to the
// circle's edge.
struct MoundGeometry {
  static constexpr double kRubberFrontYM = 18.44;
  static constexpr double kRubberTopZM = 0.254;
  static constexpr double kFlatAheadM = 0.1524;  // 6 in
  static constexpr double kSlope = 1.0 / 12.0;   // 1 in per ft
  static constexpr double kCentreYM = kRubberFrontYM - 18 * 0.0254;
  static constexpr double kRadiusM = 9 * 0.3048;  // 18 ft across
  static constexpr double kTopRadiusM = 1.5;      // where the side fall-off starts

  // The rules' profile along the plate–rubber line: surface height at distance
  // y from the plate's rear point, m. Non-increasing toward home, in
  // [0, kRubberTopZM], piecewise linear with kinks at y = kRubberFrontYM -
  // kFlatAheadM and where it reaches 0.
  static double SurfaceZ(double y_m) {
    const double drop = (kRubberFrontYM - kFlatAheadM - y_m) * kSlope;
    if (drop <= 0) return kRubberTopZM;
    return drop >= kRubberTopZM ? 0.0 : kRubberTopZM - drop;
  }

  // y where the slope toward home begins and where it meets the field.
  static constexpr double SlopeTopYM() { return kRubberFrontYM - kFlatAheadM; }
  static constexpr double SlopeFootYM() { return SlopeTopYM() - kRubberTopZM / kSlope; }

  // Height of the whole mound at (x, y), m: min(rules profile, side fall-off),
  // 0 outside the circle. Equals SurfaceZ(y) wherever the feet of a delivery
  // go (within 0.6 m of the centre line in front of the rubber).
  static double HeightAt(double x_m, double y_m) {
    const double r = std::hypot(x_m, y_m - kCentreYM);
    const double side =
        kRubberTopZM * std::clamp((kRadiusM - r) / (kRadiusM - kTopRadiusM), 0.0, 1.0);
    return std::min(SurfaceZ(y_m), side);
  }
};

}  // namespace lego
