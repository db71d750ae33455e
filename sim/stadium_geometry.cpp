#include "sim/stadium_geometry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <pcg_random.hpp>
#include <string>

#include "sim/mound_geometry.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

constexpr double kFt = 0.3048;
constexpr double kIn = 0.0254;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Heights of the stacked flat layers (see StadiumMesh).
constexpr double kZGrass = 0.0;
constexpr double kZDirt = 0.004;
constexpr double kZInfieldGrass = 0.006;
constexpr double kZHomeCircle = 0.008;
constexpr double kZChalk = 0.010;
constexpr double kZPlate = 0.012;

// Field landmarks.
constexpr double kRubberFrontY = 18.44;
constexpr double kBaseDistance = 90 * kFt;
constexpr double kBackstopDistance = 18.0;  // backstop and foul-side walls from the lines
constexpr double kPoleFraction = 0.83;      // foul-pole distance / centre-field distance

// Linear-RGB albedos.
const Eigen::Vector3f kGrassLight(0.115f, 0.255f, 0.060f);
const Eigen::Vector3f kGrassDark(0.075f, 0.185f, 0.045f);
const Eigen::Vector3f kInfieldGrass(0.100f, 0.230f, 0.055f);
const Eigen::Vector3f kDirt(0.400f, 0.210f, 0.100f);
const Eigen::Vector3f kMoundDirt(0.430f, 0.215f, 0.095f);
const Eigen::Vector3f kChalk(0.820f, 0.820f, 0.800f);
const Eigen::Vector3f kPlateWhite(0.850f, 0.850f, 0.840f);
const Eigen::Vector3f kOutfieldWall(0.030f, 0.075f, 0.045f);
const Eigen::Vector3f kSideWall(0.045f, 0.055f, 0.080f);
const Eigen::Vector3f kPoleYellow(0.800f, 0.600f, 0.040f);
const Eigen::Vector3f kStandsBack(0.180f, 0.180f, 0.190f);

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

void Require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw InputError("StadiumOptions." + field, what);
}

class MeshBuilder {
 public:
  explicit MeshBuilder(StadiumMesh* mesh) : mesh_(mesh) {}

  // Adds a triangle whose normal is flipped to face `toward` (a direction).
  void Triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Eigen::Vector3f& albedo,
                SurfaceKind kind, const Vec3& toward) {
    Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    if (len < 1e-12) return;  // degenerate
    n /= len;
    if (n.dot(toward) < 0) n = -n;
    const int base = static_cast<int>(mesh_->vertices.size());
    mesh_->vertices.push_back(a.cast<float>());
    mesh_->vertices.push_back(b.cast<float>());
    mesh_->vertices.push_back(c.cast<float>());
    mesh_->triangles.emplace_back(base, base + 1, base + 2);
    mesh_->albedo.push_back(albedo);
    mesh_->normal.push_back(n.cast<float>());
    mesh_->kind.push_back(kind);
  }

  // Quad a-b-c-d (in order around its edge) as two triangles with their own albedos.
  void Quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
            const Eigen::Vector3f& albedo0, const Eigen::Vector3f& albedo1, SurfaceKind kind,
            const Vec3& toward) {
    Triangle(a, b, c, albedo0, kind, toward);
    Triangle(a, c, d, albedo1, kind, toward);
  }

  // A flat convex polygon at height z, as a fan from its centroid.
  void FlatPolygon(const std::vector<Vec2>& poly, double z, const Eigen::Vector3f& albedo,
                   SurfaceKind kind) {
    if (poly.size() < 3) return;
    Vec2 c = Vec2::Zero();
    for (const Vec2& p : poly) c += p;
    c /= static_cast<double>(poly.size());
    for (size_t i = 0; i < poly.size(); ++i) {
      const Vec2& p = poly[i];
      const Vec2& q = poly[(i + 1) % poly.size()];
      Triangle(Vec3(c.x(), c.y(), z), Vec3(p.x(), p.y(), z), Vec3(q.x(), q.y(), z), albedo, kind,
               Vec3::UnitZ());
    }
  }

  // A flat strip of width `w` centred on the segment a→b at height z.
  void FlatStrip(const Vec2& a, const Vec2& b, double w, double z, const Eigen::Vector3f& albedo,
                 SurfaceKind kind) {
    const Vec2 d = (b - a).normalized();
    const Vec2 side(-d.y() * 0.5 * w, d.x() * 0.5 * w);
    FlatPolygon({a - side, b - side, b + side, a + side}, z, albedo, kind);
  }

  // An axis-free box: base square centred at c with half-extents along unit
  // directions u and v, from z0 to z1. Bottom face omitted.
  void Box(const Vec2& c, const Vec2& u, const Vec2& v, double hu, double hv, double z0, double z1,
           const Eigen::Vector3f& albedo, SurfaceKind kind) {
    const Vec2 p[4] = {c - hu * u - hv * v, c + hu * u - hv * v, c + hu * u + hv * v,
                       c - hu * u + hv * v};
    std::vector<Vec2> top(p, p + 4);
    FlatPolygon(top, z1, albedo, kind);
    for (int i = 0; i < 4; ++i) {
      const Vec2& a = p[i];
      const Vec2& b = p[(i + 1) % 4];
      const Vec2 mid = 0.5 * (a + b) - c;
      const Vec3 out(mid.x(), mid.y(), 0);
      Quad(Vec3(a.x(), a.y(), z0), Vec3(b.x(), b.y(), z0), Vec3(b.x(), b.y(), z1),
           Vec3(a.x(), a.y(), z1), albedo, albedo, kind, out);
    }
  }

 private:
  StadiumMesh* mesh_;
};

