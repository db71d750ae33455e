#include "sim/scene/stadium_geometry.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "sim/scene/mound_geometry.h"
#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kFt = 0.3048;
constexpr double kIn = 0.0254;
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
const Eigen::Vector3f kRiserConcrete(0.200f, 0.200f, 0.205f);
const Eigen::Vector3f kSeatBlue(0.035f, 0.070f, 0.180f);

// Stands: rows of this rise, seats this far apart along a row, a walkway
// behind the wall, a 33° rake.
constexpr double kRowRiseM = 0.5;
constexpr double kSeatPitchM = 0.55;
constexpr double kWalkwayM = 0.8;
constexpr double kRakeDeg = 33;

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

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

  // A box like Box with separate side and top albedos, top as two triangles
  // (for the many spectators: 10 triangles a box).
  void ColouredBox(const Vec2& c, const Vec2& u, const Vec2& v, double hu, double hv, double z0,
                   double z1, const Eigen::Vector3f& side, const Eigen::Vector3f& top,
                   SurfaceKind kind) {
    const Vec2 p[4] = {c - hu * u - hv * v, c + hu * u - hv * v, c + hu * u + hv * v,
                       c - hu * u + hv * v};
    Quad(Vec3(p[0].x(), p[0].y(), z1), Vec3(p[1].x(), p[1].y(), z1), Vec3(p[2].x(), p[2].y(), z1),
         Vec3(p[3].x(), p[3].y(), z1), top, top, kind, Vec3::UnitZ());
    for (int i = 0; i < 4; ++i) {
      const Vec2& a = p[i];
      const Vec2& b = p[(i + 1) % 4];
      const Vec2 mid = 0.5 * (a + b) - c;
      Quad(Vec3(a.x(), a.y(), z0), Vec3(b.x(), b.y(), z0), Vec3(b.x(), b.y(), z1),
           Vec3(a.x(), a.y(), z1), side, side, kind, Vec3(mid.x(), mid.y(), 0));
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

// Uniform in [0, 1) from a 64-bit key.
double Hash01(uint64_t key) { return static_cast<double>(SplitMix64(key) >> 11) * 0x1.0p-53; }

// Value noise in [0, 1): smoothstep interpolation of hashed lattice values
// with period 1 in (x, y).
double ValueNoise(double x, double y, uint64_t salt) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy);
  const double u = x - fx, v = y - fy;
  const double su = u * u * (3 - 2 * u), sv = v * v * (3 - 2 * v);
  auto at = [salt](int64_t i, int64_t j) {
    return Hash01(salt ^ SplitMix64(static_cast<uint64_t>(i) * 0x9e3779b97f4a7c15ull ^
                                    SplitMix64(static_cast<uint64_t>(j))));
  };
  const double a = at(ix, iy), b = at(ix + 1, iy), c = at(ix, iy + 1), d = at(ix + 1, iy + 1);
  return (a + (b - a) * su) + ((c + (d - c) * su) - (a + (b - a) * su)) * sv;
}

// One octave of a texture: period (m) and amplitude of 2·noise - 1.
struct Octave {
  double period_m, amplitude;
};
constexpr Octave kGrassOctaves[] = {{3.0, 0.10}, {0.8, 0.08}, {0.2, 0.06}};
constexpr Octave kDirtOctaves[] = {{1.7, 0.10}, {0.35, 0.08}, {0.09, 0.07}};

double Octaves(const Octave* oct, int n, const Eigen::Vector3d& p, uint64_t salt) {
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    sum += oct[i].amplitude *
           (2 * ValueNoise(p.x() / oct[i].period_m, p.y() / oct[i].period_m, salt + i) - 1);
  }
  return sum;
}

// The closed wall loop around the field, clockwise seen from above (interior
// on the right): outfield arc, first-base corner, first-base side wall,
// backstop arc behind home, third-base side wall, third-base corner. The last
// segment runs from the last point back to the first (the third-base pole).
struct WallLoop {
  enum Part : uint8_t { kOutfield, kSide, kBackstop };
  std::vector<Vec2> points;
  std::vector<Part> part;  // of the segment starting at points[i]

