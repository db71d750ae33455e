#include "sim/render/renderer.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <list>
#include <map>
#include <optional>
#include <pcg_random.hpp>
#include <string>
#include <utility>

#include "sim/render/embree_device.h"
#include "tracker/core/input_error.h"
#include "tracker/core/parallel.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr size_t kMaxCachedBackgrounds = 4;
constexpr int kMaxSamplesPerAxis = 8;  // RenderOptions::Check's bound

// One background sample: linear radiance and the hit distance along the ray
// (infinity for sky).
struct BgSample {
  float r, g, b, depth;
  uint32_t prim;    // triangle hit (RTC_INVALID_GEOMETRY_ID for sky)
  bool can_shadow;  // lit by the sun past the field: a mover may shadow it
};

uint8_t LinearToSrgb8(float v) {
  if (!(v > 0.0f)) return 0;  // also NaN
  if (v >= 1.0f) return 255;
  const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
  return static_cast<uint8_t>(std::min(255.0f, s * 255.0f + 0.5f));
}

// The mean of a pixel's samples in sample order (the linear pixel value).
Eigen::Vector3f MeanColour(const Eigen::Vector3f* colours, int n) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int i = 0; i < n; ++i) sum += colours[i];
  sum *= 1.0f / static_cast<float>(n);
  return sum;
}

// The one place a pixel's samples become bytes: both paths of RenderFrame go
// through it with the same sample order, so equal samples give equal bytes.
// (With a sensor model the linear MeanColour goes to ApplySensor instead.)
void EncodePixel(const Eigen::Vector3f* colours, int n, uint8_t* bgr) {
  const Eigen::Vector3f sum = MeanColour(colours, n);
  bgr[0] = LinearToSrgb8(sum.z());
  bgr[1] = LinearToSrgb8(sum.y());
  bgr[2] = LinearToSrgb8(sum.x());
}

// Rows [y0, y1) of a linear image (CV_32FC3 r, g, b) into *out (CV_8UC3 of
// its size), each pixel as EncodePixel encodes a pixel's mean.
void EncodeLinearRows(const cv::Mat& linear, int y0, int y1, cv::Mat* out) {
  for (int y = y0; y < y1; ++y) {
    const cv::Vec3f* in = linear.ptr<cv::Vec3f>(y);
    uint8_t* bgr = out->ptr<uint8_t>(y);
    for (int x = 0; x < linear.cols; ++x) {
      bgr[3 * x] = LinearToSrgb8(in[x][2]);
      bgr[3 * x + 1] = LinearToSrgb8(in[x][1]);
      bgr[3 * x + 2] = LinearToSrgb8(in[x][0]);
    }
  }
}

void ValidateCamera(const Camera& c) {
  const std::string where = "Camera(" + c.name + ").";
  if (c.width <= 0 || c.height <= 0) {
    throw InputError(where + "width/height",
                     fmt::format("must be positive, got {} x {}", c.width, c.height));
  }
  if (!(std::isfinite(c.fx) && std::isfinite(c.fy) && c.fx > 0 && c.fy > 0)) {
    throw InputError(where + "fx/fy", "must be positive and finite");
  }
  if (!(std::isfinite(c.cx) && std::isfinite(c.cy))) {
    throw InputError(where + "cx/cy", "must be finite");
  }
  for (double k : c.distortion) {
    if (!std::isfinite(k)) throw InputError(where + "distortion", "must be finite");
  }
  if (!(std::isfinite(c.fps) && c.fps > 0)) {
    throw InputError(where + "fps", fmt::format("must be positive, got {:f}", c.fps));
  }
  if (!(std::isfinite(c.shutter_s) && c.shutter_s >= 0)) {
    throw InputError(where + "shutter_s", fmt::format("must be >= 0, got {:f}", c.shutter_s));
  }
  if (!std::isfinite(c.rolling_shutter_s) || !std::isfinite(c.clock_offset_s)) {
    throw InputError(where + "rolling_shutter_s/clock_offset_s", "must be finite");
  }
}

// Everything about a camera that changes its background image.
struct CameraKey {
  std::string name;
  int width = 0, height = 0;
  double values[16] = {};

  explicit CameraKey(const Camera& c) : name(c.name), width(c.width), height(c.height) {
    const Eigen::Quaterniond& q = c.cam_from_world.rotation;
    const Eigen::Vector3d& t = c.cam_from_world.translation;
    const double v[16] = {c.fx,
                          c.fy,
                          c.cx,
                          c.cy,
                          c.distortion[0],
                          c.distortion[1],
                          c.distortion[2],
                          c.distortion[3],
                          c.distortion[4],
                          q.w(),
                          q.x(),
                          q.y(),
                          q.z(),
                          t.x(),
                          t.y(),
                          t.z()};
    std::copy(v, v + 16, values);
  }
  bool operator==(const CameraKey& o) const {
    return name == o.name && width == o.width && height == o.height &&
           std::memcmp(values, o.values, sizeof(values)) == 0;
  }
};

// A ray through one sub-pixel sample, in float for Embree.
struct SampleRay {
  float org[3];
  float dir[3];
};

struct Background {
  CameraKey key;
  std::vector<BgSample> samples;  // (y * width + x) * spatial² + s
  cv::Mat image;                  // CV_8UC3 BGR
  // Each sample's ray (same index as samples): lens undistortion per ray is
  // a good part of a mover pixel's cost, and the rays never change (with
  // jitter: a frame's own background holds that frame's jittered rays).
  std::vector<SampleRay> rays;
  cv::Mat linear;  // CV_32FC3 linear RGB, filled on demand (sensor model, jitter warp)
  // Camera-frame direction (x, y, 1) of each pixel centre's undistorted ray,
  // filled on demand (jitter warp).
  std::vector<Eigen::Vector3f> centre_dirs;
};

