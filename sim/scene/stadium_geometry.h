#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace lego {

// Lighting preset of the ballpark. kDay: a directional sun with shadow rays
// plus a blue sky. kNight: no sun, floodlights modelled as a strong
// hemispherical top light (the sky term), a near-black sky.
enum class Lighting : uint8_t { kDay, kNight };

// The static ballpark and its lighting. World frame as everywhere (PITCHf/x):
// origin at the rear point of home plate, +x first-base side, +y toward the
// pitcher, +z up; metres.
struct StadiumOptions {
  // Home plate to the centre-field wall; the foul poles stand at 0.83 of it
  // (120 m gives ≈ 394 ft to centre and 327 ft down the lines).
  double wall_distance_m = 120;
  // Height of the outfield wall and of the backstop / side walls.
  double wall_height_m = 3.0;
  // Tiered stands behind the whole wall loop (outfield, foul sides, behind home).
  bool stands = true;
  // Height of the top tier of the stands above the field.
  double stands_height_m = 15;
  // Direction toward the sun: compass-like angle from +y toward +x, and the
  // elevation above the horizon.
  double sun_azimuth_deg = 135;
  double sun_elevation_deg = 50;
  // Irradiance of the directional sun on a surface facing it, and of the sky
  // on a horizontal surface facing up (linear units; white is radiance 1).
  double sun_irradiance = 2.6;
  double sky_irradiance = 0.7;
  // Sky palette (and, through ApplyLightingPreset, the irradiances above).
  Lighting lighting = Lighting::kDay;
  // The static field (stands, walls, spectators, mound) shadows the sun: one
  // occlusion ray per background sample toward the sun.
  bool sun_shadows = true;
  // Movers (ball, people, bat) shadow the ground-level field (surfaces at
  // most 0.3 m high: grass, dirt, mound, plate, bases) in the sun, resolved
  // over each exposure; off below 11.5° of sun elevation.
  bool mover_shadows = true;
  // Scale of the procedural albedo texture (value noise in world coordinates
  // on grass, dirt and mound; 1 = the built-in amplitudes, 0 = flat albedos).
  double texture_contrast = 1.0;
  // Share of the seats that hold a spectator, in [0, 1].
  double crowd_occupancy = 0.8;
  // How many of the occupied seats hold a spectator who moves (head, torso
  // and arms, a few cm per frame; sim/people/crowd.h renders them as a mover); the
  // static mesh leaves those seats empty. 0 = the crowd is still.
  int moving_spectators = 120;

  // Throws lego::InputError naming the field: wall_distance_m in [60, 250],
  // wall_height_m in (0, 20], stands_height_m > wall_height_m when stands,
  // sun_elevation_deg in [-90, 90], irradiances >= 0, texture_contrast in
  // [0, 4], crowd_occupancy in [0, 1], moving_spectators in [0, 2000],
  // everything finite.
  void Check() const;
};

// Sets the irradiances and the sky palette of a lighting preset: kDay sun 2.6,
// sky 0.7 (the defaults); kNight sun 0, floodlight (sky term) 1.5.
void ApplyLightingPreset(Lighting lighting, StadiumOptions* options);

// What a triangle of the field is (for colours, ground truth and tests).
enum class SurfaceKind : uint8_t {
  kGrass,  // outfield and foul-territory grass, mowing stripes
  kInfieldGrass,
  kDirt,  // infield skin, home-plate circle
  kMound,
  kChalk,  // foul lines, batter's boxes
  kHomePlate,
  kRubber,
  kBase,
  kWall,
  kStands,
  kSpectator,  // a seated person of the static crowd (torso and head boxes)
};

// One seat of the stands: where a seated spectator's hips are and how he
// faces. Seats come in a fixed order (loop segment, row, position).
struct SpectatorSeat {
  Eigen::Vector3d hip_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d toward_field = Eigen::Vector3d::UnitY();  // unit, horizontal
  Eigen::Vector3d along_row = Eigen::Vector3d::UnitX();     // unit, horizontal
  int row = 0;                                              // 0 = lowest
  bool behind_home = false;                                 // in the stands behind the backstop
  bool occupied = false;                                    // holds a spectator (crowd_occupancy)
  bool moving = false;                                      // holds one of the moving_spectators
  uint32_t colour_key = 0;  // keys the spectator's shirt, skin and size
};