  int size() const { return static_cast<int>(points.size()); }
  Vec2 Outward(int i) const {
    const Vec2 d = (points[(i + 1) % size()] - points[i]).normalized();
    return Vec2(-d.y(), d.x());
  }
  // Mitred offset direction at vertex i (offsetting by o moves both adjacent
  // segments outward by o).
  Vec2 Miter(int i) const {
    const Vec2 o0 = Outward((i + size() - 1) % size()), o1 = Outward(i);
    const Vec2 m = (o0 + o1).normalized();
    return m / std::max(0.5, m.dot(o1));
  }
};

WallLoop MakeWallLoop(const StadiumOptions& options) {
  const double R = options.wall_distance_m;
  const double pole = kPoleFraction * R;
  const Vec2 u1 = Vec2(1, 1).normalized(), u3 = Vec2(-1, 1).normalized();
  const Vec2 n1 = Vec2(1, -1).normalized(), n3 = Vec2(-1, -1).normalized();
  WallLoop loop;
  auto add = [&loop](const Vec2& p, WallLoop::Part part) {
    loop.points.push_back(p);
    loop.part.push_back(part);
  };
  const int arc_seg = 36;
  for (int i = 0; i < arc_seg; ++i) {
    const double phi = (-45.0 + 90.0 * i / arc_seg) * kDeg;
    const double rho = R * (kPoleFraction + (1 - kPoleFraction) * std::cos(2 * phi));
    add(rho * Vec2(std::sin(phi), std::cos(phi)), WallLoop::kOutfield);
  }
  add(pole * u1, WallLoop::kSide);
  const int side_seg = std::max(4, static_cast<int>(std::ceil(pole / 6.0)));
  for (int i = 0; i < side_seg; ++i) {
    add((pole * (1.0 - static_cast<double>(i) / side_seg)) * u1 + kBackstopDistance * n1,
        WallLoop::kSide);
  }
  const int back_seg = 16;
  for (int i = 0; i < back_seg; ++i) {
    const double phi = (135.0 + 90.0 * i / back_seg) * kDeg;
    add(kBackstopDistance * Vec2(std::sin(phi), std::cos(phi)), WallLoop::kBackstop);
  }
  // The arc's last segment (into the third-base side wall) counts as side wall.
  loop.part[loop.part.size() - 1] = WallLoop::kSide;
  for (int i = 0; i < side_seg; ++i) {
    add((pole * static_cast<double>(i) / side_seg) * u3 + kBackstopDistance * n3, WallLoop::kSide);
  }
  add(pole * u3 + kBackstopDistance * n3, WallLoop::kSide);
  return loop;
}

// Rows of the stands: how many and their depth.
struct StandsLayout {
  int rows = 0;
  double rise = 0, depth = 0;  // per row
};

StandsLayout MakeStandsLayout(const StadiumOptions& options) {
  StandsLayout l;
  const double total = options.stands_height_m - options.wall_height_m;
  l.rows = std::max(1, static_cast<int>(std::lround(total / kRowRiseM)));
  l.rise = total / l.rows;
  l.depth = l.rise / std::tan(kRakeDeg * kDeg);
  return l;
}

}  // namespace

