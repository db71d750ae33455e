#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace lego {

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

  // Throws lego::InputError naming the field: wall_distance_m in [60, 250],
  // wall_height_m in (0, 20], stands_height_m > wall_height_m when stands,
  // sun_elevation_deg in [-90, 90], irradiances >= 0, everything finite.
  void Check() const;
};

// What a triangle of the field is (for colours, ground truth and tests).
enum class SurfaceKind : uint8_t {
  kGrass,       // outfield and foul-territory grass, mowing stripes
  kInfieldGrass,
  kDirt,        // infield skin, home-plate circle
  kMound,
  kChalk,       // foul lines, batter's boxes
  kHomePlate,
  kRubber,
  kBase,
  kWall,
  kStands,
};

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
// crowd colours come from a fixed PCG stream, so equal options give equal
// meshes. A few thousand triangles: grass with mowing stripes, the dirt skin
// (95 ft arc about the rubber's front centre (0, 18.44)), infield grass,
// home-plate circle, mound (18 ft across, 10 in high, centred 18 in in front of
// the rubber at y = 17.98 m), rubber (24 × 6 in, top 0.254 m), home plate (17 in
// front edge at y = 0.4318, 8.5 in sides, 12 in rear edges meeting at the
// origin), bases, foul lines along ±45°, batter's boxes, the wall loop (outfield
// arc, foul-side walls, a backstop 18 m behind the plate) and tiered stands.
StadiumMesh BuildStadiumMesh(const StadiumOptions& options);

// Unit vector toward the sun.
Eigen::Vector3d SunDirection(const StadiumOptions& options);

// Lambertian radiance (linear RGB) of a surface with `albedo` and unit normal
// `n` (already facing the viewer): albedo / π · (sun_irradiance · max(0, n·sun)
// + sky_irradiance · (0.5 + 0.5 n_z)). No shadows.
Eigen::Vector3f ShadeLambert(const Eigen::Vector3f& albedo, const Eigen::Vector3d& n,
                             const StadiumOptions& options);

// Radiance (linear RGB) of the sky seen along unit direction `d` by a ray that
// hits nothing: a gradient from a pale horizon to a deeper blue zenith, scaled
// with sky_irradiance; below the horizon it stays at the horizon colour.
Eigen::Vector3f SkyRadiance(const Eigen::Vector3d& d, const StadiumOptions& options);

}  // namespace lego