RTCRayHit MakeRayHit(const SampleRay& r, float tfar, float time) {
  RTCRayHit rh;
  rh.ray.org_x = r.org[0];
  rh.ray.org_y = r.org[1];
  rh.ray.org_z = r.org[2];
  rh.ray.tnear = 0.0f;
  rh.ray.dir_x = r.dir[0];
  rh.ray.dir_y = r.dir[1];
  rh.ray.dir_z = r.dir[2];
  rh.ray.time = time;
  rh.ray.tfar = tfar;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

constexpr int kSteps = StadiumRenderer::kMotionTimeSteps;
constexpr double kDInf = std::numeric_limits<double>::infinity();
// A capsule shorter than this fraction of its radius at every time step is
// drawn as a sphere alone (an Embree cone curve has no surface when its end
// points coincide).
constexpr double kMinCapsuleLength = 1e-3;

std::string Indexed(const char* what, size_t i) { return fmt::format("{}[{}]", what, i); }

// Every mover of one frame sampled at the kMotionTimeSteps of the frame's
// exposure union [t0, t0 + span].
struct FrameMotion {
  double t0 = 0, span = 0;
  struct Sphere {
    std::array<Eigen::Vector3d, kSteps> centre;
    double radius = 0;
  };
  // One capsule of a body; a sphere (centre a, radius ra) when as_sphere.
  struct Capsule {
    std::array<Eigen::Vector3d, kSteps> a, b;
    std::array<double, kSteps> ra, rb;
    bool as_sphere = false;
  };
  std::vector<Sphere> spheres;
  std::vector<std::vector<Capsule>> bodies;

  double TimeAt(int k) const { return t0 + span * k / (kSteps - 1); }
};

bool Finite(const Eigen::Vector3d& p) { return p.allFinite(); }

// Samples and validates every mover (throws InputError naming the mover).
FrameMotion SampleMotion(const Camera& camera, int frame, const std::vector<MovingSphere>& spheres,
                         const std::vector<MovingBody>& bodies) {
  FrameMotion m;
  const auto [t0, t1] = StadiumRenderer::FrameExposureUnion(camera, frame);
  m.t0 = t0;
  m.span = t1 - t0;
  for (size_t i = 0; i < spheres.size(); ++i) {
    const MovingSphere& s = spheres[i];
    if (!s.position_m) throw InputError(Indexed("MovingSphere", i) + ".position_m", "must be set");
    if (!(std::isfinite(s.radius_m) && s.radius_m > 0)) {
      throw InputError(Indexed("MovingSphere", i) + ".radius_m",
                       fmt::format("must be positive and finite, got {:f}", s.radius_m));
    }
    FrameMotion::Sphere out;
    out.radius = s.radius_m;
    for (int k = 0; k < kSteps; ++k) {
      out.centre[k] = s.position_m(m.TimeAt(k));
      if (!Finite(out.centre[k])) {
        throw InputError(
            Indexed("MovingSphere", i) + ".position_m",
            fmt::format("must be finite, got NaN or infinity at t = {:f}", m.TimeAt(k)));
      }
    }
    m.spheres.push_back(out);
  }
  for (size_t i = 0; i < bodies.size(); ++i) {
    const MovingBody& body = bodies[i];
    const std::string where = Indexed("MovingBody", i);
    if (!body.segments_at) throw InputError(where + ".segments_at", "must be set");
    std::vector<FrameMotion::Capsule> caps;
    for (int k = 0; k < kSteps; ++k) {
      const double t = m.TimeAt(k);
      const std::vector<CapsuleSegment> segs = body.segments_at(t);
      if (k == 0) {
        caps.resize(segs.size());
      } else if (segs.size() != caps.size()) {
        throw InputError(where + ".segments_at",
                         fmt::format("must return the same number of segments at every time, "
                                     "got {} and then {} at t = {:f}",
                                     caps.size(), segs.size(), t));
      }
      for (size_t j = 0; j < segs.size(); ++j) {
        const CapsuleSegment& sg = segs[j];
        if (!Finite(sg.a) || !Finite(sg.b) ||
            !(std::isfinite(sg.radius_a_m) && sg.radius_a_m > 0) ||
            !(std::isfinite(sg.radius_b_m) && sg.radius_b_m > 0)) {
          throw InputError(where + ".segments_at",
                           fmt::format("segment {} at t = {:f} needs finite end points and "
                                       "positive finite radii",
                                       j, t));
        }
        caps[j].a[k] = sg.a;
        caps[j].b[k] = sg.b;
        caps[j].ra[k] = sg.radius_a_m;
        caps[j].rb[k] = sg.radius_b_m;
      }
    }
    if (body.albedo.size() != 1 && body.albedo.size() != caps.size()) {
      throw InputError(where + ".albedo",
                       fmt::format("must have 1 or {} entries (one per segment), got {}",
                                   caps.size(), body.albedo.size()));
    }
    for (FrameMotion::Capsule& c : caps) {
      auto short_at = [&c](int k) {
        return (c.b[k] - c.a[k]).norm() < kMinCapsuleLength * std::max(c.ra[k], c.rb[k]);
      };
      bool all_short = true;
      for (int k = 0; k < kSteps; ++k) all_short = all_short && short_at(k);
      if (all_short) {
        c.as_sphere = true;
        for (int k = 0; k < kSteps; ++k) {
          c.a[k] = 0.5 * (c.a[k] + c.b[k]);
          c.ra[k] = std::max(c.ra[k], c.rb[k]);
          c.b[k] = c.a[k];
          c.rb[k] = c.ra[k];
        }
      }
    }
    m.bodies.push_back(std::move(caps));
  }
  return m;
}

// Screen bounds (pixel coordinates) of what some spheres can cover.
struct ScreenBounds {
  double x0 = kDInf, y0 = kDInf, x1 = -kDInf, y1 = -kDInf;
};

// Adds the projection of the ball (p_world, r) to `b` (16 rim points plus a
// margin for the silhouette between them and lens curvature). Returns false
// when the ball is behind, touching or very close to the camera: then no
// useful screen box exists.
bool AddBall(const Camera& camera, const Eigen::Vector3d& p_world, double r, ScreenBounds* b) {
  auto project = [&](const Eigen::Vector3d& p_in_cam) {
    const Eigen::Vector2d d = camera.Distort(p_in_cam.head<2>() / p_in_cam.z());
    return Eigen::Vector2d(camera.fx * d.x() + camera.cx, camera.fy * d.y() + camera.cy);
  };
  constexpr int kRim = 16;
  static const std::array<std::pair<double, double>, kRim> kRimCosSin = [] {
    std::array<std::pair<double, double>, kRim> cs;
    for (int i = 0; i < kRim; ++i)
      cs[i] = {std::cos(2 * kPi * i / kRim), std::sin(2 * kPi * i / kRim)};
    return cs;
  }();
  const Eigen::Vector3d c = camera.cam_from_world * p_world;
  const double d = c.norm();
  if (!std::isfinite(d) || c.z() - r < 0.05 || r >= 0.5 * d) return false;
  const Eigen::Vector3d axis = c / d;
  const double sin_a = r / d, cos_a = std::sqrt(1 - sin_a * sin_a);
  Eigen::Vector3d e1 =
      axis.cross(std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
  e1.normalize();
  const Eigen::Vector3d e2 = axis.cross(e1);
  double sx0 = kDInf, sy0 = kDInf, sx1 = -kDInf, sy1 = -kDInf;
  auto add = [&](const Eigen::Vector2d& px) {
    sx0 = std::min(sx0, px.x());
    sx1 = std::max(sx1, px.x());
    sy0 = std::min(sy0, px.y());
    sy1 = std::max(sy1, px.y());
  };
  add(project(c));
  for (const auto& [cos_b, sin_b] : kRimCosSin) {
    const Eigen::Vector3d dir = cos_a * axis + sin_a * (cos_b * e1 + sin_b * e2);
    if (dir.z() < 1e-3) return false;
    add(project(dir));
  }
  // The 16 rim points can miss up to 2 % of the silhouette's extent.
  const double pad = 0.05 * std::max(sx1 - sx0, sy1 - sy0) + 2.0;
  b->x0 = std::min(b->x0, sx0 - pad);
  b->x1 = std::max(b->x1, sx1 + pad);
  b->y0 = std::min(b->y0, sy0 - pad);
  b->y1 = std::max(b->y1, sy1 + pad);
  return true;
}

// Pixels whose footprint [x - 0.5, x + 0.5] × [y - 0.5, y + 0.5] meets the
// bounds, clipped to the image.
cv::Rect PixelRect(const Camera& camera, const ScreenBounds& b) {
  if (!(b.x0 <= b.x1 && b.y0 <= b.y1)) return cv::Rect();
  const double lim = 4.0 * (camera.width + camera.height);
  const int x0 = static_cast<int>(std::floor(std::clamp(b.x0 + 0.5, -lim, lim)));
  const int x1 = static_cast<int>(std::floor(std::clamp(b.x1 + 0.5, -lim, lim))) + 1;
  const int y0 = static_cast<int>(std::floor(std::clamp(b.y0 + 0.5, -lim, lim)));
  const int y1 = static_cast<int>(std::floor(std::clamp(b.y1 + 0.5, -lim, lim))) + 1;
  return cv::Rect(cv::Point(x0, y0), cv::Point(x1, y1)) &
         cv::Rect(0, 0, camera.width, camera.height);
}

// One screen box per mover primitive and time step interval (see
// StadiumRenderer::MoverBoxes). Without lens distortion a primitive's shape at
// any time of the interval lies in the convex hull of the balls at its end
// points at both steps (radius: the largest), and a pinhole maps hulls to
// hulls, so those balls bound it; with distortion the interval and the axis
// are subdivided so the lens's curvature stays inside the margin.
// With `sun` (unit, toward the sun; nullptr = no mover shadows) each
// primitive also gets a box around its shadow on the ground: every ball's
// shadow on the planes z = 0, 0.05, …, kShadowGroundTopM (the mound's top)
// lies in balls of radius r / sun_z about the points where the sun ray
// through the ball's centre meets those planes (5 cm apart, the sampled
// shadows of balls of >= 3.6 cm overlap).
constexpr double kShadowGroundTopM = 0.3;
// Below this sun height (sin of the elevation, ≈ 11.5°) movers cast no
// shadows: they would reach far beyond the movers' boxes.
constexpr double kMinShadowSunZ = 0.2;

// Runs f(begin, end) over chunks covering [0, n), perhaps in parallel; the
// callers' results do not depend on the chunking.
using RangeRunner = std::function<void(int n, const std::function<void(int, int)>& f)>;

// Adds the shadow balls of ball (p, r) on the planes z = 0 … kShadowGroundTopM
// to `b`; false like AddBall.
bool AddShadowBalls(const Camera& camera, const Eigen::Vector3d& sun, const Eigen::Vector3d& p,
                    double r, ScreenBounds* b) {
  const double rs = r / sun.z();
  for (int q = 0; q <= 6; ++q) {
    const double h = kShadowGroundTopM * q / 6;
    if (p.z() + r < h) continue;  // below this plane: no shadow on it
    if (!AddBall(camera, p - sun * ((p.z() - h) / sun.z()), rs, b)) return false;
  }
  return true;
}

void AppendRect(const Camera& camera, const ScreenBounds& b, std::vector<cv::Rect>* out) {
  const cv::Rect r = PixelRect(camera, b);
  if (!r.empty()) out->push_back(r);
}

// A primitive whose points stay within this fraction of its radius of where
// they are at mid-exposure gets one box for the whole exposure instead of one
// per time step interval. Such a box is at most ~1.5x the area of the union
// of the per-interval boxes, and costs 1/8 (1/40 with lens distortion) of
// their projections: most movers (spectators, a batter waiting, a catcher)
// hardly move within one exposure.
constexpr double kSlowMoverFraction = 0.5;

// Largest distance of the points of `path` from its mid-exposure point.
double LargestOffsetFromMid(const std::array<Eigen::Vector3d, kSteps>& path) {
  double d = 0;
  for (const Eigen::Vector3d& p : path) d = std::max(d, (p - path[kSteps / 2]).norm());
  return d;
}

// Appends a sphere's boxes to `out`: per time step interval, its own and with
// `sun` its shadow's (one pair for the whole exposure when it is slow, see
// kSlowMoverFraction). `sub` subdivides each interval (lens curvature). False
// when the sphere comes behind or too close to the camera.
bool SphereBoxes(const Camera& camera, const FrameMotion::Sphere& s, const Eigen::Vector3d* sun,
                 int sub, std::vector<cv::Rect>* out) {
  const double offset = LargestOffsetFromMid(s.centre);
  if (offset <= kSlowMoverFraction * s.radius) {
    // The path between the steps stays in the ball about the mid point that
    // holds them (a ball is convex), so the sphere stays in one of radius
    // radius + offset.
    const Eigen::Vector3d& c = s.centre[kSteps / 2];
    ScreenBounds b, shadow;
    if (!AddBall(camera, c, s.radius + offset, &b)) return false;
    AppendRect(camera, b, out);
    if (sun) {
      if (!AddShadowBalls(camera, *sun, c, s.radius + offset, &shadow)) return false;
      AppendRect(camera, shadow, out);
    }
    return true;
  }
  for (int k = 0; k + 1 < kSteps; ++k) {
    ScreenBounds b, shadow;
    for (int q = 0; q <= sub; ++q) {
      const Eigen::Vector3d p = s.centre[k] + (s.centre[k + 1] - s.centre[k]) * (double(q) / sub);
      if (!AddBall(camera, p, s.radius, &b)) return false;
      // The shadow moves as fast as the ball: sample the step's end points
      // and (sub-divided) the segment between them.
      if (sun) {
        const int n = std::clamp(static_cast<int>(std::ceil((s.centre[k + 1] - s.centre[k]).norm() /
                                                            (sun->z() * s.radius * sub))),
                                 1, 64);
        for (int j = 0; j <= (q < sub ? n : 0); ++j) {
          const Eigen::Vector3d ps = p + (s.centre[k + 1] - s.centre[k]) * (double(j) / (n * sub));
          if (!AddShadowBalls(camera, *sun, ps, s.radius, &shadow)) return false;
        }
      }
    }
    AppendRect(camera, b, out);
    if (sun) AppendRect(camera, shadow, out);
  }
  return true;
}

// Appends a capsule's boxes to `out` like SphereBoxes; with `distorted` the
// interval (4 parts) and the axis are subdivided for the lens's curvature.
bool CapsuleBoxes(const Camera& camera, const FrameMotion::Capsule& c, const Eigen::Vector3d* sun,
                  bool distorted, std::vector<cv::Rect>* out) {
  // Balls of radius r along a -> e (na + 1 of them with distortion, else the
  // end points: a pinhole maps their hull to the hull of their images).
  auto add_axis = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& e, double r,
                      ScreenBounds* b) {
    const int na =
        distorted ? std::clamp(static_cast<int>(std::ceil((e - a).norm() / r)), 1, 8) : 1;
    for (int j = 0; j <= na; ++j) {
      if (!AddBall(camera, a + (e - a) * (double(j) / na), r, b)) return false;
      if (c.as_sphere) break;
    }
    return true;
  };
  // The shadow of the capsule (a, e, R): balls of radius 1.2 R along its axis,
  // spaced <= R so their shadows chain (see HullBalls).
  auto add_shadow_axis = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& e, double R) {
    const int n = std::clamp(static_cast<int>(std::ceil((e - a).norm() / R)), 1, 64);
    ScreenBounds shadow;
    for (int j = 0; j <= n; ++j) {
      if (!AddShadowBalls(camera, *sun, a + (e - a) * (double(j) / n), R * 1.2, &shadow)) {
        return false;
      }
    }
    AppendRect(camera, shadow, out);
    return true;
  };
  const double largest_radius = std::max(*std::max_element(c.ra.begin(), c.ra.end()),
                                         *std::max_element(c.rb.begin(), c.rb.end()));
  const double offset = std::max(LargestOffsetFromMid(c.a), LargestOffsetFromMid(c.b));
  if (offset <= kSlowMoverFraction * largest_radius) {
    // Each end stays in a ball of radius `offset` about its mid-exposure
    // point, so every axis point (1 - s) a + s b stays within `offset` of the
    // mid axis's, and the capsule in capsule(mid a, mid b, largest radius +
    // offset).
    const double R = largest_radius + offset;
    const Eigen::Vector3d& a = c.a[kSteps / 2];
    const Eigen::Vector3d& e = c.b[kSteps / 2];
    ScreenBounds b;
    if (!add_axis(a, e, R, &b)) return false;
    AppendRect(camera, b, out);
    return !sun || add_shadow_axis(a, e, R);
  }
  const int sub = distorted ? 4 : 1;
  for (int k = 0; k + 1 < kSteps; ++k) {
    const double r = std::max({c.ra[k], c.rb[k], c.ra[k + 1], c.rb[k + 1]});
    ScreenBounds b;
    for (int q = 0; q <= sub; ++q) {
      const double f = double(q) / sub;
      const Eigen::Vector3d a = c.a[k] + (c.a[k + 1] - c.a[k]) * f;
      const Eigen::Vector3d e = c.b[k] + (c.b[k + 1] - c.b[k]) * f;
      if (!add_axis(a, e, r, &b)) return false;
    }
    AppendRect(camera, b, out);
    if (sun) {
      // The capsule over the step lies in the capsule about its mid axis of
      // radius R: the largest radius + half the end points' displacement.
      const double d = 0.5 * std::max((c.a[k + 1] - c.a[k]).norm(), (c.b[k + 1] - c.b[k]).norm());
      if (!add_shadow_axis(0.5 * (c.a[k] + c.a[k + 1]), 0.5 * (c.b[k] + c.b[k + 1]), r + d)) {
        return false;
      }
    }
  }
  return true;
}

// A screen box and the primitive whose motion (or shadow) it holds.
struct PrimitiveBox {
  int primitive = -1;  // -1: the whole-image fallback
  cv::Rect box;
};

// The boxes of every primitive (spheres first, then each body's capsules, in
// order; a primitive's boxes in time order, each followed by its shadow's),
// or the single whole-image fallback when a primitive comes behind or too
// close to the camera, where no useful box exists. The primitives are
// bounded independently through `run`; the result is the same however it
// splits them.
std::vector<PrimitiveBox> ComputePrimitiveBoxes(const Camera& camera, const FrameMotion& m,
                                                const Eigen::Vector3d* sun,
                                                const RangeRunner& run) {
  bool distorted = false;
  for (double k : camera.distortion) distorted = distorted || k != 0;
  std::vector<const FrameMotion::Capsule*> capsules;
  for (const std::vector<FrameMotion::Capsule>& body : m.bodies) {
    for (const FrameMotion::Capsule& c : body) capsules.push_back(&c);
  }
  const int spheres = static_cast<int>(m.spheres.size());
  const int n = spheres + static_cast<int>(capsules.size());
  std::vector<std::vector<cv::Rect>> boxes_of(n);
  std::vector<char> bounded(n, 0);
  run(n, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      bounded[i] = i < spheres
                       ? SphereBoxes(camera, m.spheres[i], sun, distorted ? 4 : 1, &boxes_of[i])
                       : CapsuleBoxes(camera, *capsules[i - spheres], sun, distorted, &boxes_of[i]);
    }
  });
  std::vector<PrimitiveBox> out;
  for (int i = 0; i < n; ++i) {
    if (!bounded[i]) return {{-1, cv::Rect(0, 0, camera.width, camera.height)}};
    for (const cv::Rect& r : boxes_of[i]) out.push_back({i, r});
  }
  return out;
}

std::vector<cv::Rect> ComputeBoxes(const Camera& camera, const FrameMotion& m,
                                   const Eigen::Vector3d* sun, const RangeRunner& run) {
  std::vector<cv::Rect> out;
  for (const PrimitiveBox& b : ComputePrimitiveBoxes(camera, m, sun, run)) out.push_back(b.box);
  return out;
}

// Screen path length (px) over the exposure union of each mover primitive, in
// ComputePrimitiveBoxes' order: of a sphere's centre, of a capsule's end point
// that travels further (a rigid segment's points move no further than its
// ends, up to the lens's curvature). Infinite when a point leaves the front of
// the camera.
std::vector<double> PrimitiveScreenMotion(const Camera& camera, const FrameMotion& m) {
  auto path = [&camera](const std::array<Eigen::Vector3d, kSteps>& p) {
    double length = 0;
    std::optional<Eigen::Vector2d> prev = camera.ProjectToPixel(p[0]);
    for (int k = 1; k < kSteps && prev; ++k) {
      const std::optional<Eigen::Vector2d> next = camera.ProjectToPixel(p[k]);
      if (!next) return kDInf;
      length += (*next - *prev).norm();
      prev = next;
    }
    return prev ? length : kDInf;
  };
  std::vector<double> out;
  for (const FrameMotion::Sphere& s : m.spheres) out.push_back(path(s.centre));
  for (const std::vector<FrameMotion::Capsule>& body : m.bodies) {
    for (const FrameMotion::Capsule& c : body) out.push_back(std::max(path(c.a), path(c.b)));
  }
  return out;
}

// How many of the time samples each pixel of `area` casts (RenderOptions::
// motion_px_per_time_sample): the most any primitive whose boxes cover the
// pixel needs, each the smallest divisor of time_samples that gives at most
// that many px of motion per sample. Pixels no box covers keep 1.
struct TimeSampleMap {
  cv::Rect area;
  std::vector<uint8_t> count;  // row-major over area
  int At(int x, int y) const {
    return count[static_cast<size_t>(y - area.y) * area.width + (x - area.x)];
  }
};