void StadiumOptions::Check() const {
  const OptionCheck require("StadiumOptions");
  auto finite = [](double v) { return std::isfinite(v); };
  require.Expect(finite(wall_distance_m) && wall_distance_m >= 60 && wall_distance_m <= 250,
                 "wall_distance_m",
                 fmt::format("must be in [60, 250] m, got {:f}", wall_distance_m));
  require.Expect(finite(wall_height_m) && wall_height_m > 0 && wall_height_m <= 20, "wall_height_m",
                 fmt::format("must be in (0, 20] m, got {:f}", wall_height_m));
  require.Expect(
      finite(stands_height_m) && (!stands || stands_height_m > wall_height_m), "stands_height_m",
      fmt::format("must exceed wall_height_m when stands is true, got {:f}", stands_height_m));
  require.Expect(finite(stands_height_m) && stands_height_m <= 100, "stands_height_m",
                 fmt::format("must be at most 100 m, got {:f}", stands_height_m));
  require.Expect(finite(sun_azimuth_deg), "sun_azimuth_deg", "must be finite");
  require.Expect(finite(sun_elevation_deg) && sun_elevation_deg >= -90 && sun_elevation_deg <= 90,
                 "sun_elevation_deg",
                 fmt::format("must be in [-90, 90], got {:f}", sun_elevation_deg));
  require.Expect(finite(sun_irradiance) && sun_irradiance >= 0, "sun_irradiance",
                 fmt::format("must be >= 0, got {:f}", sun_irradiance));
  require.Expect(finite(sky_irradiance) && sky_irradiance >= 0, "sky_irradiance",
                 fmt::format("must be >= 0, got {:f}", sky_irradiance));
  require.Expect(finite(texture_contrast) && texture_contrast >= 0 && texture_contrast <= 4,
                 "texture_contrast", fmt::format("must be in [0, 4], got {:f}", texture_contrast));
  require.Expect(finite(crowd_occupancy) && crowd_occupancy >= 0 && crowd_occupancy <= 1,
                 "crowd_occupancy", fmt::format("must be in [0, 1], got {:f}", crowd_occupancy));
  require.Expect(moving_spectators >= 0 && moving_spectators <= 2000, "moving_spectators",
                 fmt::format("must be in [0, 2000], got {}", moving_spectators));
}

void ApplyLightingPreset(Lighting lighting, StadiumOptions* o) {
  o->lighting = lighting;
  if (lighting == Lighting::kDay) {
    o->sun_irradiance = 2.6;
    o->sky_irradiance = 0.7;
  } else {
    o->sun_irradiance = 0.0;
    o->sky_irradiance = 1.5;
  }
}

std::vector<SpectatorSeat> StadiumSeats(const StadiumOptions& options) {
  std::vector<SpectatorSeat> seats;
  if (!options.stands) return seats;
  const WallLoop loop = MakeWallLoop(options);
  const StandsLayout rows = MakeStandsLayout(options);
  const int n = loop.size();
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const Vec2 out = loop.Outward(i);
    const Vec2 along = (loop.points[j] - loop.points[i]).normalized();
    for (int k = 0; k < rows.rows; ++k) {
      // Hips above the back part of the tread of row k, 0.45 m above it.
      const double o = kWalkwayM + rows.depth * (k + 0.62);
      const double z = options.wall_height_m + rows.rise * (k + 1) + 0.45;
      const Vec2 a = loop.points[i] + o * loop.Miter(i), b = loop.points[j] + o * loop.Miter(j);
      const double len = (b - a).norm();
      const int count = static_cast<int>(std::floor(len / kSeatPitchM));
      for (int m = 0; m < count; ++m) {
        const Vec2 p = a + (b - a) * ((m + 0.5) / count);
        SpectatorSeat seat;
        seat.hip_m = Vec3(p.x(), p.y(), z);
        seat.toward_field = Vec3(-out.x(), -out.y(), 0);
        seat.along_row = Vec3(along.x(), along.y(), 0);
        seat.row = k;
        seat.behind_home = loop.part[i] == WallLoop::kBackstop;
        seats.push_back(seat);
      }
    }
  }
  // Occupancy and looks from fixed hashes of the seat index; the moving ones
  // by a weighted race (exponential keys, behind home 10× as likely).
  std::vector<std::pair<double, int>> race;
  for (size_t s = 0; s < seats.size(); ++s) {
    SpectatorSeat& seat = seats[s];
    seat.occupied = Hash01(0x5ea7ull << 32 ^ s) < options.crowd_occupancy;
    seat.colour_key = static_cast<uint32_t>(SplitMix64(0xc0105ull << 32 ^ s) >> 32);
    if (!seat.occupied) continue;
    const double u = 1.0 - Hash01(0x30e5ull << 32 ^ s);  // (0, 1]
    race.emplace_back(-std::log(u) / (seat.behind_home ? 10.0 : 1.0), static_cast<int>(s));
  }
  const size_t moving = std::min(race.size(), static_cast<size_t>(options.moving_spectators));
  std::partial_sort(race.begin(), race.begin() + moving, race.end());
  for (size_t m = 0; m < moving; ++m) seats[race[m].second].moving = true;
  return seats;
}