// Sutherland–Hodgman clip of a convex polygon by the half-plane n·p <= d.
std::vector<Vec2> ClipHalfPlane(const std::vector<Vec2>& poly, const Vec2& n, double d) {
  std::vector<Vec2> out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    const double fa = n.dot(a) - d, fb = n.dot(b) - d;
    if (fa <= 0) out.push_back(a);
    if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) out.push_back(a + (b - a) * (fa / (fa - fb)));
  }
  return out;
}

std::vector<Vec2> Circle(const Vec2& c, double r, int n) {
  std::vector<Vec2> poly;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    poly.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
  return poly;
}

// Crowd colour for one stands triangle: empty seats or a random shirt.
Eigen::Vector3f CrowdColour(pcg32& rng) {
  static const Eigen::Vector3f kPalette[] = {
      {0.70f, 0.70f, 0.68f},  // white shirt
      {0.50f, 0.05f, 0.05f},  // red
      {0.04f, 0.08f, 0.35f},  // royal blue
      {0.02f, 0.03f, 0.08f},  // navy
      {0.03f, 0.03f, 0.03f},  // black
      {0.25f, 0.25f, 0.25f},  // grey
      {0.60f, 0.50f, 0.08f},  // yellow
      {0.45f, 0.28f, 0.18f},  // skin / tan
      {0.10f, 0.25f, 0.10f},  // green
  };
  auto uniform = [&rng]() { return static_cast<float>(rng() >> 8) * (1.0f / 16777216.0f); };
  if (uniform() < 0.25f) {
    const float g = 0.16f + 0.06f * uniform();  // concrete / seats
    return {g, g, g * 1.05f};
  }
  const int idx = static_cast<int>(uniform() * 9.0f) % 9;
  const float scale = 0.7f + 0.6f * uniform();
  Eigen::Vector3f c = kPalette[idx] * scale;
  return c.cwiseMin(1.0f);
}

}  // namespace