TimeSampleMap MakeTimeSampleMap(const Camera& camera, const FrameMotion& m,
                                const std::vector<PrimitiveBox>& boxes, const cv::Rect& area,
                                int time_samples, double px_per_sample) {
  TimeSampleMap map{area, std::vector<uint8_t>(static_cast<size_t>(area.area()), 1)};
  const std::vector<double> motion = PrimitiveScreenMotion(camera, m);
  std::vector<uint8_t> need(motion.size());
  for (size_t i = 0; i < motion.size(); ++i) {
    const double wanted = std::ceil(motion[i] / px_per_sample);
    int n = time_samples;
    for (int d = 1; d <= time_samples; ++d) {
      if (time_samples % d == 0 && d >= wanted) {
        n = d;
        break;
      }
    }
    need[i] = static_cast<uint8_t>(n);
  }
  for (const PrimitiveBox& pb : boxes) {
    const cv::Rect b = pb.box & area;
    const uint8_t n = pb.primitive >= 0 ? need[pb.primitive] : static_cast<uint8_t>(time_samples);
    for (int y = b.y; y < b.y + b.height; ++y) {
      uint8_t* row = &map.count[static_cast<size_t>(y - area.y) * area.width];
      for (int x = b.x; x < b.x + b.width; ++x) row[x - area.x] = std::max(row[x - area.x], n);
    }
  }
  return map;
}

// Balls whose union holds every mover at every time of the frame, with a
// margin for float rounding: a ray that misses them all misses every mover at
// any time, so RenderFrame gives such a sample the background without casting
// its time rays (the image does not change). Over one time step interval a
// capsule lies in capsule(mid a, mid b, largest radius + half the largest end
// point displacement), and balls of radius 1.2 R spaced <= 1.3 R along an
// axis cover the capsule of radius R about it (1 + 0.65² < 1.2²).
std::vector<Eigen::Vector4d> HullBalls(const FrameMotion& m) {
  std::vector<Eigen::Vector4d> out;
  auto chain = [&out](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
    const int n = std::clamp(static_cast<int>(std::ceil((b - a).norm() / (1.3 * r))), 1, 1000);
    const double rh = 1.2 * r + 1e-3;
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector3d p = a + (b - a) * (double(i) / n);
      out.emplace_back(p.x(), p.y(), p.z(), rh);
    }
  };
  for (const FrameMotion::Sphere& s : m.spheres) {
    for (int k = 0; k + 1 < kSteps; ++k) chain(s.centre[k], s.centre[k + 1], s.radius);
  }
  for (const std::vector<FrameMotion::Capsule>& body : m.bodies) {
    for (const FrameMotion::Capsule& c : body) {
      for (int k = 0; k + 1 < kSteps; ++k) {
        const double d = 0.5 * std::max((c.a[k + 1] - c.a[k]).norm(), (c.b[k + 1] - c.b[k]).norm());
        const double r = std::max({c.ra[k], c.rb[k], c.ra[k + 1], c.rb[k + 1]}) + d;
        chain(0.5 * (c.a[k] + c.a[k + 1]), 0.5 * (c.b[k] + c.b[k + 1]), r);
      }
    }
  }
  return out;
}

// The union of some pixel boxes as merged [x0, x1) spans per row.
struct Region {
  int y0 = 0, y1 = 0;
  std::vector<std::vector<std::pair<int, int>>> spans;  // row y at spans[y - y0]
};

Region MakeRegion(const std::vector<cv::Rect>& boxes) {
  Region region;
  if (boxes.empty()) return region;
  region.y0 = std::numeric_limits<int>::max();
  region.y1 = std::numeric_limits<int>::min();
  for (const cv::Rect& b : boxes) {
    region.y0 = std::min(region.y0, b.y);
    region.y1 = std::max(region.y1, b.y + b.height);
  }
  region.spans.resize(region.y1 - region.y0);
  for (const cv::Rect& b : boxes) {
    for (int y = b.y; y < b.y + b.height; ++y) {
      region.spans[y - region.y0].emplace_back(b.x, b.x + b.width);
    }
  }
  for (auto& row : region.spans) {
    std::sort(row.begin(), row.end());
    std::vector<std::pair<int, int>> merged;
    for (const auto& s : row) {
      if (!merged.empty() && s.first <= merged.back().second) {
        merged.back().second = std::max(merged.back().second, s.second);
      } else {
        merged.push_back(s);
      }
    }
    row = std::move(merged);
  }
  return region;
}

// What an Embree geometry of a frame scene is.
enum class GeomKind : uint8_t { kField, kSphere, kBodyCurves, kBodySpheres };
struct GeomInfo {
  GeomKind kind = GeomKind::kField;
  int mover = -1;                    // index into spheres or bodies
  std::vector<int> segment_of_prim;  // bodies: primID -> segment index
};

// The movers of one frame as Embree geometry (plus the field for the reference).
struct FrameScene {
  explicit FrameScene(const EmbreeDevice& device) : scene(device) {}
  EmbreeScene scene;
  std::vector<EmbreeGeometry> geoms;
  std::vector<GeomInfo> info;  // by geomID

  void Attach(EmbreeGeometry geom, GeomInfo gi) {
    const unsigned id = scene.Attach(geom);
    geoms.push_back(std::move(geom));
    if (info.size() <= id) info.resize(id + 1);
    info[id] = std::move(gi);
  }
};

// One accumulated spatial sample: exactly `base` when no time ray met a mover,
// else the mean of the per-ray colours in time order. Both render paths resolve
// their samples through this, so equal hits give equal bytes.
struct SampleSum {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  bool any_mover = false;

  void Add(const Eigen::Vector3f& c, bool mover) {
    sum += c;
    any_mover = any_mover || mover;
  }
  Eigen::Vector3f Resolve(const Eigen::Vector3f& base, float inv_t) const {
    return any_mover ? Eigen::Vector3f(sum * inv_t) : base;
  }
};

// Sets lane j of an Embree ray packet (RTCRay4, RTCRay8) to ray r over
// [0, tfar] at `time`.
template <typename Packet>
void SetRayLane(Packet* p, int j, const SampleRay& r, float tfar, float time) {
  p->org_x[j] = r.org[0];
  p->org_y[j] = r.org[1];
  p->org_z[j] = r.org[2];
  p->tnear[j] = 0.0f;
  p->dir_x[j] = r.dir[0];
  p->dir_y[j] = r.dir[1];
  p->dir_z[j] = r.dir[2];
  p->time[j] = time;
  p->tfar[j] = tfar;
  p->mask[j] = 0xFFFFFFFFu;
  p->id[j] = 0;
  p->flags[j] = 0;
}

// Intersects one spatial sample's rays at n times (same origin, direction and
// tfar) with `scene`, in packets of 8 (a packet's rays share their path and
// Embree traces them together, about twice as fast as single rays). Both
// render paths trace through this.
void IntersectTimes(RTCScene scene, RTCIntersectContext* ctx, const SampleRay& r, float tfar,
                    const float* times, int n, RTCRayHit* out) {
  for (int base = 0; base < n; base += 8) {
    const int m = std::min(8, n - base);
    alignas(32) int valid[8];
    alignas(32) RTCRayHit8 rh;
    for (int j = 0; j < 8; ++j) {
      valid[j] = j < m ? -1 : 0;
      SetRayLane(&rh.ray, j, r, tfar, j < m ? times[base + j] : 0.0f);
      rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.primID[j] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(valid, scene, ctx, &rh);
    for (int j = 0; j < m; ++j) {
      RTCRayHit& o = out[base + j];
      o = MakeRayHit(r, rh.ray.tfar[j], rh.ray.time[j]);
      o.hit.geomID = rh.hit.geomID[j];
      o.hit.primID = rh.hit.primID[j];
      o.hit.Ng_x = rh.hit.Ng_x[j];
      o.hit.Ng_y = rh.hit.Ng_y[j];
      o.hit.Ng_z = rh.hit.Ng_z[j];
    }
  }
}

// Occlusion of one ray (to infinity) at n times by `scene`, in packets of 8:
// out[t] = 1 when something meets it at times[t]. Both render paths cast the
// movers' shadow rays through this, one per spatial sample at its middle time
// stratum (a shadow moves little within an exposure; the pixel's spatial
// samples, at different times, still blur it somewhat) — 1/T of the cost.
void OccludedTimes(RTCScene scene, RTCIntersectContext* ctx, const SampleRay& r, const float* times,
                   int n, char* out) {
  for (int base = 0; base < n; base += 8) {
    const int m = std::min(8, n - base);
    alignas(32) int valid[8];
    alignas(32) RTCRay8 ray;
    for (int j = 0; j < 8; ++j) {
      valid[j] = j < m ? -1 : 0;
      SetRayLane(&ray, j, r, kInf, j < m ? times[base + j] : 0.0f);
    }
    rtcOccluded8(valid, scene, ctx, &ray);
    for (int j = 0; j < m; ++j) out[base + j] = ray.tfar[j] < 0.0f ? 1 : 0;
  }
}

// out[i] = 1 when ray i (from tnear 0 to tfar[i], at time 0) meets `scene`,
// in 4-wide packets: for the hull probes of a pixel's coherent samples,
// whose answers only decide which samples get time rays (the hulls carry a
// margin, so they need not match single-ray traversal to the last ulp).
void OccludedPackets(RTCScene scene, RTCIntersectContext* ctx, const SampleRay* rays,
                     const float* tfar, int n, char* out) {
  for (int base = 0; base < n; base += 4) {
    const int m = std::min(4, n - base);
    alignas(16) int valid[4];
    alignas(16) RTCRay4 ray;
    for (int j = 0; j < 4; ++j) {
      const int i = base + std::min(j, m - 1);  // idle lanes repeat the last ray
      valid[j] = j < m ? -1 : 0;
      SetRayLane(&ray, j, rays[i], tfar[i], 0.0f);
    }
    rtcOccluded4(valid, scene, ctx, &ray);
    for (int j = 0; j < m; ++j) out[base + j] = ray.tfar[j] < 0.0f ? 1 : 0;
  }
}

}  // namespace

namespace {

// Adds the wall time since the previous lap to a RenderStageStats field.
class StageClock {
 public:
  explicit StageClock(RenderStageStats* sink) : sink_(sink), last_(Clock::now()) {}
  void Lap(double RenderStageStats::*stage) {
    const Clock::time_point now = Clock::now();
    sink_->*stage += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  using Clock = std::chrono::steady_clock;
  RenderStageStats* sink_;
  Clock::time_point last_;
};

}  // namespace

struct StadiumRenderer::Impl {
  StadiumOptions stadium;
  RenderOptions render;
  uint64_t seed;
  StadiumMesh mesh;
  EmbreeDevice device;
  EmbreeScene static_scene;
  std::unique_ptr<ParallelRunner> runner;
  std::list<Background> cache;  // most recently used first
  int s_axis, s2, t_count;
  std::vector<double> sub_offsets;  // sub-pixel offsets per axis
  Eigen::Vector3d sun_direction;
  // Movers shadow ground-level static surfaces (StadiumOptions::mover_shadows,
  // a sun above kMinShadowSunZ).
  bool mover_shadows = false;
  RenderStageStats stage_stats;

  Impl(const StadiumOptions& so, const RenderOptions& ro, uint64_t sd)
      : stadium(so), render(ro), seed(sd), mesh(BuildStadiumMesh(so)), static_scene(device) {
    render.Check();
    sun_direction = SunDirection(stadium);
    mover_shadows =
        stadium.mover_shadows && stadium.sun_irradiance > 0 && sun_direction.z() >= kMinShadowSunZ;
    s_axis = render.spatial_samples_per_axis;
    s2 = s_axis * s_axis;
    t_count = render.time_samples;
    for (int i = 0; i < s_axis; ++i) sub_offsets.push_back((i + 0.5) / s_axis - 0.5);
    EmbreeGeometry tris = MakeTriangles();
    static_scene.Attach(tris);
    static_scene.Commit();
    runner = std::make_unique<ParallelRunner>(render.num_threads);
  }