SpectatorLook SpectatorLookFor(uint32_t key) {
  static const Eigen::Vector3f kShirts[] = {
      {0.70f, 0.70f, 0.68f},  // white
      {0.50f, 0.05f, 0.05f},  // red
      {0.04f, 0.08f, 0.35f},  // royal blue
      {0.02f, 0.03f, 0.08f},  // navy
      {0.03f, 0.03f, 0.03f},  // black
      {0.25f, 0.25f, 0.25f},  // grey
      {0.60f, 0.50f, 0.08f},  // yellow
      {0.10f, 0.25f, 0.10f},  // green
      {0.55f, 0.22f, 0.04f},  // orange
      {0.30f, 0.10f, 0.30f},  // purple
  };
  static const Eigen::Vector3f kSkins[] = {
      {0.62f, 0.43f, 0.32f}, {0.50f, 0.33f, 0.23f}, {0.33f, 0.20f, 0.13f}, {0.16f, 0.09f, 0.06f}};
  static const Eigen::Vector3f kHair[] = {
      {0.03f, 0.02f, 0.015f}, {0.15f, 0.09f, 0.04f}, {0.45f, 0.33f, 0.15f},
      {0.35f, 0.35f, 0.35f},  {0.45f, 0.03f, 0.03f},  // red cap
      {0.03f, 0.05f, 0.25f},                          // blue cap
  };
  const uint64_t h = SplitMix64(key);
  SpectatorLook look;
  const float brightness = 0.75f + 0.5f * static_cast<float>((h >> 40) & 0xff) / 255.0f;
  look.shirt = (kShirts[(h >> 0) % 10] * brightness).cwiseMin(1.0f);
  look.skin = kSkins[(h >> 8) % 4];
  look.hair = kHair[(h >> 16) % 6];
  look.scale = 0.85 + 0.25 * static_cast<double>((h >> 24) & 0xff) / 255.0;
  return look;
}

Eigen::Vector3d SunDirection(const StadiumOptions& o) {
  const double az = o.sun_azimuth_deg * kDeg, el = o.sun_elevation_deg * kDeg;
  return Eigen::Vector3d(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el));
}

Eigen::Vector3f ShadeLambert(const Eigen::Vector3f& albedo, const Eigen::Vector3d& n,
                             const StadiumOptions& o, double sun_visibility) {
  const double sun = sun_visibility * o.sun_irradiance * std::max(0.0, n.dot(SunDirection(o)));
  const double sky = o.sky_irradiance * (0.5 + 0.5 * n.z());
  return albedo * static_cast<float>((sun + sky) / kPi);
}

double TextureFactor(SurfaceKind kind, const Eigen::Vector3d& p, const StadiumOptions& o) {
  if (o.texture_contrast == 0) return 1.0;
  switch (kind) {
    case SurfaceKind::kGrass:
    case SurfaceKind::kInfieldGrass:
      return 1.0 + o.texture_contrast * Octaves(kGrassOctaves, 3, p, 0x6a55);
    case SurfaceKind::kDirt:
    case SurfaceKind::kMound:
      return 1.0 + o.texture_contrast * Octaves(kDirtOctaves, 3, p, 0xd127);
    default:
      return 1.0;
  }
}