void StadiumOptions::Check() const {
  auto finite = [](double v) { return std::isfinite(v); };
  Require(finite(wall_distance_m) && wall_distance_m >= 60 && wall_distance_m <= 250,
          "wall_distance_m", "must be in [60, 250] m, got " + std::to_string(wall_distance_m));
  Require(finite(wall_height_m) && wall_height_m > 0 && wall_height_m <= 20, "wall_height_m",
          "must be in (0, 20] m, got " + std::to_string(wall_height_m));
  Require(finite(stands_height_m) && (!stands || stands_height_m > wall_height_m),
          "stands_height_m",
          "must exceed wall_height_m when stands is true, got " + std::to_string(stands_height_m));
  Require(finite(stands_height_m) && stands_height_m <= 100, "stands_height_m",
          "must be at most 100 m, got " + std::to_string(stands_height_m));
  Require(finite(sun_azimuth_deg), "sun_azimuth_deg", "must be finite");
  Require(finite(sun_elevation_deg) && sun_elevation_deg >= -90 && sun_elevation_deg <= 90,
          "sun_elevation_deg", "must be in [-90, 90], got " + std::to_string(sun_elevation_deg));
  Require(finite(sun_irradiance) && sun_irradiance >= 0, "sun_irradiance",
          "must be >= 0, got " + std::to_string(sun_irradiance));
  Require(finite(sky_irradiance) && sky_irradiance >= 0, "sky_irradiance",
          "must be >= 0, got " + std::to_string(sky_irradiance));
}

Eigen::Vector3d SunDirection(const StadiumOptions& o) {
  const double az = o.sun_azimuth_deg * kDeg, el = o.sun_elevation_deg * kDeg;
  return Eigen::Vector3d(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el));
}

Eigen::Vector3f ShadeLambert(const Eigen::Vector3f& albedo, const Eigen::Vector3d& n,
                             const StadiumOptions& o) {
  const double sun = o.sun_irradiance * std::max(0.0, n.dot(SunDirection(o)));
  const double sky = o.sky_irradiance * (0.5 + 0.5 * n.z());
  return albedo * static_cast<float>((sun + sky) / kPi);
}

Eigen::Vector3f SkyRadiance(const Eigen::Vector3d& d, const StadiumOptions& o) {
  const Eigen::Vector3f horizon(0.48f, 0.58f, 0.72f);
  const Eigen::Vector3f zenith(0.12f, 0.25f, 0.62f);
  const float t = static_cast<float>(std::sqrt(std::clamp(d.z(), 0.0, 1.0)));
  const float scale = static_cast<float>(o.sky_irradiance / 0.7);
  return ((1 - t) * horizon + t * zenith) * scale;
}