  EmbreeGeometry MakeTriangles() const {
    EmbreeGeometry geom(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom.get(), RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          mesh.vertices.size()));
    geom.ThrowIfError("rtcSetNewGeometryBuffer(vertex)");
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
      for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.vertices[i][k];
    }
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh.triangles.size()));
    geom.ThrowIfError("rtcSetNewGeometryBuffer(index)");
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) idx[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
    }
    geom.Commit();
    return geom;
  }

  // n spheres (x, y, z, r) with `steps` time steps (1: static): point(i, k)
  // gives sphere i at step k.
  template <typename F>
  EmbreeGeometry MakeSpheres(int n, const F& point, int steps = kSteps) const {
    EmbreeGeometry geom(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    rtcSetGeometryTimeStepCount(geom.get(), steps);
    geom.ThrowIfError("rtcSetGeometryTimeStepCount(spheres)");
    for (int k = 0; k < steps; ++k) {
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
          geom.get(), RTC_BUFFER_TYPE_VERTEX, k, RTC_FORMAT_FLOAT4, 4 * sizeof(float), n));
      geom.ThrowIfError("rtcSetNewGeometryBuffer(sphere vertex)");
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector4d p = point(i, k);
        for (int c = 0; c < 4; ++c) v[4 * i + c] = static_cast<float>(p[c]);
      }
    }
    geom.Commit();
    return geom;
  }

  // Motion-blurred capped cones (Embree cone linear curves), one unconnected
  // two-point curve per capsule; the end spheres come separately.
  EmbreeGeometry MakeCapsules(const std::vector<const FrameMotion::Capsule*>& caps) const {
    const size_t n = caps.size();
    EmbreeGeometry geom(device, RTC_GEOMETRY_TYPE_CONE_LINEAR_CURVE);
    rtcSetGeometryTimeStepCount(geom.get(), kSteps);
    geom.ThrowIfError("rtcSetGeometryTimeStepCount(capsules)");
    for (int k = 0; k < kSteps; ++k) {
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
          geom.get(), RTC_BUFFER_TYPE_VERTEX, k, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 2 * n));
      geom.ThrowIfError("rtcSetNewGeometryBuffer(curve vertex)");
      for (size_t i = 0; i < n; ++i) {
        const FrameMotion::Capsule& c = *caps[i];
        for (int d = 0; d < 3; ++d) {
          v[8 * i + d] = static_cast<float>(c.a[k][d]);
          v[8 * i + 4 + d] = static_cast<float>(c.b[k][d]);
        }
        v[8 * i + 3] = static_cast<float>(c.ra[k]);
        v[8 * i + 7] = static_cast<float>(c.rb[k]);
      }
    }
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, sizeof(unsigned), n));
    geom.ThrowIfError("rtcSetNewGeometryBuffer(curve index)");
    for (size_t i = 0; i < n; ++i) idx[i] = static_cast<unsigned>(2 * i);
    auto* flags = static_cast<uint8_t*>(rtcSetNewGeometryBuffer(
        geom.get(), RTC_BUFFER_TYPE_FLAGS, 0, RTC_FORMAT_UCHAR, sizeof(uint8_t), n));
    geom.ThrowIfError("rtcSetNewGeometryBuffer(curve flags)");
    std::fill(flags, flags + n, uint8_t{0});  // no neighbours: flat caps at both ends
    geom.Commit();
    return geom;
  }

  // A scene with every mover of `m` (and the field first when with_field).
  std::unique_ptr<FrameScene> BuildScene(const FrameMotion& m, bool with_field) const {
    auto fs = std::make_unique<FrameScene>(device);
    if (with_field) fs->Attach(MakeTriangles(), GeomInfo{GeomKind::kField, -1, {}});
    for (size_t i = 0; i < m.spheres.size(); ++i) {
      const FrameMotion::Sphere& s = m.spheres[i];
      fs->Attach(MakeSpheres(1,
                             [&s](int, int k) {
                               return Eigen::Vector4d(s.centre[k].x(), s.centre[k].y(),
                                                      s.centre[k].z(), s.radius);
                             }),
                 GeomInfo{GeomKind::kSphere, static_cast<int>(i), {}});
    }
    // A body is one geometry of capped cones (radius linear from end to end)
    // plus one of spheres at every capsule end. Their union is the capsule
    // (for tapered ones within ~(Δr/length)² · r of the tangent hull, far below
    // a pixel). Embree's round linear curves would give the hull directly, but
    // they and cone curves alike have no surface for rays within about 1e-3
    // rad of their axis; the end spheres fill that hole (an end-on capsule
    // shows its near end sphere), and cones are faster to intersect.
    for (size_t i = 0; i < m.bodies.size(); ++i) {
      struct Ball {
        const FrameMotion::Capsule* c;
        bool end_b;
      };
      std::vector<const FrameMotion::Capsule*> curves;
      std::vector<Ball> balls;
      GeomInfo curve_info{GeomKind::kBodyCurves, static_cast<int>(i), {}};
      GeomInfo ball_info{GeomKind::kBodySpheres, static_cast<int>(i), {}};
      for (size_t j = 0; j < m.bodies[i].size(); ++j) {
        const FrameMotion::Capsule& c = m.bodies[i][j];
        balls.push_back({&c, false});
        ball_info.segment_of_prim.push_back(static_cast<int>(j));
        if (c.as_sphere) continue;
        balls.push_back({&c, true});
        ball_info.segment_of_prim.push_back(static_cast<int>(j));
        curves.push_back(&c);
        curve_info.segment_of_prim.push_back(static_cast<int>(j));
      }
      if (!curves.empty()) fs->Attach(MakeCapsules(curves), std::move(curve_info));
      if (!balls.empty()) {
        fs->Attach(MakeSpheres(static_cast<int>(balls.size()),
                               [&balls](int b, int k) {
                                 const Ball& ball = balls[b];
                                 const Eigen::Vector3d& p =
                                     ball.end_b ? ball.c->b[k] : ball.c->a[k];
                                 const double r = ball.end_b ? ball.c->rb[k] : ball.c->ra[k];
                                 return Eigen::Vector4d(p.x(), p.y(), p.z(), r);
                               }),
                   std::move(ball_info));
      }
    }
    fs->scene.Commit();
    return fs;
  }

  template <typename F>
  void ForRows(int y0, int y1, const F& f) const {
    if (y1 <= y0) return;
    runner->For(y0, y1, f);
  }

  // ForRows as a RangeRunner: parallel over this renderer's threads.
  RangeRunner Runner() const {
    return [this](int n, const std::function<void(int, int)>& f) { ForRows(0, n, f); };
  }

  SampleRay RayAt(const Camera& camera, int x, int y, int s) const {
    const Eigen::Vector2d sub(x + sub_offsets[s % s_axis], y + sub_offsets[s / s_axis]);
    return ToSampleRay(camera.RayThroughPixel(sub));
  }

  static SampleRay ToSampleRay(const Ray3d& ray) {
    SampleRay r;
    for (int k = 0; k < 3; ++k) {
      r.org[k] = static_cast<float>(ray.origin[k]);
      r.dir[k] = static_cast<float>(ray.direction[k]);
    }
    return r;
  }

  Eigen::Vector3f StaticRadiance(const RTCRayHit& rh, bool* can_shadow = nullptr) const {
    if (can_shadow) *can_shadow = false;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
      return SkyRadiance(Eigen::Vector3d(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z).normalized(),
                         stadium);
    }
    const unsigned prim = rh.hit.primID;
    const Eigen::Vector3d n = FacingNormal(rh);
    const Eigen::Vector3d p = HitPoint(rh);
    const Eigen::Vector3f albedo = SurfaceAlbedo(mesh, static_cast<int>(prim), p, stadium);
    const double vis = SunVisibility(p, n);
    if (can_shadow) {
      *can_shadow =
          mover_shadows && vis > 0 && p.z() <= kShadowGroundTopM && n.dot(sun_direction) > 0;
    }
    return ShadeLambert(albedo, n, stadium, vis);
  }

  // The same static hit with the sun hidden (by a mover's shadow).
  Eigen::Vector3f ShadowedRadiance(const RTCRayHit& rh) const {
    const Eigen::Vector3d p = HitPoint(rh);
    return ShadeLambert(SurfaceAlbedo(mesh, static_cast<int>(rh.hit.primID), p, stadium),
                        FacingNormal(rh), stadium, 0.0);
  }

  // The ray from a static hit toward the sun (the one SunVisibility casts).
  SampleRay SunRay(const RTCRayHit& rh) const {
    const Eigen::Vector3d o = HitPoint(rh) + kShadowOffsetM * FacingNormal(rh);
    SampleRay r;
    for (int k = 0; k < 3; ++k) {
      r.org[k] = static_cast<float>(o[k]);
      r.dir[k] = static_cast<float>(sun_direction[k]);
    }
    return r;
  }

  Eigen::Vector3d FacingNormal(const RTCRayHit& rh) const {
    const Eigen::Vector3f& nf = mesh.normal[rh.hit.primID];
    const float facing = nf.x() * rh.ray.dir_x + nf.y() * rh.ray.dir_y + nf.z() * rh.ray.dir_z;
    return (facing <= 0 ? nf : Eigen::Vector3f(-nf)).cast<double>();
  }

  static Eigen::Vector3d HitPoint(const RTCRayHit& rh) {
    return Eigen::Vector3d(rh.ray.org_x, rh.ray.org_y, rh.ray.org_z) +
           static_cast<double>(rh.ray.tfar) *
               Eigen::Vector3d(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
  }

  // 1 when the sun is seen from surface point p with facing unit normal n
  // past the static field, else 0 (also 1 without sun or shadows, and where
  // the sun term vanishes anyway: n·sun <= 0). The ray starts
  // kShadowOffsetM off the surface so the surface does not shadow itself.
  static constexpr double kShadowOffsetM = 2e-3;
  double SunVisibility(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const {
    if (!stadium.sun_shadows || !(stadium.sun_irradiance > 0) || n.dot(sun_direction) <= 0) {
      return 1.0;
    }
    const Eigen::Vector3d o = p + kShadowOffsetM * n;
    SampleRay r;
    for (int k = 0; k < 3; ++k) {
      r.org[k] = static_cast<float>(o[k]);
      r.dir[k] = static_cast<float>(sun_direction[k]);
    }
    RTCRay ray = MakeRayHit(r, kInf, 0.0f).ray;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    rtcOccluded1(static_scene.get(), &ctx, &ray);
    return ray.tfar >= 0.0f ? 1.0 : 0.0;
  }

  // Radiance of a mover hit (geometry `gi`), shaded with Embree's normal.
  // sun_visibility: the static field's shadow on the sample, < 0 until the
  // sample's first sunward mover hit (in time order) computes it; later hits
  // of the same spatial sample reuse it (one shadow ray per sample, in both
  // render paths alike).
  Eigen::Vector3f MoverRadiance(const GeomInfo& gi, const RTCRayHit& rh,
                                const std::vector<MovingSphere>& spheres,
                                const std::vector<MovingBody>& bodies,
                                double* sun_visibility) const {
    Eigen::Vector3d n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
    const double len = n.norm();
    if (len > 0) n /= len;
    if (n.dot(Eigen::Vector3d(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z)) > 0) n = -n;
    const Eigen::Vector3f* albedo = nullptr;
    if (gi.kind == GeomKind::kSphere) {
      albedo = &spheres[gi.mover].albedo;
    } else {
      const MovingBody& body = bodies[gi.mover];
      albedo = &body.albedo[body.albedo.size() == 1 ? 0 : gi.segment_of_prim[rh.hit.primID]];
    }
    // ShadeLambert with the sun direction computed once; the static field
    // shadows movers too.
    double sun = stadium.sun_irradiance * std::max(0.0, n.dot(sun_direction));
    if (sun > 0) {
      if (*sun_visibility < 0) *sun_visibility = SunVisibility(HitPoint(rh), n);
      sun *= *sun_visibility;
    }
    const double sky = stadium.sky_irradiance * (0.5 + 0.5 * n.z());
    return *albedo * static_cast<float>((sun + sky) / kPi);
  }

  static int InstanceId(const GeomInfo& gi, const std::vector<MovingSphere>& spheres,
                        const std::vector<MovingBody>& bodies) {
    switch (gi.kind) {
      case GeomKind::kSphere:
        return spheres[gi.mover].instance_id;
      case GeomKind::kBodyCurves:
      case GeomKind::kBodySpheres:
        return bodies[gi.mover].instance_id;
      case GeomKind::kField:
        break;
    }
    return -1;
  }

  // The sun direction for ComputeBoxes' shadow boxes, nullptr without mover shadows.
  const Eigen::Vector3d* ShadowSun() const { return mover_shadows ? &sun_direction : nullptr; }

  // Key of the random stream family of (camera, frame).
  uint64_t FrameKey(const Camera& camera, int frame) const {
    return SplitMix64(seed ^ SplitMix64(Fnv1a64(camera.name) ^ SplitMix64(static_cast<uint64_t>(
                                                                   static_cast<int64_t>(frame)))));
  }

  // Embree times in [0, 1] (over the exposure union [t0, t0 + span]) of the
  // samples of pixel (x, y): times[s * T + t]. Sample s, time stratum t gets
  // stratum k = t·S² + perm_t(s) of the row's shutter, jittered within it.
  void PixelTimes(const Camera& camera, int frame, uint64_t frame_key, int x, int y, double t0,
                  double span, float* times) const {
    pcg32 rng(frame_key, static_cast<uint64_t>(y) * static_cast<uint64_t>(camera.width) +
                             static_cast<uint64_t>(x));
    const double n = static_cast<double>(s2) * t_count;
    const double row_open =
        camera.FrameOpenTime(frame) + camera.rolling_shutter_s * y / camera.height;
    int perm[64];
    for (int t = 0; t < t_count; ++t) {
      for (int s = 0; s < s2; ++s) perm[s] = s;
      for (int s = s2 - 1; s > 0; --s) std::swap(perm[s], perm[rng(static_cast<uint32_t>(s + 1))]);
      for (int s = 0; s < s2; ++s) {
        const double u = (rng() >> 8) * (1.0 / 16777216.0);
        const double time = row_open + camera.shutter_s * ((t * s2 + perm[s]) + u) / n;
        times[s * t_count + t] =
            span > 0 ? static_cast<float>(std::clamp((time - t0) / span, 0.0, 1.0)) : 0.0f;
      }
    }
  }

  Background& GetBackground(const Camera& camera) {
    const CameraKey key(camera);
    for (auto it = cache.begin(); it != cache.end(); ++it) {
      if (it->key == key) {
        cache.splice(cache.begin(), cache, it);
        return cache.front();
      }
    }
    cache.push_front(CastBackground(camera, nullptr));
    if (cache.size() > kMaxCachedBackgrounds) cache.pop_back();
    return cache.front();
  }

  // Casts the s2 background samples of pixel (x, y) through `rc` into bg's
  // samples and rays; returns the pixel's linear value (their MeanColour).
  Eigen::Vector3f CastBackgroundPixel(const Camera& rc, int x, int y, int width,
                                      RTCIntersectContext* ctx, Eigen::Vector3f* colours,
                                      Background* bg) const {
    const size_t first = (static_cast<size_t>(y) * width + x) * s2;
    BgSample* out = &bg->samples[first];
    for (int s = 0; s < s2; ++s) {
      bg->rays[first + s] = RayAt(rc, x, y, s);
      RTCRayHit rh = MakeRayHit(bg->rays[first + s], kInf, 0.0f);
      rtcIntersect1(static_scene.get(), ctx, &rh);
      bool can_shadow = false;
      const Eigen::Vector3f c = StaticRadiance(rh, &can_shadow);
      const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      out[s] = {c.x(),
                c.y(),
                c.z(),
                hit ? rh.ray.tfar : kInf,
                hit ? rh.hit.primID : RTC_INVALID_GEOMETRY_ID,
                can_shadow};
      colours[s] = c;
    }
    return MeanColour(colours, s2);
  }

  // The static field through `camera`, or through its jittered rows (one
  // camera per row) when `rows` is given.
  Background CastBackground(const Camera& camera, const std::vector<Camera>* rows) {
    Background bg{CameraKey(camera), {}, cv::Mat(camera.height, camera.width, CV_8UC3), {}, {}, {}};
    bg.samples.resize(static_cast<size_t>(camera.width) * camera.height * s2);
    bg.rays.resize(bg.samples.size());
    ForRows(0, camera.height, [&](int y0, int y1) {
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      std::vector<Eigen::Vector3f> colours(s2);
      for (int y = y0; y < y1; ++y) {
        uint8_t* row = bg.image.ptr<uint8_t>(y);
        const Camera& rc = rows ? (*rows)[y] : camera;
        for (int x = 0; x < camera.width; ++x) {
          CastBackgroundPixel(rc, x, y, camera.width, &ctx, colours.data(), &bg);
          EncodePixel(colours.data(), s2, row + 3 * x);
        }
      }
    });
    device.ThrowIfError("background render");
    return bg;
  }

  // Per-camera buffers for the jittered frames' exactly cast pixels (only
  // those a frame marks are written and read).
  std::map<std::string, Background> jitter_scratch;

  Background& JitterScratch(const Camera& camera) {
    const CameraKey key(camera);
    auto it = jitter_scratch.find(camera.name);
    if (it == jitter_scratch.end() || !(it->second.key == key)) {
      Background bg{key, {}, {}, {}, {}, {}};
      bg.samples.resize(static_cast<size_t>(camera.width) * camera.height * s2);
      bg.rays.resize(bg.samples.size());
      it = jitter_scratch.insert_or_assign(camera.name, std::move(bg)).first;
    }
    return it->second;
  }

  // Camera-frame direction (x, y, 1) of every pixel centre's undistorted ray.
  const std::vector<Eigen::Vector3f>& CentreDirections(Background& bg, const Camera& camera) {
    if (!bg.centre_dirs.empty()) return bg.centre_dirs;
    bg.centre_dirs.resize(static_cast<size_t>(camera.width) * camera.height);
    ForRows(0, camera.height, [&](int y0, int y1) {
      for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < camera.width; ++x) {
          const Eigen::Vector2d u = camera.Undistort(
              Eigen::Vector2d((x - camera.cx) / camera.fx, (y - camera.cy) / camera.fy));
          bg.centre_dirs[static_cast<size_t>(y) * camera.width + x] =
              Eigen::Vector3f(static_cast<float>(u.x()), static_cast<float>(u.y()), 1.0f);
        }
      }
    });
    return bg.centre_dirs;
  }

  // How a jittered frame's rows see the cached nominal background. A row
  // camera is the nominal one rotated about its centre, so along any ray it
  // sees exactly the static scene the nominal camera sees along that ray.
  struct BackgroundWarp {
    const Background* nominal = nullptr;
    const std::vector<Eigen::Vector3f>* centre_dirs = nullptr;
    std::vector<Eigen::Matrix3f> nominal_from_row;  // per row: row camera frame -> nominal
    // Per row: a nominal ray's world direction -> the row camera's ray through
    // the same sub-pixel point.
    std::vector<Eigen::Matrix3f> row_ray_from_nominal_ray;
    bool distorted = false;
  };

  BackgroundWarp MakeBackgroundWarp(const Camera& camera, const std::vector<Camera>& rows) {
    BackgroundWarp warp;
    Background& nominal = GetBackground(camera);
    warp.nominal = &nominal;
    warp.centre_dirs = &CentreDirections(nominal, camera);
    warp.distorted = std::any_of(camera.distortion.begin(), camera.distortion.end(),
                                 [](double k) { return k != 0.0; });
    warp.nominal_from_row.resize(camera.height);
    warp.row_ray_from_nominal_ray.resize(camera.height);
    for (int y = 0; y < camera.height; ++y) {
      const Eigen::Quaterniond nominal_from_row =
          camera.cam_from_world.rotation * rows[y].cam_from_world.rotation.inverse();
      warp.nominal_from_row[y] = nominal_from_row.toRotationMatrix().cast<float>();
      // world_from_row · nominal_from_world = row rotation conjugated into the world.
      warp.row_ray_from_nominal_ray[y] =
          (rows[y].cam_from_world.rotation.inverse() * camera.cam_from_world.rotation)
              .toRotationMatrix()
              .cast<float>();
    }
    return warp;
  }

  // The s2 sample colours of jittered pixel (x, y) from the nominal cache:
  // each the bilinear interpolation, over the nominal sub-pixel sample grid,
  // at the point where the sample's ray meets the nominal image (the pixel
  // centre's point plus the sample's offset: the rotation hardly turns a
  // pixel's footprint). False when that point leaves the grid.
  bool WarpedSamples(const BackgroundWarp& warp, const Camera& camera, int x, int y,
                     Eigen::Vector3f* colours) const {
    const int w = camera.width, a = s_axis;
    const int gw = w * a, gh = camera.height * a;
    const Eigen::Vector3f d =
        warp.nominal_from_row[y] * (*warp.centre_dirs)[static_cast<size_t>(y) * w + x];
    if (!(d.z() > 1e-6f)) return false;
    Eigen::Vector2d n(d.x() / d.z(), d.y() / d.z());
    if (warp.distorted) n = camera.Distort(n);
    // Sample (sx, sy) of a pixel centred at u sits at grid coordinate u·a + sx.
    const double gu = (camera.fx * n.x() + camera.cx) * a;
    const double gv = (camera.fy * n.y() + camera.cy) * a;
    const double fu = std::floor(gu), fv = std::floor(gv);
    if (!(fu >= 0 && fv >= 0 && fu + a < gw && fv + a < gh)) return false;
    const int iu = static_cast<int>(fu), iv = static_cast<int>(fv);
    const float wu = static_cast<float>(gu - fu), wv = static_cast<float>(gv - fv);
    // Grid point (iu + k, iv + l) is sample (l', k') of pixel (iu/a + .., iv/a + ..):
    // its index splits into a column part and a row part.
    size_t column_offset[kMaxSamplesPerAxis + 1], row_offset[kMaxSamplesPerAxis + 1];
    for (int k = 0; k <= a; ++k) {
      const int gx = iu + k, gy = iv + k;
      column_offset[k] = static_cast<size_t>(gx / a) * s2 + gx % a;
      row_offset[k] = static_cast<size_t>(gy / a) * w * s2 + static_cast<size_t>(gy % a) * a;
    }
    const BgSample* samples = warp.nominal->samples.data();
    auto at = [&](int k, int l) {
      const BgSample& b = samples[row_offset[l] + column_offset[k]];
      return Eigen::Vector3f(b.r, b.g, b.b);
    };
    for (int sy = 0; sy < a; ++sy) {
      for (int sx = 0; sx < a; ++sx) {
        colours[sy * a + sx] = (1 - wv) * ((1 - wu) * at(sx, sy) + wu * at(sx + 1, sy)) +
                               wv * ((1 - wu) * at(sx, sy + 1) + wu * at(sx + 1, sy + 1));
      }
    }
    return true;
  }

  // The samples bg[first, first + s2) of a jittered-frame pixel the warp
  // reaches: rays (the nominal ones turned by the row's rotation), hit
  // depth, triangle and whether a mover may shadow it, cast exactly; colours
  // as given (the warped ones). Cheaper than CastBackgroundPixel: no
  // texture or shading, and a shadow ray only where a mover's shadow could fall.
  void CastBackgroundGeometry(const BackgroundWarp& warp, int y, size_t first,
                              RTCIntersectContext* ctx, const Eigen::Vector3f* colours,
                              Background* bg) const {
    const Eigen::Matrix3f& turn = warp.row_ray_from_nominal_ray[y];
    for (int s = 0; s < s2; ++s) {
      const SampleRay& nominal_ray = warp.nominal->rays[first + s];
      SampleRay& ray = bg->rays[first + s];
      const Eigen::Vector3f d =
          turn * Eigen::Vector3f(nominal_ray.dir[0], nominal_ray.dir[1], nominal_ray.dir[2]);
      for (int k = 0; k < 3; ++k) {
        ray.org[k] = nominal_ray.org[k];
        ray.dir[k] = d[k];
      }
      RTCRayHit rh = MakeRayHit(ray, kInf, 0.0f);
      rtcIntersect1(static_scene.get(), ctx, &rh);
      const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      bool can_shadow = false;
      if (hit && mover_shadows) {
        const Eigen::Vector3d n = FacingNormal(rh);
        const Eigen::Vector3d p = HitPoint(rh);
        can_shadow =
            p.z() <= kShadowGroundTopM && n.dot(sun_direction) > 0 && SunVisibility(p, n) > 0;
      }
      bg->samples[first + s] = {colours[s].x(),
                                colours[s].y(),
                                colours[s].z(),
                                hit ? rh.ray.tfar : kInf,
                                hit ? rh.hit.primID : RTC_INVALID_GEOMETRY_ID,
                                can_shadow};
    }
  }

  // The jittered frame's static background as a linear image (CV_32FC3
  // r, g, b) from the cache; pixels it cannot reach are set to 1 in *cast
  // (CV_8UC1) for exact casting.
  cv::Mat WarpBackground(const BackgroundWarp& warp, const Camera& camera, cv::Mat* cast) {
    cv::Mat linear(camera.height, camera.width, CV_32FC3);
    *cast = cv::Mat::zeros(camera.height, camera.width, CV_8UC1);
    ForRows(0, camera.height, [&](int y0, int y1) {
      std::vector<Eigen::Vector3f> colours(s2);
      for (int y = y0; y < y1; ++y) {
        cv::Vec3f* out = linear.ptr<cv::Vec3f>(y);
        uint8_t* flag = cast->ptr<uint8_t>(y);
        for (int x = 0; x < camera.width; ++x) {
          if (!WarpedSamples(warp, camera, x, y, colours.data())) {
            flag[x] = 1;
            continue;
          }
          const Eigen::Vector3f m = MeanColour(colours.data(), s2);
          out[x] = cv::Vec3f(m.x(), m.y(), m.z());
        }
      }
    });
    return linear;
  }

  // Casts the pixels set in `cast` exactly through their row cameras into bg
  // (samples and rays): the movers need each sample's ray, depth and hit.
  // Pixels the warp reaches (cast == 2) keep the warped colours, so that a
  // pixel a mover does not cover is the same with or without movers near it;
  // the others (cast == 1) take the cast colours, also into `linear`.
  void CastBackgroundPixels(const BackgroundWarp& warp, const Camera& camera,
                            const std::vector<Camera>& rows, const cv::Mat& cast, Background* bg,
                            cv::Mat* linear) {
    ForRows(0, camera.height, [&](int y0, int y1) {
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      std::vector<Eigen::Vector3f> colours(s2);
      for (int y = y0; y < y1; ++y) {
        const uint8_t* flag = cast.ptr<uint8_t>(y);
        cv::Vec3f* out = linear->ptr<cv::Vec3f>(y);
        for (int x = 0; x < camera.width; ++x) {
          if (!flag[x]) continue;
          if (flag[x] == 1) {
            const Eigen::Vector3f m =
                CastBackgroundPixel(rows[y], x, y, camera.width, &ctx, colours.data(), bg);
            out[x] = cv::Vec3f(m.x(), m.y(), m.z());
            continue;
          }
          WarpedSamples(warp, camera, x, y, colours.data());
          CastBackgroundGeometry(warp, y, (static_cast<size_t>(y) * camera.width + x) * s2, &ctx,
                                 colours.data(), bg);
        }
      }
    });
    device.ThrowIfError("jittered background");
  }

  // The linear image of a background (CV_32FC3 r, g, b): each pixel the
  // MeanColour of its samples, as EncodePixel averages them. Computed once.
  const cv::Mat& BackgroundLinear(Background& bg, const Camera& camera) {
    if (!bg.linear.empty()) return bg.linear;
    bg.linear.create(camera.height, camera.width, CV_32FC3);
    ForRows(0, camera.height, [&](int y0, int y1) {
      std::vector<Eigen::Vector3f> colours(s2);
      for (int y = y0; y < y1; ++y) {
        cv::Vec3f* row = bg.linear.ptr<cv::Vec3f>(y);
        for (int x = 0; x < camera.width; ++x) {
          const BgSample* in = &bg.samples[(static_cast<size_t>(y) * camera.width + x) * s2];
          for (int s = 0; s < s2; ++s) colours[s] = Eigen::Vector3f(in[s].r, in[s].g, in[s].b);
          const Eigen::Vector3f m = MeanColour(colours.data(), s2);
          row[x] = cv::Vec3f(m.x(), m.y(), m.z());
        }
      }
    });
    return bg.linear;
  }

  // ---- Camera effects ----
  struct EffectsState {
    CameraEffects effects;
    std::shared_ptr<const CameraJitter> jitter;  // when effects.jitter
  };
  std::map<std::string, EffectsState> effects;

  const EffectsState* EffectsOf(const Camera& camera) const {
    const auto it = effects.find(camera.name);
    return it == effects.end() ? nullptr : &it->second;
  }

  // One camera per row: `camera` rotated about its centre by the jitter at
  // the row's mid-exposure time. Also returns the largest rotation angle
  // (radians) over the rows in *max_angle.
  static std::vector<Camera> RowCameras(const Camera& camera, int frame, const CameraJitter& jitter,
                                        double* max_angle) {
    std::vector<Camera> rows(camera.height, camera);
    *max_angle = 0;
    for (int y = 0; y < camera.height; ++y) {
      const double t = camera.FrameOpenTime(frame) + camera.rolling_shutter_s * y / camera.height +
                       0.5 * camera.shutter_s;
      const Eigen::Vector3d a = jitter.Angles(t);
      *max_angle = std::max(*max_angle, a.cwiseAbs().sum());
      if (a.isZero(0.0)) continue;  // exactly the nominal camera
      Rigid3d jittered_from_nominal;
      jittered_from_nominal.rotation = jitter.CamFromNominal(t);
      rows[y].cam_from_world = jittered_from_nominal * camera.cam_from_world;
    }
    return rows;
  }

  // Jitter of a frame: per-row cameras (empty without jitter) and how far (px)
  // the jitter can move a point's image.
  struct FrameJitter {
    std::vector<Camera> rows;
    double pad_px = 0;
    const std::vector<Camera>* get() const { return rows.empty() ? nullptr : &rows; }
  };
  FrameJitter JitterOf(const Camera& camera, int frame) const {
    FrameJitter fj;
    const EffectsState* fx = EffectsOf(camera);
    if (!fx || !fx->jitter) return fj;
    double angle = 0;
    fj.rows = RowCameras(camera, frame, *fx->jitter, &angle);
    if (angle == 0) return FrameJitter{};  // every row is the nominal camera
    // A rotation by angle a moves the image of a ray at normalized radius ρ by
    // at most f·a·(1 + ρ²) (pan/tilt) and of one at ρ·f by ρ·f·a (roll); the
    // sum bounds both, times 1.5 for the lens and the rotations' order, + 2 px.
    const double f = std::max(camera.fx, camera.fy);
    const double rx = std::max(camera.cx + 0.5, camera.width - 0.5 - camera.cx) / camera.fx;
    const double ry = std::max(camera.cy + 0.5, camera.height - 0.5 - camera.cy) / camera.fy;
    const double rho2 = rx * rx + ry * ry;
    fj.pad_px = 1.5 * angle * f * (1.0 + rho2 + std::sqrt(rho2)) + 2.0;
    return fj;
  }

  const SensorOptions* SensorOf(const Camera& camera) const {
    const EffectsState* fx = EffectsOf(camera);
    if (!fx || !fx->effects.sensor || fx->effects.sensor->IsIdentity()) return nullptr;
    return &*fx->effects.sensor;
  }

  cv::Mat ApplySensorOnRunner(const SensorOptions& sensor, const cv::Mat& linear,
                              const Camera& camera, int frame) {
    return ApplySensor(sensor, linear, SensorNoiseKey(seed, camera.name, frame), *runner);
  }

  // ---- RenderFrame's steps (defined after it in this file's order of use).

  // The Embree scenes of the movers' static hull: `view` for the camera's
  // rays (used only when the camera is outside every hull ball, else every
  // ray would "hit" it anyway), `sun` for the shadow rays (empty without
  // mover shadows).
  struct MoverHulls {
    explicit MoverHulls(const EmbreeDevice& device) : view(device), sun(device) {}
    bool use_view = true;
    EmbreeScene view, sun;
  };
  // What every mover pixel of one frame reads.
  struct PixelJob {
    const Camera& camera;
    int frame;
    uint64_t frame_key;
    const FrameMotion& motion;
    const Background& bg;
    const FrameScene& fs;
    const MoverHulls& hulls;
    bool adaptive;  // time strata per pixel from time_map, else all t_count
    const TimeSampleMap& time_map;
    const std::vector<MovingSphere>& spheres;
    const std::vector<MovingBody>& bodies;
  };
  // One row chunk's buffers for ShadePixel (s2 samples, tn time strata) and
  // its count of samples that met a hull.
  struct PixelScratch {
    PixelScratch(int s2, int tn)
        : times(static_cast<size_t>(s2) * tn),
          chosen(tn),
          hits(tn),
          shadowed(tn),
          colours(s2),
          probe_rays(s2),
          sun_ray_of(s2),
          probe_far(s2),
          probe_sample(s2),
          probe_hit(s2),
          view_hull_of(s2),
          sun_hull_of(s2) {}
    std::vector<float> times;
    std::vector<float> chosen;
    std::vector<RTCRayHit> hits;
    std::vector<char> shadowed;
    std::vector<Eigen::Vector3f> colours;
    // Per pixel: the samples' hull probes (view and sun) and their answers.
    std::vector<SampleRay> probe_rays, sun_ray_of;
    std::vector<float> probe_far;
    std::vector<int> probe_sample;
    std::vector<char> probe_hit, view_hull_of, sun_hull_of;
    int64_t hull_samples = 0;
  };

  // The frame's starting image: with `warp` the background warped through
  // the jittered rows (linear; `cast_exactly` flags what the cache does not
  // reach), with a sensor model the background's linear values, else its
  // bytes in `out`.
  void StartImage(const Camera& camera, const FrameJitter& jitter, bool warp,
                  const SensorOptions* sensor, Background& bg, BackgroundWarp* background_warp,
                  cv::Mat* out, cv::Mat* linear, cv::Mat* cast_exactly);
  // The movers' pixel region: their primitives' boxes (padded by the
  // jitter's bound), the union of the boxes, the spans; counts the region's
  // pixels in stage_stats.
  Region MoverRegion(const Camera& camera, const FrameMotion& motion, const FrameJitter& jitter,
                     std::vector<PrimitiveBox>* primitive_boxes, cv::Rect* area);
  // With the warp: casts the background samples and rays of the region's
  // pixels (and those already flagged) exactly into bg and linear.
  void CastMoverBackground(const Camera& camera, const FrameJitter& jitter, const Region& region,
                           const BackgroundWarp& background_warp, cv::Mat* cast_exactly,
                           Background* bg, cv::Mat* linear);
  // The movers' static hull scenes for this camera (committed).
  void BuildMoverHulls(const Camera& camera, const FrameMotion& motion, MoverHulls* hulls) const;
  // Shades every region pixel into `linear` (sensor model) or `out`, rows in
  // parallel; returns how many samples met a hull.
  int64_t ShadeRegion(const PixelJob& job, const Region& region, const SensorOptions* sensor,
                      cv::Mat* out, cv::Mat* linear) const;
  // The background hit of sample s of the pixel whose samples start at
  // `first`, as the reference path sees it.
  static RTCRayHit FieldHit(const Background& bg, size_t first, int s);
  // The hull probes of the pixel whose samples start at `first`: which
  // samples' view rays meet the view hull before the background (all without
  // it) and which ground points' sun rays (sc->sun_ray_of) meet the sun hull.
  void ProbeHulls(const PixelJob& job, size_t first, RTCIntersectContext* ctx,
                  PixelScratch* sc) const;
  // Pixel (x, y)'s sample colours into sc->colours: the background where
  // neither hull is met, else SampleColour over the pixel's nt time strata
  // (of t_count, from the time-sample map, evenly spread and centred).
  void ShadePixel(const PixelJob& job, int x, int y, RTCIntersectContext* ctx,
                  PixelScratch* sc) const;
  // Sample s's colour (a hull met): per chosen time the mover its ray hits,
  // else the background in a mover's shadow (one shadow ray, at the middle
  // time stratum of all, as the reference), else the background; resolved
  // by SampleSum. Fills sc->times on the pixel's first such sample.
  Eigen::Vector3f SampleColour(const PixelJob& job, int x, int y, size_t first, int s, int nt,
                               bool* times_ready, RTCIntersectContext* ctx, PixelScratch* sc) const;
};