Eigen::Vector3f SurfaceAlbedo(const StadiumMesh& mesh, int tri, const Eigen::Vector3d& p,
                              const StadiumOptions& o) {
  const double f = TextureFactor(mesh.kind[tri], p, o);
  return (mesh.albedo[tri] * static_cast<float>(std::max(0.0, f))).cwiseMin(1.0f);
}

Eigen::Vector3f SkyRadiance(const Eigen::Vector3d& d, const StadiumOptions& o) {
  if (o.lighting == Lighting::kNight) {
    const Eigen::Vector3f glow(0.030f, 0.028f, 0.030f);  // floodlights on the haze
    const Eigen::Vector3f zenith(0.003f, 0.004f, 0.010f);
    const float t = static_cast<float>(std::pow(std::clamp(d.z(), 0.0, 1.0), 0.35));
    return (1 - t) * glow + t * zenith;
  }
  const Eigen::Vector3f horizon(0.48f, 0.58f, 0.72f);
  const Eigen::Vector3f zenith(0.12f, 0.25f, 0.62f);
  const float t = static_cast<float>(std::sqrt(std::clamp(d.z(), 0.0, 1.0)));
  const float scale = static_cast<float>(o.sky_irradiance / 0.7);
  return ((1 - t) * horizon + t * zenith) * scale;
}