// Every seat of the stands (empty when !options.stands). Deterministic: which
// seats are occupied and which spectators move comes from fixed hashes of the
// seat index (moving ones favour the stands behind home plate, the
// background of the centre-field view); exactly min(moving_spectators,
// occupied seats) seats are moving.
std::vector<SpectatorSeat> StadiumSeats(const StadiumOptions& options);

// Shirt and skin albedo and body scale of the spectator keyed by colour_key.
struct SpectatorLook {
  Eigen::Vector3f shirt, skin, hair;
  double scale = 1.0;  // body size relative to an adult (0.85 .. 1.1)
};
SpectatorLook SpectatorLookFor(uint32_t colour_key);

// Triangle soup of the static field: every triangle has a linear-RGB albedo in
// [0, 1]³, a unit normal (the side a viewer above the field or inside the
// bowl sees; shading treats triangles as two-sided) and a kind. Flat markings
// are stacked a few millimetres above the ground they lie on, in the order
// grass < dirt < infield grass < home circle / mound < chalk < plate, bases,
// so the topmost one is what a ray sees; the plate's top is at z = 0.012 m.
struct StadiumMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices
  std::vector<Eigen::Vector3f> albedo;     // per triangle
  std::vector<Eigen::Vector3f> normal;     // per triangle, unit
  std::vector<SurfaceKind> kind;           // per triangle

  int NumTriangles() const { return static_cast<int>(triangles.size()); }
};

// Builds the field for `options` (calls options.Check()). Deterministic: the
// crowd comes from fixed hashes (StadiumSeats), so equal options give equal
// meshes. Grass with mowing stripes, the dirt skin
// (95 ft arc about the rubber's front centre (0, 18.44)), infield grass,
// home-plate circle, mound (18 ft across, 10 in high, centred 18 in in front of
// the rubber at y = 17.98 m), rubber (24 × 6 in, top 0.254 m), home plate (17 in
// front edge at y = 0.4318, 8.5 in sides, 12 in rear edges meeting at the
// origin), bases, foul lines along ±45°, batter's boxes, the wall loop (outfield
// arc, foul-side walls, a backstop 18 m behind the plate), stands of rows
// 0.5 m high (seats 0.55 m apart along each row) and one torso box and one
// head box per static spectator (StadiumSeats: occupied and not moving), about
// 200 000 triangles in all.
StadiumMesh BuildStadiumMesh(const StadiumOptions& options);

// Unit vector toward the sun.
Eigen::Vector3d SunDirection(const StadiumOptions& options);

// Lambertian radiance (linear RGB) of a surface with `albedo` and unit normal
// `n` (already facing the viewer): albedo / π · (sun_visibility ·
// sun_irradiance · max(0, n·sun) + sky_irradiance · (0.5 + 0.5 n_z)), where
// sun_visibility in [0, 1] is 0 in a shadow and 1 in the open.
Eigen::Vector3f ShadeLambert(const Eigen::Vector3f& albedo, const Eigen::Vector3d& n,
                             const StadiumOptions& options, double sun_visibility = 1.0);

// Multiplier in [1 - A, 1 + A] (A <= 0.3 · texture_contrast) of the
// procedural albedo texture of a surface kind at world point p: a sum of value
// noise octaves in (x, y) on grass, infield grass, dirt and mound, 1 on every
// other kind and whenever texture_contrast == 0. Deterministic, continuous in
// p.
double TextureFactor(SurfaceKind kind, const Eigen::Vector3d& p, const StadiumOptions& options);

// Albedo of triangle `tri` of `mesh` at world point p on it: the triangle's
// albedo times TextureFactor, clamped to [0, 1].
Eigen::Vector3f SurfaceAlbedo(const StadiumMesh& mesh, int tri, const Eigen::Vector3d& p,
                              const StadiumOptions& options);

// Radiance (linear RGB) of the sky seen along unit direction `d` by a ray that
// hits nothing: a gradient from a pale horizon to a deeper blue zenith, scaled
// with sky_irradiance; below the horizon it stays at the horizon colour. At
// night (Lighting::kNight) a near-black sky with a faint glow at the horizon
// from the floodlights, independent of the irradiances.
Eigen::Vector3f SkyRadiance(const Eigen::Vector3d& d, const StadiumOptions& options);

}  // namespace lego