// Grows every box by pad pixels (clipped to the image).
// `box` grown by pad_px (rounded up, at most 4 image perimeters) on every
// side, clipped to the image: a mover box under the jitter's displacement.
static cv::Rect PadBox(const Camera& camera, const cv::Rect& box, double pad_px) {
  const int p = static_cast<int>(std::ceil(std::min(pad_px, 4.0 * (camera.width + camera.height))));
  return cv::Rect(box.x - p, box.y - p, box.width + 2 * p, box.height + 2 * p) &
         cv::Rect(0, 0, camera.width, camera.height);
}

static std::vector<cv::Rect> PadBoxes(const Camera& camera, std::vector<cv::Rect> boxes,
                                      double pad_px) {
  for (cv::Rect& b : boxes) b = PadBox(camera, b, pad_px);
  return boxes;
}

StadiumRenderer::StadiumRenderer(const StadiumOptions& stadium, const RenderOptions& render,
                                 uint64_t seed)
    : impl_(std::make_unique<Impl>(stadium, render, seed)) {}
StadiumRenderer::~StadiumRenderer() = default;
StadiumRenderer::StadiumRenderer(StadiumRenderer&&) noexcept = default;
StadiumRenderer& StadiumRenderer::operator=(StadiumRenderer&&) noexcept = default;