namespace {

// The field's ground layers: striped grass, the infield skin, the infield
// grass and the home-plate circle.
void AddGround(MeshBuilder& b, double R) {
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
}

// Mound: MoundGeometry::HeightAt on a grid whose rows fall on the rules
// profile's kinks (8 in apart: 15 rows span the 1 in/ft slope), so the
// interpolated surface equals the profile exactly where the pitcher's feet
// go. Rendered heights are lifted by a layer offset that blends from the
// home-circle layer at the foot to 2 mm under the rubber's top.
void AddMound(MeshBuilder& b) {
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
  const int j0 = static_cast<int>(std::floor(
                     (MoundGeometry::kCentreYM - MoundGeometry::kRadiusM - y_base) / step)) -
                 1;
  const int j1 = static_cast<int>(std::ceil(
                     (MoundGeometry::kCentreYM + MoundGeometry::kRadiusM - y_base) / step)) +
                 1;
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

// The rubber, the chalk (foul lines and batter's boxes), home plate and the bases.
void AddMarkingsAndBases(MeshBuilder& b, double pole, const Vec2& u1, const Vec2& u3) {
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
}

// The wall along the wall loop (see WallLoop) and the foul poles.
void AddWall(MeshBuilder& b, const WallLoop& loop, double hw, double pole, const Vec2& u1,
             const Vec2& u3) {
  const int n_loop = loop.size();
  for (int i = 0; i < n_loop; ++i) {
    const Vec2& a = loop.points[i];
    const Vec2& c = loop.points[(i + 1) % n_loop];
    const Vec2 in = -loop.Outward(i);
    const bool outfield = loop.part[i] == WallLoop::kOutfield;
    b.Quad(Vec3(a.x(), a.y(), 0), Vec3(c.x(), c.y(), 0), Vec3(c.x(), c.y(), hw),
           Vec3(a.x(), a.y(), hw), outfield ? kOutfieldWall : kSideWall,
           outfield ? kOutfieldWall : kSideWall, SurfaceKind::kWall, Vec3(in.x(), in.y(), 0));
  }
  // Foul poles.
  for (const Vec2& p : {Vec2(pole * u1), Vec2(pole * u3)}) {
    b.Box(p, Vec2(1, 0), Vec2(0, 1), 0.15, 0.15, 0, hw + 22, kPoleYellow, SurfaceKind::kWall);
  }
}

// Stands rising outward from the top of the wall loop in rows, continuous
// around the loop (mitred offsets at the loop's vertices): concrete risers and
// seat-coloured treads.
void AddStandRows(MeshBuilder& b, const WallLoop& loop, const StadiumOptions& options) {
  const int n_loop = loop.size();
  const double hw = options.wall_height_m;
  const StandsLayout rows = MakeStandsLayout(options);
  auto point = [&](int i, double offset, double z) {
    const Vec2 p = loop.points[i % n_loop] + offset * loop.Miter(i % n_loop);
    return Vec3(p.x(), p.y(), z);
  };
  for (int i = 0; i < n_loop; ++i) {
    const int j = i + 1;
    const Vec2 out2 = loop.Outward(i);
    const Vec3 in(-out2.x(), -out2.y(), 0);
    const Vec3 in_up = (in + Vec3::UnitZ()).normalized();
    // Walkway behind the wall.
    b.Quad(point(i, 0, hw), point(j, 0, hw), point(j, kWalkwayM, hw), point(i, kWalkwayM, hw),
           kStandsBack, kStandsBack, SurfaceKind::kStands, in_up);
    for (int k = 0; k < rows.rows; ++k) {
      const double o = kWalkwayM + rows.depth * k, o_next = kWalkwayM + rows.depth * (k + 1);
      const double z = hw + rows.rise * k, z_next = hw + rows.rise * (k + 1);
      b.Quad(point(i, o, z), point(j, o, z), point(j, o, z_next), point(i, o, z_next),
             kRiserConcrete, kRiserConcrete, SurfaceKind::kStands, in);
      b.Quad(point(i, o, z_next), point(j, o, z_next), point(j, o_next, z_next),
             point(i, o_next, z_next), kSeatBlue, kSeatBlue, SurfaceKind::kStands, Vec3::UnitZ());
    }
    // Back wall above the top row.
    const double o_top = kWalkwayM + rows.depth * rows.rows, z_top = options.stands_height_m;
    b.Quad(point(i, o_top, z_top), point(j, o_top, z_top), point(j, o_top, z_top + 2.5),
           point(i, o_top, z_top + 2.5), kStandsBack, kStandsBack, SurfaceKind::kStands, in);
  }
}

// A seated spectator in every occupied seat whose spectator does not move.
void AddSeatedSpectators(MeshBuilder& b, const StadiumOptions& options) {
  // Seated spectators: a torso box from the hips up and a head box (skin on
  // the sides, hair or cap on top).
  for (const SpectatorSeat& seat : StadiumSeats(options)) {
    if (!seat.occupied || seat.moving) continue;
    const SpectatorLook look = SpectatorLookFor(seat.colour_key);
    const Vec2 f = seat.toward_field.head<2>(), a = seat.along_row.head<2>();
    const Vec2 c = seat.hip_m.head<2>() + 0.04 * f;
    const double z0 = seat.hip_m.z(), sc = look.scale;
    const double z_shoulder = z0 + 0.56 * sc;
    b.ColouredBox(c, a, f, 0.20 * sc, 0.12 * sc, z0, z_shoulder, look.shirt, look.shirt,
                  SurfaceKind::kSpectator);
    b.ColouredBox(c + 0.01 * f, a, f, 0.085 * sc, 0.10 * sc, z_shoulder + 0.03 * sc,
                  z_shoulder + 0.27 * sc, look.skin, look.hair, SurfaceKind::kSpectator);
  }
}

}  // namespace

StadiumMesh BuildStadiumMesh(const StadiumOptions& options) {
  options.Check();
  StadiumMesh mesh;
  MeshBuilder b(&mesh);
  const double R = options.wall_distance_m;
  const double pole = kPoleFraction * R;
  const Vec2 u1 = Vec2(1, 1).normalized();   // home → first base
  const Vec2 u3 = Vec2(-1, 1).normalized();  // home → third base
  AddGround(b, R);
  AddMound(b);
  AddMarkingsAndBases(b, pole, u1, u3);
  const WallLoop loop = MakeWallLoop(options);
  AddWall(b, loop, options.wall_height_m, pole, u1, u3);
  if (options.stands) {
    AddStandRows(b, loop, options);
    AddSeatedSpectators(b, options);
  }
  return mesh;
}

}  // namespace lego