StadiumMesh BuildStadiumMesh(const StadiumOptions& options) {
  options.Check();
  StadiumMesh mesh;
  MeshBuilder b(&mesh);
  const double R = options.wall_distance_m;
  const double pole = kPoleFraction * R;
  const Vec2 u1 = Vec2(1, 1).normalized();    // home → first base
  const Vec2 u3 = Vec2(-1, 1).normalized();   // home → third base
  const Vec2 n1 = Vec2(1, -1).normalized();   // outward from the first-base line
  const Vec2 n3 = Vec2(-1, -1).normalized();  // outward from the third-base line

  // Grass ground with mowing stripes (strips of constant x).
  {
    const double x_max = R + 60, y_min = -80, y_max = R + 60, stripe = 6.0;
    const int n = static_cast<int>(std::ceil(2 * x_max / stripe));
    for (int i = 0; i < n; ++i) {
      const double x0 = -x_max + i * stripe, x1 = x0 + stripe;
      b.FlatPolygon({{x0, y_min}, {x1, y_min}, {x1, y_max}, {x0, y_max}}, kZGrass,
                    (i % 2 == 0) ? kGrassLight : kGrassDark, SurfaceKind::kGrass);
    }
  }

  // Infield skin: 95 ft arc about the rubber's front centre, bounded 1 m
  // outside the foul lines.
  {
    std::vector<Vec2> skin = Circle(Vec2(0, kRubberFrontY), 95 * kFt, 96);
    skin = ClipHalfPlane(skin, n1, 1.0);
    skin = ClipHalfPlane(skin, n3, 1.0);
    b.FlatPolygon(skin, kZDirt, kDirt, SurfaceKind::kDirt);
  }

  // Infield grass: the diamond, inset 0.9 m from the base lines.
  {
    const Vec2 c(0, kBaseDistance / std::sqrt(2.0));
    const double h = (0.5 * kBaseDistance - 0.9) * std::sqrt(2.0);
    b.FlatPolygon({c + Vec2(0, -h), c + Vec2(h, 0), c + Vec2(0, h), c + Vec2(-h, 0)},
                  kZInfieldGrass, kInfieldGrass, SurfaceKind::kInfieldGrass);
  }

  // Home-plate circle (26 ft across) around the plate.
  b.FlatPolygon(Circle(Vec2(0, 0.2159), 13 * kFt, 32), kZHomeCircle, kDirt, SurfaceKind::kDirt);

  // Mound: MoundGeometry::HeightAt on a grid whose rows fall on the rules
  // profile's kinks (8 in apart: 15 rows span the 1 in/ft slope), so the
  // interpolated surface equals the profile exactly where the pitcher's feet
  // go. Rendered heights are lifted by a layer offset that blends from the
  // home-circle layer at the foot to 2 mm under the rubber's top.
  {
    const double step = (MoundGeometry::SlopeTopYM() - MoundGeometry::SlopeFootYM()) / 15;
    const int half = static_cast<int>(std::ceil(MoundGeometry::kRadiusM / step)) + 1;
    const double y_base = MoundGeometry::SlopeFootYM();
    const double top = MoundGeometry::kRubberTopZM;
    // Grid points outside the circle move onto it, so the mound's outline is
    // round; they have height 0 either way.
    auto vertex = [&](int i, int j) {
      double x = i * step;
      double y = y_base + j * step;
      const double r = std::hypot(x, y - MoundGeometry::kCentreYM);
      if (r > MoundGeometry::kRadiusM) {
        x *= MoundGeometry::kRadiusM / r;
        y = MoundGeometry::kCentreYM + (y - MoundGeometry::kCentreYM) * MoundGeometry::kRadiusM / r;
      }
      const double h = MoundGeometry::HeightAt(x, y);
      return Vec3(x, y, h + kZHomeCircle + (-0.002 - kZHomeCircle) * h / top);
    };
    const int j0 = static_cast<int>(
        std::floor((MoundGeometry::kCentreYM - MoundGeometry::kRadiusM - y_base) / step)) - 1;
    const int j1 = static_cast<int>(
        std::ceil((MoundGeometry::kCentreYM + MoundGeometry::kRadiusM - y_base) / step)) + 1;
    for (int j = j0; j < j1; ++j) {
      for (int i = -half; i < half; ++i) {
        const Vec3 p00 = vertex(i, j), p10 = vertex(i + 1, j), p11 = vertex(i + 1, j + 1),
                   p01 = vertex(i, j + 1);
        const double base = kZHomeCircle + 1e-9;
        // Triangles entirely on the field would only paint the mound's colour
        // on the grass; skip them.
        if (p00.z() > base || p10.z() > base || p11.z() > base) {
          b.Triangle(p00, p10, p11, kMoundDirt, SurfaceKind::kMound, Vec3::UnitZ());
        }
        if (p00.z() > base || p11.z() > base || p01.z() > base) {
          b.Triangle(p00, p11, p01, kMoundDirt, SurfaceKind::kMound, Vec3::UnitZ());
        }
      }
    }
  }

  // Pitcher's rubber: 24 × 6 in, front edge at y = 18.44, top 10 in above the plate.
  b.Box(Vec2(0, kRubberFrontY + 3 * kIn), Vec2(1, 0), Vec2(0, 1), 12 * kIn, 3 * kIn, 0.2, 0.254,
        kPlateWhite, SurfaceKind::kRubber);

  // Foul lines (3 in wide) from the plate point to the poles, and batter's boxes.
  b.FlatStrip(Vec2(0, 0), pole * u1, 3 * kIn, kZChalk, kChalk, SurfaceKind::kChalk);
  b.FlatStrip(Vec2(0, 0), pole * u3, 3 * kIn, kZChalk, kChalk, SurfaceKind::kChalk);
  for (int side = -1; side <= 1; side += 2) {
    const double xi = side * (8.5 + 6) * kIn, xo = side * (8.5 + 6 + 48) * kIn;
    const double y0 = 0.2159 - 3 * kFt, y1 = 0.2159 + 3 * kFt, w = 3 * kIn;
    b.FlatStrip(Vec2(xi, y0), Vec2(xi, y1), w, kZChalk, kChalk, SurfaceKind::kChalk);
    b.FlatStrip(Vec2(xo, y0), Vec2(xo, y1), w, kZChalk, kChalk, SurfaceKind::kChalk);
    b.FlatStrip(Vec2(xi, y0), Vec2(xo, y0), w, kZChalk, kChalk, SurfaceKind::kChalk);
    b.FlatStrip(Vec2(xi, y1), Vec2(xo, y1), w, kZChalk, kChalk, SurfaceKind::kChalk);
  }

  // Home plate: 17 in front edge at y = 0.4318, 8.5 in sides, 12 in rear edges.
  {
    const double a = 8.5 * kIn;
    b.FlatPolygon({{0, 0}, {a, a}, {a, 2 * a}, {-a, 2 * a}, {-a, a}}, kZPlate, kPlateWhite,
                  SurfaceKind::kHomePlate);
  }

  // Bases: 15 in bags, 4 in high, inside fair territory at first and third.
  {
    const double half = 7.5 * kIn, high = 4 * kIn;
    const Vec2 first = kBaseDistance * u1, third = kBaseDistance * u3;
    const Vec2 second(0, kBaseDistance * std::sqrt(2.0));
    b.Box(first + half * u3 - half * u1, u1, u3, half, half, 0, high, kPlateWhite,
          SurfaceKind::kBase);
    b.Box(third + half * u1 - half * u3, u1, u3, half, half, 0, high, kPlateWhite,
          SurfaceKind::kBase);
    b.Box(second, u1, u3, half, half, 0, high, kPlateWhite, SurfaceKind::kBase);
  }

  // The wall loop, clockwise seen from above (interior on the right): outfield
  // arc, first-base corner, first-base side wall, backstop arc behind home,
  // third-base side wall, third-base corner.
  std::vector<Vec2> loop;
  std::vector<bool> outfield;  // per segment starting at loop[i]
  {
    const int arc_seg = 36;
    for (int i = 0; i < arc_seg; ++i) {
      const double phi = (-45.0 + 90.0 * i / arc_seg) * kDeg;
      const double rho = R * (kPoleFraction + (1 - kPoleFraction) * std::cos(2 * phi));
      loop.push_back(rho * Vec2(std::sin(phi), std::cos(phi)));
      outfield.push_back(true);
    }
    loop.push_back(pole * u1);
    outfield.push_back(false);
    const int side_seg = std::max(4, static_cast<int>(std::ceil(pole / 6.0)));
    for (int i = 0; i < side_seg; ++i) {
      loop.push_back((pole * (1.0 - static_cast<double>(i) / side_seg)) * u1 +
                     kBackstopDistance * n1);
      outfield.push_back(false);
    }
    const int back_seg = 16;
    for (int i = 0; i < back_seg; ++i) {
      const double phi = (135.0 + 90.0 * i / back_seg) * kDeg;
      loop.push_back(kBackstopDistance * Vec2(std::sin(phi), std::cos(phi)));
      outfield.push_back(false);
    }
    for (int i = 0; i < side_seg; ++i) {
      loop.push_back((pole * static_cast<double>(i) / side_seg) * u3 + kBackstopDistance * n3);
      outfield.push_back(false);
    }
    loop.push_back(pole * u3 + kBackstopDistance * n3);
    outfield.push_back(false);
    // The last segment runs back to loop[0], the third-base pole.
  }
  const int n_loop = static_cast<int>(loop.size());
  auto outward_of_segment = [&](int i) {
    const Vec2 d = (loop[(i + 1) % n_loop] - loop[i]).normalized();
    return Vec2(-d.y(), d.x());
  };
  const double hw = options.wall_height_m;
  for (int i = 0; i < n_loop; ++i) {
    const Vec2& a = loop[i];
    const Vec2& c = loop[(i + 1) % n_loop];
    const Vec2 in = -outward_of_segment(i);
    b.Quad(Vec3(a.x(), a.y(), 0), Vec3(c.x(), c.y(), 0), Vec3(c.x(), c.y(), hw),
           Vec3(a.x(), a.y(), hw), outfield[i] ? kOutfieldWall : kSideWall,
           outfield[i] ? kOutfieldWall : kSideWall, SurfaceKind::kWall, Vec3(in.x(), in.y(), 0));
  }
  // Foul poles.
  for (const Vec2& p : {Vec2(pole * u1), Vec2(pole * u3)}) {
    b.Box(p, Vec2(1, 0), Vec2(0, 1), 0.15, 0.15, 0, hw + 22, kPoleYellow, SurfaceKind::kWall);
  }

  // Tiered stands rising outward from the top of the wall loop, continuous
  // around the loop (mitred offsets at the loop's vertices).
  if (options.stands) {
    std::vector<Vec2> miter(n_loop);
    for (int i = 0; i < n_loop; ++i) {
      const Vec2 o0 = outward_of_segment((i + n_loop - 1) % n_loop), o1 = outward_of_segment(i);
      Vec2 m = (o0 + o1).normalized();
      const double cos_half = std::max(0.5, m.dot(o1));
      miter[i] = m / cos_half;
    }
    const int tiers = 8;
    const double rise = options.stands_height_m - hw;
    const double depth = rise / std::tan(33 * kDeg);
    const double walkway = 0.8;
    pcg32 rng(0x5eed57ad1u, 0x9e3779b97f4a7c15ull);  // fixed: the crowd is static
    auto point = [&](int i, double offset, double z) {
      const Vec2 p = loop[i % n_loop] + offset * miter[i % n_loop];
      return Vec3(p.x(), p.y(), z);
    };
    for (int i = 0; i < n_loop; ++i) {
      const int j = i + 1;
      const Vec2 out2 = outward_of_segment(i);
      const Vec3 in(-out2.x(), -out2.y(), 0);
      const Vec3 in_up = (in + Vec3::UnitZ()).normalized();
      // Walkway behind the wall.
      b.Quad(point(i, 0, hw), point(j, 0, hw), point(j, walkway, hw), point(i, walkway, hw),
             kStandsBack, kStandsBack, SurfaceKind::kStands, in_up);
      for (int k = 0; k < tiers; ++k) {
        const double o = walkway + depth * k / tiers, o_next = walkway + depth * (k + 1) / tiers;
        const double z = hw + rise * k / tiers, z_next = hw + rise * (k + 1) / tiers;
        // Riser (people's fronts) and tread (seats seen from above).
        b.Quad(point(i, o, z), point(j, o, z), point(j, o, z_next), point(i, o, z_next),
               CrowdColour(rng), CrowdColour(rng), SurfaceKind::kStands, in);
        b.Quad(point(i, o, z_next), point(j, o, z_next), point(j, o_next, z_next),
               point(i, o_next, z_next), CrowdColour(rng), CrowdColour(rng),
               SurfaceKind::kStands, Vec3::UnitZ());
      }
      // Back wall above the top tier.
      const double o_top = walkway + depth, z_top = options.stands_height_m;
      b.Quad(point(i, o_top, z_top), point(j, o_top, z_top), point(j, o_top, z_top + 2.5),
             point(i, o_top, z_top + 2.5), kStandsBack, kStandsBack, SurfaceKind::kStands, in);
    }
  }
  return mesh;
}

}  // namespace lego