const StadiumMesh& StadiumRenderer::mesh() const { return impl_->mesh; }
const RenderStageStats& StadiumRenderer::stage_stats() const { return impl_->stage_stats; }
void StadiumRenderer::ResetStageStats() { impl_->stage_stats = RenderStageStats(); }
const StadiumOptions& StadiumRenderer::stadium_options() const { return impl_->stadium; }
const RenderOptions& StadiumRenderer::render_options() const { return impl_->render; }

std::pair<double, double> StadiumRenderer::FrameExposureUnion(const Camera& camera, int frame) {
  const double open = camera.FrameOpenTime(frame);
  const double last_row =
      camera.height > 0 ? camera.rolling_shutter_s * (camera.height - 1) / camera.height : 0.0;
  return {open + std::min(0.0, last_row), open + std::max(0.0, last_row) + camera.shutter_s};
}

std::vector<cv::Rect> StadiumRenderer::MoverBoxes(const Camera& camera, int frame,
                                                  const std::vector<MovingSphere>& spheres,
                                                  const std::vector<MovingBody>& bodies) const {
  ValidateCamera(camera);
  return ComputeBoxes(camera, SampleMotion(camera, frame, spheres, bodies), impl_->ShadowSun(),
                      impl_->Runner());
}

cv::Rect StadiumRenderer::MoverBox(const Camera& camera, int frame,
                                   const std::vector<MovingSphere>& spheres,
                                   const std::vector<MovingBody>& bodies) const {
  cv::Rect box;
  for (const cv::Rect& r : MoverBoxes(camera, frame, spheres, bodies))
    box = box.empty() ? r : box | r;
  return box;
}

void StadiumRenderer::SetCameraEffects(const std::string& camera_name,
                                       const CameraEffects& effects) {
  effects.Check();
  Impl& im = *impl_;
  if (!effects.Any()) {
    im.effects.erase(camera_name);
    return;
  }
  Impl::EffectsState state;
  state.effects = effects;
  if (effects.jitter) {
    state.jitter = std::make_shared<const CameraJitter>(
        *effects.jitter, SplitMix64(im.seed ^ Fnv1a64("jitter/" + camera_name)));
  }
  im.effects[camera_name] = std::move(state);
}

const CameraEffects& StadiumRenderer::camera_effects(const std::string& camera_name) const {
  static const CameraEffects kNone;
  const auto it = impl_->effects.find(camera_name);
  return it == impl_->effects.end() ? kNone : it->second.effects;
}

Camera StadiumRenderer::JitteredRowCamera(const Camera& camera, int frame, int row) const {
  const Impl::FrameJitter jitter = impl_->JitterOf(camera, frame);
  if (!jitter.get() || row < 0 || row >= camera.height) return camera;
  return jitter.rows[row];
}

std::vector<Camera> StadiumRenderer::JitteredRowCameras(const Camera& camera, int frame) const {
  return impl_->JitterOf(camera, frame).rows;
}

AuxFrame StadiumRenderer::RenderAux(const Camera& camera, int frame,
                                    const std::vector<MovingSphere>& spheres,
                                    const std::vector<MovingBody>& bodies,
                                    int coverage_instance_id) {
  ValidateCamera(camera);
  Impl& im = *impl_;
  const FrameMotion motion = SampleMotion(camera, frame, spheres, bodies);
  const Impl::FrameJitter jitter = im.JitterOf(camera, frame);
  AuxFrame aux;
  aux.depth_m.create(camera.height, camera.width, CV_32FC1);
  aux.instance_id = cv::Mat(camera.height, camera.width, CV_32SC1, cv::Scalar(-1));
  aux.coverage = cv::Mat::zeros(camera.height, camera.width, CV_32FC1);
  std::vector<cv::Rect> boxes = ComputeBoxes(camera, motion, nullptr, im.Runner());
  if (jitter.get()) boxes = PadBoxes(camera, std::move(boxes), jitter.pad_px);
  const Region region = MakeRegion(boxes);
  const std::unique_ptr<FrameScene> fs = im.BuildScene(motion, /*with_field=*/false);
  const uint64_t frame_key = im.FrameKey(camera, frame);
  const int s2 = im.s2, tn = im.t_count;
  const float inv_n = 1.0f / static_cast<float>(s2 * tn);
  im.ForRows(0, camera.height, [&](int y0, int y1) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    std::vector<float> times(static_cast<size_t>(s2) * tn);
    std::vector<RTCRayHit> hits(tn);
    for (int y = y0; y < y1; ++y) {
      const Camera& rc = jitter.get() ? jitter.rows[y] : camera;
      const double mid = camera.FrameOpenTime(frame) +
                         camera.rolling_shutter_s * y / camera.height + 0.5 * camera.shutter_s;
      const float time =
          motion.span > 0
              ? static_cast<float>(std::clamp((mid - motion.t0) / motion.span, 0.0, 1.0))
              : 0.0f;
      float* depth = aux.depth_m.ptr<float>(y);
      int* ids = aux.instance_id.ptr<int>(y);
      float* cov = aux.coverage.ptr<float>(y);
      for (int x = 0; x < camera.width; ++x) {
        const SampleRay ray = Impl::ToSampleRay(rc.RayThroughPixel(Eigen::Vector2d(x, y)));
        RTCRayHit field = MakeRayHit(ray, kInf, time);
        rtcIntersect1(im.static_scene.get(), &ctx, &field);
        depth[x] = field.hit.geomID != RTC_INVALID_GEOMETRY_ID ? field.ray.tfar : kInf;
      }
      if (y < region.y0 || y >= region.y1) continue;
      for (const auto& [xa, xb] : region.spans[y - region.y0]) {
        for (int x = xa; x < xb; ++x) {
          const SampleRay ray = Impl::ToSampleRay(rc.RayThroughPixel(Eigen::Vector2d(x, y)));
          RTCRayHit rh = MakeRayHit(ray, depth[x], time);
          rtcIntersect1(fs->scene.get(), &ctx, &rh);
          if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
            ids[x] = Impl::InstanceId(fs->info[rh.hit.geomID], spheres, bodies);
            depth[x] = rh.ray.tfar;
          }
          im.PixelTimes(camera, frame, frame_key, x, y, motion.t0, motion.span, times.data());
          int count = 0;
          for (int s = 0; s < s2; ++s) {
            const SampleRay sray = im.RayAt(rc, x, y, s);
            RTCRayHit f = MakeRayHit(sray, kInf, 0.0f);
            rtcIntersect1(im.static_scene.get(), &ctx, &f);
            IntersectTimes(fs->scene.get(), &ctx, sray, f.ray.tfar, &times[s * tn], tn,
                           hits.data());
            for (int t = 0; t < tn; ++t) {
              const RTCRayHit& h = hits[t];
              if (h.hit.geomID != RTC_INVALID_GEOMETRY_ID &&
                  Impl::InstanceId(fs->info[h.hit.geomID], spheres, bodies) ==
                      coverage_instance_id) {
                ++count;
              }
            }
          }
          cov[x] = static_cast<float>(count) * inv_n;
        }
      }
    }
  });
  im.device.ThrowIfError("RenderAux");
  return aux;
}

cv::Mat StadiumRenderer::RenderBackground(const Camera& camera) {
  ValidateCamera(camera);
  return impl_->GetBackground(camera).image.clone();
}

cv::Mat StadiumRenderer::RenderFrame(const Camera& camera, int frame,
                                     const std::vector<MovingSphere>& spheres) {
  return RenderFrame(camera, frame, spheres, {});
}

void StadiumRenderer::Impl::StartImage(const Camera& camera, const FrameJitter& jitter, bool warp,
                                       const SensorOptions* sensor, Background& bg,
                                       BackgroundWarp* background_warp, cv::Mat* out,
                                       cv::Mat* linear, cv::Mat* cast_exactly) {
  if (warp) {
    *background_warp = MakeBackgroundWarp(camera, jitter.rows);
    *linear = WarpBackground(*background_warp, camera, cast_exactly);
  } else if (sensor) {
    *linear = BackgroundLinear(bg, camera).clone();
  } else {
    *out = bg.image.clone();
  }
}

Region StadiumRenderer::Impl::MoverRegion(const Camera& camera, const FrameMotion& motion,
                                          const FrameJitter& jitter,
                                          std::vector<PrimitiveBox>* primitive_boxes,
                                          cv::Rect* area) {
  *primitive_boxes = ComputePrimitiveBoxes(camera, motion, ShadowSun(), Runner());
  if (jitter.get()) {
    for (PrimitiveBox& b : *primitive_boxes) b.box = PadBox(camera, b.box, jitter.pad_px);
  }
  std::vector<cv::Rect> boxes;
  for (const PrimitiveBox& b : *primitive_boxes) {
    boxes.push_back(b.box);
    *area = area->empty() ? b.box : (*area | b.box);
  }
  Region region = MakeRegion(boxes);
  for (const auto& row : region.spans) {
    for (const auto& [xa, xb] : row) stage_stats.region_pixels += xb - xa;
  }
  return region;
}

void StadiumRenderer::Impl::CastMoverBackground(const Camera& camera, const FrameJitter& jitter,
                                                const Region& region,
                                                const BackgroundWarp& background_warp,
                                                cv::Mat* cast_exactly, Background* bg,
                                                cv::Mat* linear) {
  // The mover pixels need their background samples and rays exactly.
  for (int y = region.y0; y < region.y1; ++y) {
    uint8_t* flag = cast_exactly->ptr<uint8_t>(y);
    for (const auto& [xa, xb] : region.spans[y - region.y0]) {
      for (int x = xa; x < xb; ++x) flag[x] = flag[x] == 1 ? 1 : 2;
    }
  }
  CastBackgroundPixels(background_warp, camera, jitter.rows, *cast_exactly, bg, linear);
}

void StadiumRenderer::Impl::BuildMoverHulls(const Camera& camera, const FrameMotion& motion,
                                            MoverHulls* hulls) const {
  const std::vector<Eigen::Vector4d> hull_balls = HullBalls(motion);
  const Eigen::Vector3d eye = camera.CenterInWorld();
  bool use_hull = true;
  for (const Eigen::Vector4d& b : hull_balls) {
    use_hull = use_hull && (b.head<3>() - eye).norm() > b.w() + 1e-2;
  }
  hulls->use_view = use_hull;
  if (use_hull || mover_shadows) {
    const EmbreeGeometry balls = MakeSpheres(
        static_cast<int>(hull_balls.size()), [&](int i, int) { return hull_balls[i]; }, 1);
    if (use_hull) hulls->view.Attach(balls);
    // Shadow rays start on the ground, outside every mover: the hull serves
    // them whatever the camera's position.
    if (mover_shadows) hulls->sun.Attach(balls);
  }
  hulls->view.Commit();
  hulls->sun.Commit();
}

int64_t StadiumRenderer::Impl::ShadeRegion(const PixelJob& job, const Region& region,
                                           const SensorOptions* sensor, cv::Mat* out,
                                           cv::Mat* linear) const {
  std::atomic<int64_t> hull_samples{0};
  ForRows(region.y0, region.y1, [&](int y0, int y1) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    PixelScratch scratch(s2, t_count);
    for (int y = y0; y < y1; ++y) {
      uint8_t* row = sensor ? nullptr : out->ptr<uint8_t>(y);
      cv::Vec3f* lin_row = sensor ? linear->ptr<cv::Vec3f>(y) : nullptr;
      for (const auto& [xa, xb] : region.spans[y - region.y0]) {
        for (int x = xa; x < xb; ++x) {
          ShadePixel(job, x, y, &ctx, &scratch);
          if (sensor) {
            const Eigen::Vector3f m = MeanColour(scratch.colours.data(), s2);
            lin_row[x] = cv::Vec3f(m.x(), m.y(), m.z());
          } else {
            EncodePixel(scratch.colours.data(), s2, row + 3 * x);
          }
        }
      }
    }
    hull_samples += scratch.hull_samples;
  });
  return hull_samples;
}

RTCRayHit StadiumRenderer::Impl::FieldHit(const Background& bg, size_t first, int s) {
  const BgSample* bgs = &bg.samples[first];
  RTCRayHit field = MakeRayHit(bg.rays[first + s], bgs[s].depth, 0.0f);
  field.hit.geomID = bgs[s].prim == RTC_INVALID_GEOMETRY_ID ? RTC_INVALID_GEOMETRY_ID : 0;
  field.hit.primID = bgs[s].prim;
  return field;
}

void StadiumRenderer::Impl::ProbeHulls(const PixelJob& job, size_t first, RTCIntersectContext* ctx,
                                       PixelScratch* sc) const {
  const BgSample* bgs = &job.bg.samples[first];
  if (job.hulls.use_view) {
    for (int s = 0; s < s2; ++s) sc->probe_far[s] = bgs[s].depth;
    OccludedPackets(job.hulls.view.get(), ctx, &job.bg.rays[first], sc->probe_far.data(), s2,
                    sc->view_hull_of.data());
  } else {
    std::fill(sc->view_hull_of.begin(), sc->view_hull_of.end(), 1);
  }
  int sun_probes = 0;
  for (int s = 0; s < s2; ++s) {
    sc->sun_hull_of[s] = 0;
    if (!bgs[s].can_shadow) continue;
    sc->sun_ray_of[s] = SunRay(FieldHit(job.bg, first, s));
    sc->probe_rays[sun_probes] = sc->sun_ray_of[s];
    sc->probe_far[sun_probes] = kInf;
    sc->probe_sample[sun_probes++] = s;
  }
  OccludedPackets(job.hulls.sun.get(), ctx, sc->probe_rays.data(), sc->probe_far.data(), sun_probes,
                  sc->probe_hit.data());
  for (int i = 0; i < sun_probes; ++i) sc->sun_hull_of[sc->probe_sample[i]] = sc->probe_hit[i];
}

void StadiumRenderer::Impl::ShadePixel(const PixelJob& job, int x, int y, RTCIntersectContext* ctx,
                                       PixelScratch* sc) const {
  const size_t first = (static_cast<size_t>(y) * job.camera.width + x) * s2;
  const BgSample* bgs = &job.bg.samples[first];
  // nt of the tn time strata, evenly spread and centred: strata
  // j·(tn/nt) + (tn/nt)/2.
  const int nt = job.adaptive ? job.time_map.At(x, y) : t_count;
  bool times_ready = false;
  // Which samples' rays meet the hull of the movers, and which ground
  // points' sun rays do.
  ProbeHulls(job, first, ctx, sc);
  for (int s = 0; s < s2; ++s) {
    if (!sc->view_hull_of[s] && !sc->sun_hull_of[s]) {  // no mover, nor its shadow, at any time
      sc->colours[s] = Eigen::Vector3f(bgs[s].r, bgs[s].g, bgs[s].b);
      continue;
    }
    ++sc->hull_samples;
    sc->colours[s] = SampleColour(job, x, y, first, s, nt, &times_ready, ctx, sc);
  }
}

Eigen::Vector3f StadiumRenderer::Impl::SampleColour(const PixelJob& job, int x, int y, size_t first,
                                                    int s, int nt, bool* times_ready,
                                                    RTCIntersectContext* ctx,
                                                    PixelScratch* sc) const {
  const int tn = t_count;
  const float inv_t = 1.0f / static_cast<float>(tn);
  const int stride = tn / nt;
  const float inv_nt = 1.0f / static_cast<float>(nt);
  const BgSample* bgs = &job.bg.samples[first];
  const SampleRay& ray = job.bg.rays[first + s];
  const Eigen::Vector3f bgc(bgs[s].r, bgs[s].g, bgs[s].b);
  const RTCRayHit field = FieldHit(job.bg, first, s);
  const bool view_hull = sc->view_hull_of[s], sun_hull = sc->sun_hull_of[s];
  if (!*times_ready) {
    PixelTimes(job.camera, job.frame, job.frame_key, x, y, job.motion.t0, job.motion.span,
               sc->times.data());
    *times_ready = true;
  }
  const float* sample_times = &sc->times[s * tn];
  if (nt < tn) {
    for (int j = 0; j < nt; ++j) sc->chosen[j] = sample_times[j * stride + stride / 2];
    sample_times = sc->chosen.data();
  }
  SampleSum acc;
  if (view_hull) {
    IntersectTimes(job.fs.scene.get(), ctx, ray, bgs[s].depth, sample_times, nt, sc->hits.data());
  } else {
    for (int t = 0; t < nt; ++t) sc->hits[t].hit.geomID = RTC_INVALID_GEOMETRY_ID;
  }
  // One shadow ray, at the middle time stratum of all (as the reference).
  if (sun_hull) {
    OccludedTimes(job.fs.scene.get(), ctx, sc->sun_ray_of[s], &sc->times[s * tn + tn / 2], 1,
                  sc->shadowed.data());
  }
  Eigen::Vector3f dark;  // the background sample in a mover's shadow
  bool dark_ready = false;
  double mover_sun = -1;
  for (int t = 0; t < nt; ++t) {
    const RTCRayHit& rh = sc->hits[t];
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
      acc.Add(MoverRadiance(job.fs.info[rh.hit.geomID], rh, job.spheres, job.bodies, &mover_sun),
              true);
    } else if (sun_hull && sc->shadowed[0]) {
      if (!dark_ready) {
        dark = ShadowedRadiance(field);
        dark_ready = true;
      }
      acc.Add(dark, true);
    } else {
      acc.Add(bgc, false);
    }
  }
  return acc.Resolve(bgc, nt == tn ? inv_t : inv_nt);
}

cv::Mat StadiumRenderer::RenderFrame(const Camera& camera, int frame,
                                     const std::vector<MovingSphere>& spheres,
                                     const std::vector<MovingBody>& bodies) {
  ValidateCamera(camera);
  Impl& im = *impl_;
  StageClock clock(&im.stage_stats);
  const FrameMotion motion = SampleMotion(camera, frame, spheres, bodies);
  clock.Lap(&RenderStageStats::motion);
  // Effects: with jitter the background of this frame is the cached one
  // warped through the jittered rows (cast exactly near movers and where the
  // cache does not reach), or, with exact_jitter_background, cast whole
  // through the rows; with a sensor model the pixels are assembled as linear
  // values and encoded by ApplySensor at the end.
  const Impl::FrameJitter jitter = im.JitterOf(camera, frame);
  const bool warp = jitter.get() && !im.render.exact_jitter_background;
  const SensorOptions* sensor = im.SensorOf(camera);
  Background jittered_bg{CameraKey(camera), {}, {}, {}, {}, {}};
  if (jitter.get() && !warp) jittered_bg = im.CastBackground(camera, jitter.get());
  Background& bg = !jitter.get() ? im.GetBackground(camera)
                   : warp        ? im.JitterScratch(camera)
                                 : jittered_bg;
  cv::Mat out, linear, cast_exactly;
  Impl::BackgroundWarp background_warp;
  im.StartImage(camera, jitter, warp, sensor, bg, &background_warp, &out, &linear, &cast_exactly);
  clock.Lap(&RenderStageStats::background);
  std::vector<PrimitiveBox> primitive_boxes;
  cv::Rect area;
  const Region region = im.MoverRegion(camera, motion, jitter, &primitive_boxes, &area);
  clock.Lap(&RenderStageStats::boxes);
  if (warp) {
    im.CastMoverBackground(camera, jitter, region, background_warp, &cast_exactly, &bg, &linear);
    clock.Lap(&RenderStageStats::background);
    if (!sensor) {
      out.create(camera.height, camera.width, CV_8UC3);
      im.ForRows(0, camera.height, [&](int y0, int y1) { EncodeLinearRows(linear, y0, y1, &out); });
      clock.Lap(&RenderStageStats::sensor);
    }
  }
  // The sensor model (and its encoding) of the assembled linear image.
  auto finish = [&]() -> cv::Mat {
    if (!sensor) return out;
    cv::Mat encoded = im.ApplySensorOnRunner(*sensor, linear, camera, frame);
    clock.Lap(&RenderStageStats::sensor);
    return encoded;
  };
  if (region.spans.empty()) {
    ++im.stage_stats.frames;
    return finish();
  }
  // Fewer time rays where the movers hardly move on screen during the
  // exposure.
  const bool adaptive = im.render.motion_px_per_time_sample > 0;
  const TimeSampleMap time_map =
      adaptive ? MakeTimeSampleMap(camera, motion, primitive_boxes, area, im.t_count,
                                   im.render.motion_px_per_time_sample)
               : TimeSampleMap{};

  const std::unique_ptr<FrameScene> fs = im.BuildScene(motion, /*with_field=*/false);
  Impl::MoverHulls hulls(im.device);
  im.BuildMoverHulls(camera, motion, &hulls);
  clock.Lap(&RenderStageStats::scene);
  const Impl::PixelJob job{
      camera,  frame, im.FrameKey(camera, frame), motion, bg, *fs, hulls, adaptive, time_map,
      spheres, bodies};
  const int64_t hull_samples = im.ShadeRegion(job, region, sensor, &out, &linear);
  im.stage_stats.hull_samples += static_cast<double>(hull_samples);
  im.device.ThrowIfError("RenderFrame");
  clock.Lap(&RenderStageStats::rays);
  ++im.stage_stats.frames;
  return finish();
}

cv::Mat StadiumRenderer::RenderFrameReference(const Camera& camera, int frame,
                                              const std::vector<MovingSphere>& spheres) {
  return RenderFrameReference(camera, frame, spheres, {});
}

cv::Mat StadiumRenderer::RenderFrameReference(const Camera& camera, int frame,
                                              const std::vector<MovingSphere>& spheres,
                                              const std::vector<MovingBody>& bodies) {
  ValidateCamera(camera);
  Impl& im = *impl_;
  const FrameMotion motion = SampleMotion(camera, frame, spheres, bodies);
  const std::unique_ptr<FrameScene> fs = im.BuildScene(motion, /*with_field=*/true);
  // Movers alone, for the shadow rays (the field's shadow is in StaticRadiance).
  const std::unique_ptr<FrameScene> movers = im.BuildScene(motion, /*with_field=*/false);
  const Impl::FrameJitter jitter = im.JitterOf(camera, frame);
  const SensorOptions* sensor = im.SensorOf(camera);
  cv::Mat out(camera.height, camera.width, sensor ? CV_32FC3 : CV_8UC3);
  const uint64_t frame_key = im.FrameKey(camera, frame);
  const int s2 = im.s2, tn = im.t_count;
  const float inv_t = 1.0f / static_cast<float>(tn);
  im.ForRows(0, camera.height, [&](int y0, int y1) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    std::vector<float> times(static_cast<size_t>(s2) * tn);
    std::vector<RTCRayHit> hits(tn);
    std::vector<char> shadowed(tn);
    std::vector<Eigen::Vector3f> colours(s2);
    for (int y = y0; y < y1; ++y) {
      const Camera& rc = jitter.get() ? jitter.rows[y] : camera;
      for (int x = 0; x < camera.width; ++x) {
        im.PixelTimes(camera, frame, frame_key, x, y, motion.t0, motion.span, times.data());
        for (int s = 0; s < s2; ++s) {
          const SampleRay ray = im.RayAt(rc, x, y, s);
          SampleSum acc;
          // Field or sky: the same at every time, so shaded once.
          Eigen::Vector3f still = Eigen::Vector3f::Zero();
          bool still_ready = false;
          bool can_shadow = false;
          Eigen::Vector3f dark;  // the field in a mover's shadow, shaded once too
          bool dark_ready = false;
          double mover_sun = -1;
          IntersectTimes(fs->scene.get(), &ctx, ray, kInf, &times[s * tn], tn, hits.data());
          for (int t = 0; t < tn; ++t) {
            const RTCRayHit& rh = hits[t];
            const bool mover = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID &&
                               fs->info[rh.hit.geomID].kind != GeomKind::kField;
            if (mover) {
              acc.Add(im.MoverRadiance(fs->info[rh.hit.geomID], rh, spheres, bodies, &mover_sun),
                      true);
              continue;
            }
            if (!still_ready) {
              still = im.StaticRadiance(rh, &can_shadow);
              still_ready = true;
              if (can_shadow) {
                OccludedTimes(movers->scene.get(), &ctx, im.SunRay(rh), &times[s * tn + tn / 2], 1,
                              shadowed.data());
              }
            }
            if (can_shadow && shadowed[0]) {
              if (!dark_ready) {
                dark = im.ShadowedRadiance(rh);
                dark_ready = true;
              }
              acc.Add(dark, true);
            } else {
              acc.Add(still, false);
            }
          }
          colours[s] = acc.Resolve(still, inv_t);
        }
        if (sensor) {
          const Eigen::Vector3f m = MeanColour(colours.data(), s2);
          out.at<cv::Vec3f>(y, x) = cv::Vec3f(m.x(), m.y(), m.z());
        } else {
          EncodePixel(colours.data(), s2, out.ptr<uint8_t>(y) + 3 * x);
        }
      }
    }
  });
  im.device.ThrowIfError("RenderFrameReference");
  return sensor ? im.ApplySensorOnRunner(*sensor, out, camera, frame) : out;
}

cv::Mat StadiumRenderer::RenderInstanceIds(const Camera& camera, int frame,
                                           const std::vector<MovingSphere>& spheres,
                                           const std::vector<MovingBody>& bodies) const {
  ValidateCamera(camera);
  const Impl& im = *impl_;
  const FrameMotion motion = SampleMotion(camera, frame, spheres, bodies);
  cv::Mat ids(camera.height, camera.width, CV_32SC1, cv::Scalar(-1));
  const Impl::FrameJitter jitter = im.JitterOf(camera, frame);
  std::vector<cv::Rect> boxes = ComputeBoxes(camera, motion, nullptr, im.Runner());
  if (jitter.get()) boxes = PadBoxes(camera, std::move(boxes), jitter.pad_px);
  const Region region = MakeRegion(boxes);
  if (region.spans.empty()) return ids;
  const std::unique_ptr<FrameScene> fs = im.BuildScene(motion, /*with_field=*/false);
  // Serial: cheap (one ray pair per pixel) and keeps this method const.
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  for (int y = region.y0; y < region.y1; ++y) {
    const double mid = camera.FrameOpenTime(frame) + camera.rolling_shutter_s * y / camera.height +
                       0.5 * camera.shutter_s;
    const float time =
        motion.span > 0 ? static_cast<float>(std::clamp((mid - motion.t0) / motion.span, 0.0, 1.0))
                        : 0.0f;
    int* row = ids.ptr<int>(y);
    for (const auto& [xa, xb] : region.spans[y - region.y0]) {
      for (int x = xa; x < xb; ++x) {
        const Camera& rc = jitter.get() ? jitter.rows[y] : camera;
        const SampleRay ray = Impl::ToSampleRay(rc.RayThroughPixel(Eigen::Vector2d(x, y)));
        RTCRayHit field = MakeRayHit(ray, kInf, time);
        rtcIntersect1(im.static_scene.get(), &ctx, &field);
        RTCRayHit rh = MakeRayHit(ray, field.ray.tfar, time);
        rtcIntersect1(fs->scene.get(), &ctx, &rh);
        if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
          row[x] = Impl::InstanceId(fs->info[rh.hit.geomID], spheres, bodies);
        }
      }
    }
  }
  im.device.ThrowIfError("RenderInstanceIds");
  return ids;
}

double StadiumRenderer::SurfaceHeightAt(double x_m, double y_m) const {
  if (!std::isfinite(x_m) || !std::isfinite(y_m)) {
    throw InputError("SurfaceHeightAt", "expected a finite x and y");
  }
  // Straight down from above everything the stadium builds (stands <= 100 m,
  // their back wall 2.5 m more); seated spectators are passed through: the
  // surface is what they sit on.
  constexpr double kTopM = 110;
  const Impl& im = *impl_;
  double top = kTopM;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  for (int pass = 0; pass < 64; ++pass) {
    SampleRay ray;
    ray.org[0] = static_cast<float>(x_m);
    ray.org[1] = static_cast<float>(y_m);
    ray.org[2] = static_cast<float>(top);
    ray.dir[0] = 0;
    ray.dir[1] = 0;
    ray.dir[2] = -1;
    RTCRayHit hit = MakeRayHit(ray, std::numeric_limits<float>::infinity(), 0.0f);
    rtcIntersect1(im.static_scene.get(), &ctx, &hit);
    im.device.ThrowIfError("SurfaceHeightAt");
    if (hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return 0.0;
    const double z = top - hit.ray.tfar;
    if (im.mesh.kind[hit.hit.primID] != SurfaceKind::kSpectator) return z;
    top = z - 1e-3;
  }
  return 0.0;
}

std::vector<PointVisibility> StadiumRenderer::PointsVisible(
    const Camera& camera, int frame, double t_s, const std::vector<Eigen::Vector3d>& points,
    const std::vector<double>& self_radius_m, const std::vector<MovingSphere>& spheres,
    const std::vector<MovingBody>& bodies) const {
  return PointsVisibleFromCameras({camera}, frame, t_s, points, self_radius_m, spheres, bodies)[0];
}

std::vector<std::vector<PointVisibility>> StadiumRenderer::PointsVisibleFromCameras(
    const std::vector<Camera>& cameras, int frame, double t_s,
    const std::vector<Eigen::Vector3d>& points, const std::vector<double>& self_radius_m,
    const std::vector<MovingSphere>& spheres, const std::vector<MovingBody>& bodies) const {
  if (cameras.empty()) throw InputError("PointsVisibleFromCameras.cameras", "must not be empty");
  for (const Camera& camera : cameras) ValidateCamera(camera);
  if (self_radius_m.size() != points.size()) {
    throw InputError("PointsVisible.self_radius_m",
                     fmt::format("must have one entry per point ({}), got {}", points.size(),
                                 self_radius_m.size()));
  }
  const auto exposure = FrameExposureUnion(cameras[0], frame);
  for (size_t c = 1; c < cameras.size(); ++c) {
    const auto other = FrameExposureUnion(cameras[c], frame);
    if (std::abs(other.first - exposure.first) > 1e-12 ||
        std::abs(other.second - exposure.second) > 1e-12) {
      throw InputError(
          Indexed("PointsVisibleFromCameras.cameras", c),
          fmt::format("must expose frame {} over the same interval as cameras[0] "
                      "([{:f}, {:f}] s), got [{:f}, {:f}] s",
                      frame, exposure.first, exposure.second, other.first, other.second));
    }
  }
  const Impl& im = *impl_;
  const FrameMotion motion = SampleMotion(cameras[0], frame, spheres, bodies);
  const double eps = 1e-9 * (1.0 + std::abs(t_s));
  if (!(t_s >= motion.t0 - eps && t_s <= motion.t0 + motion.span + eps)) {
    throw InputError("PointsVisible.t_s",
                     fmt::format("must lie in frame {}'s exposure [{:f}, {:f}] s, got {:f}", frame,
                                 motion.t0, motion.t0 + motion.span, t_s));
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (!Finite(points[i])) throw InputError(Indexed("PointsVisible.points", i), "must be finite");
    if (!(std::isfinite(self_radius_m[i]) && self_radius_m[i] >= 0)) {
      throw InputError(Indexed("PointsVisible.self_radius_m", i), "must be >= 0 and finite");
    }
  }
  const float time = motion.span > 0
                         ? static_cast<float>(std::clamp((t_s - motion.t0) / motion.span, 0.0, 1.0))
                         : 0.0f;
  // The movers' scene is built once for all cameras: it depends only on the
  // exposure interval they share.
  const std::unique_ptr<FrameScene> fs = im.BuildScene(motion, /*with_field=*/false);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  std::vector<std::vector<PointVisibility>> all(cameras.size());
  for (size_t c = 0; c < cameras.size(); ++c) {
    const Camera& camera = cameras[c];
    const Eigen::Vector3d centre = camera.CenterInWorld();
    std::vector<PointVisibility>& out = all[c];
    out.resize(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d& p = points[i];
      const double self_r = self_radius_m[i];
      PointVisibility& v = out[i];
      const auto px = camera.ProjectToPixel(p);
      v.in_view = px.has_value() && camera.InImage(*px);
      const Eigen::Vector3d to_p = p - centre;
      v.distance_m = to_p.norm();
      v.hit_distance_m = kDInf;
      if (!(v.distance_m > 0)) continue;
      SampleRay ray;
      for (int k = 0; k < 3; ++k) {
        ray.org[k] = static_cast<float>(centre[k]);
        ray.dir[k] = static_cast<float>(to_p[k] / v.distance_m);
      }
      RTCRayHit field = MakeRayHit(ray, static_cast<float>(v.distance_m), time);
      rtcIntersect1(im.static_scene.get(), &ctx, &field);
      RTCRayHit mover = MakeRayHit(ray, field.ray.tfar, time);
      rtcIntersect1(fs->scene.get(), &ctx, &mover);
      if (mover.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
        const GeomInfo& gi = fs->info[mover.hit.geomID];
        v.hit_distance_m = mover.ray.tfar;
        v.occluder = gi.kind == GeomKind::kSphere ? Occluder::kSphere : Occluder::kBody;
        v.occluder_index = gi.mover;
        v.occluder_instance_id = Impl::InstanceId(gi, spheres, bodies);
      } else if (field.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
        v.hit_distance_m = field.ray.tfar;
        v.occluder = Occluder::kField;
      }
      v.occluded = v.hit_distance_m < v.distance_m - self_r - kVisibilitySlackM;
      if (!v.occluded) {
        v.occluder = Occluder::kNone;
        v.occluder_index = -1;
        v.occluder_instance_id = -1;
      }
    }
  }
  im.device.ThrowIfError("PointsVisible");
  return all;
}

}  // namespace lego
