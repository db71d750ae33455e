#include "sim/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <list>
#include <pcg_random.hpp>
#include <string>
#include <utility>

#include "sim/embree_device.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr size_t kMaxCachedBackgrounds = 4;

// One background sample: linear radiance and the hit distance along the ray
// (infinity for sky).
struct BgSample {
  float r, g, b, depth;
};

uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// FNV-1a: a camera-name hash that is the same on every platform and build.
uint64_t HashName(const std::string& s) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

uint8_t LinearToSrgb8(float v) {
  if (!(v > 0.0f)) return 0;  // also NaN
  if (v >= 1.0f) return 255;
  const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
  return static_cast<uint8_t>(std::min(255.0f, s * 255.0f + 0.5f));
}

// The one place a pixel's samples become bytes: both paths of RenderFrame go
// through it with the same sample order, so equal samples give equal bytes.
void EncodePixel(const Eigen::Vector3f* colours, int n, uint8_t* bgr) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int i = 0; i < n; ++i) sum += colours[i];
  sum *= 1.0f / static_cast<float>(n);
  bgr[0] = LinearToSrgb8(sum.z());
  bgr[1] = LinearToSrgb8(sum.y());
  bgr[2] = LinearToSrgb8(sum.x());
}

void ValidateCamera(const Camera& c) {
  const std::string where = "Camera(" + c.name + ").";
  if (c.width <= 0 || c.height <= 0) {
    throw InputError(where + "width/height", "must be positive, got " + std::to_string(c.width) +
                                                 " x " + std::to_string(c.height));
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
    throw InputError(where + "fps", "must be positive, got " + std::to_string(c.fps));
  }
  if (!(std::isfinite(c.shutter_s) && c.shutter_s >= 0)) {
    throw InputError(where + "shutter_s", "must be >= 0, got " + std::to_string(c.shutter_s));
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
    const double v[16] = {c.fx,          c.fy,          c.cx,          c.cy,
                          c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3],
                          c.distortion[4], q.w(),         q.x(),         q.y(),
                          q.z(),         t.x(),         t.y(),         t.z()};
    std::copy(v, v + 16, values);
  }
  bool operator==(const CameraKey& o) const {
    return name == o.name && width == o.width && height == o.height &&
           std::memcmp(values, o.values, sizeof(values)) == 0;
  }
};

struct Background {
  CameraKey key;
  std::vector<BgSample> samples;  // (y * width + x) * spatial² + s
  cv::Mat image;                  // CV_8UC3 BGR
};

// A ray through one sub-pixel sample, in float for Embree.
struct SampleRay {
  float org[3];
  float dir[3];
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

}  // namespace

void RenderOptions::Check() const {
  if (spatial_samples_per_axis < 1 || spatial_samples_per_axis > 8) {
    throw InputError("RenderOptions.spatial_samples_per_axis",
                     "must be in [1, 8], got " + std::to_string(spatial_samples_per_axis));
  }
  if (time_samples < 1 || time_samples > 64) {
    throw InputError("RenderOptions.time_samples",
                     "must be in [1, 64], got " + std::to_string(time_samples));
  }
  if (num_threads != -1 && num_threads < 1) {
    throw InputError("RenderOptions.num_threads",
                     "must be -1 (all cores) or >= 1, got " + std::to_string(num_threads));
  }
}

struct StadiumRenderer::Impl {
  StadiumOptions stadium;
  RenderOptions render;
  uint64_t seed;
  StadiumMesh mesh;
  // Radiance of each triangle seen from the side its normal faces / the other.
  std::vector<Eigen::Vector3f> radiance_front, radiance_back;
  EmbreeDevice device;
  EmbreeScene static_scene;
  std::unique_ptr<tbb::task_arena> arena;
  std::list<Background> cache;  // most recently used first
  int s_axis, s2, t_count;
  std::vector<double> sub_offsets;  // sub-pixel offsets per axis

  Impl(const StadiumOptions& so, const RenderOptions& ro, uint64_t sd)
      : stadium(so), render(ro), seed(sd), mesh(BuildStadiumMesh(so)), static_scene(device) {
    render.Check();
    s_axis = render.spatial_samples_per_axis;
    s2 = s_axis * s_axis;
    t_count = render.time_samples;
    for (int i = 0; i < s_axis; ++i) sub_offsets.push_back((i + 0.5) / s_axis - 0.5);
    radiance_front.resize(mesh.NumTriangles());
    radiance_back.resize(mesh.NumTriangles());
    for (int i = 0; i < mesh.NumTriangles(); ++i) {
      const Eigen::Vector3d n = mesh.normal[i].cast<double>();
      radiance_front[i] = ShadeLambert(mesh.albedo[i], n, stadium);
      radiance_back[i] = ShadeLambert(mesh.albedo[i], -n, stadium);
    }
    EmbreeGeometry tris = MakeTriangles();
    static_scene.Attach(tris);
    static_scene.Commit();
    arena = std::make_unique<tbb::task_arena>(
        render.num_threads == -1 ? static_cast<int>(tbb::task_arena::automatic) : render.num_threads);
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
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
        mesh.triangles.size()));
    geom.ThrowIfError("rtcSetNewGeometryBuffer(index)");
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) idx[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
    }
    geom.Commit();
    return geom;
  }

  // A motion-blurred sphere with kMotionTimeSteps positions over [t0, t0 + span].
  EmbreeGeometry MakeMover(const MovingSphere& m, double t0, double span) const {
    EmbreeGeometry geom(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    rtcSetGeometryTimeStepCount(geom.get(), kMotionTimeSteps);
    geom.ThrowIfError("rtcSetGeometryTimeStepCount");
    for (int k = 0; k < kMotionTimeSteps; ++k) {
      const Eigen::Vector3d p = m.position_m(t0 + span * k / (kMotionTimeSteps - 1));
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
          geom.get(), RTC_BUFFER_TYPE_VERTEX, k, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
      geom.ThrowIfError("rtcSetNewGeometryBuffer(sphere vertex)");
      v[0] = static_cast<float>(p.x());
      v[1] = static_cast<float>(p.y());
      v[2] = static_cast<float>(p.z());
      v[3] = static_cast<float>(m.radius_m);
    }
    geom.Commit();
    return geom;
  }

  template <typename F>
  void ForRows(int y0, int y1, const F& f) {
    if (y1 <= y0) return;
    arena->execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(y0, y1),
                        [&](const tbb::blocked_range<int>& r) { f(r.begin(), r.end()); });
    });
  }

  SampleRay RayAt(const Camera& camera, int x, int y, int s) const {
    const Eigen::Vector2d sub(x + sub_offsets[s % s_axis], y + sub_offsets[s / s_axis]);
    const Ray3d ray = camera.RayThroughPixel(sub);
    SampleRay r;
    for (int k = 0; k < 3; ++k) {
      r.org[k] = static_cast<float>(ray.origin[k]);
      r.dir[k] = static_cast<float>(ray.direction[k]);
    }
    return r;
  }

  Eigen::Vector3f StaticRadiance(const RTCRayHit& rh) const {
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
      return SkyRadiance(
          Eigen::Vector3d(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z).normalized(), stadium);
    }
    const unsigned prim = rh.hit.primID;
    const Eigen::Vector3f& n = mesh.normal[prim];
    const float facing = n.x() * rh.ray.dir_x + n.y() * rh.ray.dir_y + n.z() * rh.ray.dir_z;
    return facing <= 0 ? radiance_front[prim] : radiance_back[prim];
  }

  Eigen::Vector3f MoverRadiance(const MovingSphere& m, const RTCRayHit& rh) const {
    Eigen::Vector3d n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
    const double len = n.norm();
    if (len > 0) n /= len;
    if (n.dot(Eigen::Vector3d(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z)) > 0) n = -n;
    return ShadeLambert(m.albedo, n, stadium);
  }

  // Key of the random stream family of (camera, frame).
  uint64_t FrameKey(const Camera& camera, int frame) const {
    return SplitMix64(seed ^ SplitMix64(HashName(camera.name) ^
                                        SplitMix64(static_cast<uint64_t>(static_cast<int64_t>(frame)))));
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

  const Background& GetBackground(const Camera& camera) {
    const CameraKey key(camera);
    for (auto it = cache.begin(); it != cache.end(); ++it) {
      if (it->key == key) {
        cache.splice(cache.begin(), cache, it);
        return cache.front();
      }
    }
    Background bg{key, {}, cv::Mat(camera.height, camera.width, CV_8UC3)};
    bg.samples.resize(static_cast<size_t>(camera.width) * camera.height * s2);
    ForRows(0, camera.height, [&](int y0, int y1) {
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      std::vector<Eigen::Vector3f> colours(s2);
      for (int y = y0; y < y1; ++y) {
        uint8_t* row = bg.image.ptr<uint8_t>(y);
        for (int x = 0; x < camera.width; ++x) {
          BgSample* out = &bg.samples[(static_cast<size_t>(y) * camera.width + x) * s2];
          for (int s = 0; s < s2; ++s) {
            RTCRayHit rh = MakeRayHit(RayAt(camera, x, y, s), kInf, 0.0f);
            rtcIntersect1(static_scene.get(), &ctx, &rh);
            const Eigen::Vector3f c = StaticRadiance(rh);
            const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
            out[s] = {c.x(), c.y(), c.z(), hit ? rh.ray.tfar : kInf};
            colours[s] = c;
          }
          EncodePixel(colours.data(), s2, row + 3 * x);
        }
      }
    });
    device.ThrowIfError("background render");
    cache.push_front(std::move(bg));
    if (cache.size() > kMaxCachedBackgrounds) cache.pop_back();
    return cache.front();
  }
};

StadiumRenderer::StadiumRenderer(const StadiumOptions& stadium, const RenderOptions& render,
                                 uint64_t seed)
    : impl_(std::make_unique<Impl>(stadium, render, seed)) {}
StadiumRenderer::~StadiumRenderer() = default;
StadiumRenderer::StadiumRenderer(StadiumRenderer&&) noexcept = default;
StadiumRenderer& StadiumRenderer::operator=(StadiumRenderer&&) noexcept = default;

const StadiumMesh& StadiumRenderer::mesh() const { return impl_->mesh; }
const StadiumOptions& StadiumRenderer::stadium_options() const { return impl_->stadium; }
const RenderOptions& StadiumRenderer::render_options() const { return impl_->render; }

std::pair<double, double> StadiumRenderer::FrameExposureUnion(const Camera& camera, int frame) {
  const double open = camera.FrameOpenTime(frame);
  const double last_row =
      camera.height > 0 ? camera.rolling_shutter_s * (camera.height - 1) / camera.height : 0.0;
  return {open + std::min(0.0, last_row), open + std::max(0.0, last_row) + camera.shutter_s};
}

cv::Rect StadiumRenderer::MoverBox(const Camera& camera, int frame,
                                   const std::vector<MovingSphere>& movers) const {
  ValidateCamera(camera);
  const cv::Rect full(0, 0, camera.width, camera.height);
  if (movers.empty()) return cv::Rect();
  const auto [t0, t1] = FrameExposureUnion(camera, frame);
  const double span = t1 - t0;
  auto project = [&](const Eigen::Vector3d& p_in_cam) {
    const Eigen::Vector2d d = camera.Distort(p_in_cam.head<2>() / p_in_cam.z());
    return Eigen::Vector2d(camera.fx * d.x() + camera.cx, camera.fy * d.y() + camera.cy);
  };
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  constexpr int kSubSteps = 4;
  constexpr int kRim = 16;
  for (const MovingSphere& m : movers) {
    const double r = m.radius_m;
    std::vector<Eigen::Vector3d> steps;
    for (int k = 0; k < kMotionTimeSteps; ++k) {
      steps.push_back(m.position_m(t0 + span * k / (kMotionTimeSteps - 1)));
    }
    for (int k = 0; k < kMotionTimeSteps; ++k) {
      for (int q = 0; q < (k + 1 < kMotionTimeSteps ? kSubSteps : 1); ++q) {
        const Eigen::Vector3d p_world =
            q == 0 ? steps[k]
                   : Eigen::Vector3d(steps[k] + (steps[k + 1] - steps[k]) * (double(q) / kSubSteps));
        const Eigen::Vector3d c = camera.cam_from_world * p_world;
        const double d = c.norm();
        // Behind, touching or very close to the camera: no useful screen box.
        if (!std::isfinite(d) || c.z() - r < 0.05 || r >= 0.5 * d) return full;
        const Eigen::Vector3d axis = c / d;
        const double sin_a = r / d, cos_a = std::sqrt(1 - sin_a * sin_a);
        Eigen::Vector3d e1 = axis.cross(std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX()
                                                                 : Eigen::Vector3d::UnitY());
        e1.normalize();
        const Eigen::Vector3d e2 = axis.cross(e1);
        double sx0 = std::numeric_limits<double>::infinity(), sy0 = sx0, sx1 = -sx0, sy1 = -sx0;
        auto add = [&](const Eigen::Vector2d& px) {
          sx0 = std::min(sx0, px.x());
          sx1 = std::max(sx1, px.x());
          sy0 = std::min(sy0, px.y());
          sy1 = std::max(sy1, px.y());
        };
        add(project(c));
        for (int i = 0; i < kRim; ++i) {
          const double b = 2 * M_PI * i / kRim;
          const Eigen::Vector3d dir =
              cos_a * axis + sin_a * (std::cos(b) * e1 + std::sin(b) * e2);
          if (dir.z() < 1e-3) return full;
          add(project(dir));
        }
        // The 16 rim points can miss up to 2 % of the silhouette's extent.
        const double pad = 0.05 * std::max(sx1 - sx0, sy1 - sy0) + 2.0;
        min_x = std::min(min_x, sx0 - pad);
        max_x = std::max(max_x, sx1 + pad);
        min_y = std::min(min_y, sy0 - pad);
        max_y = std::max(max_y, sy1 + pad);
      }
    }
  }
  // Pixels whose footprint [x - 0.5, x + 0.5] meets [min_x, max_x].
  const double lim = 4.0 * (camera.width + camera.height);
  const int x0 = static_cast<int>(std::floor(std::clamp(min_x + 0.5, -lim, lim)));
  const int x1 = static_cast<int>(std::floor(std::clamp(max_x + 0.5, -lim, lim))) + 1;
  const int y0 = static_cast<int>(std::floor(std::clamp(min_y + 0.5, -lim, lim)));
  const int y1 = static_cast<int>(std::floor(std::clamp(max_y + 0.5, -lim, lim))) + 1;
  return cv::Rect(cv::Point(x0, y0), cv::Point(x1, y1)) & full;
}

cv::Mat StadiumRenderer::RenderBackground(const Camera& camera) {
  ValidateCamera(camera);
  return impl_->GetBackground(camera).image.clone();
}

cv::Mat StadiumRenderer::RenderFrame(const Camera& camera, int frame,
                                     const std::vector<MovingSphere>& movers) {
  ValidateCamera(camera);
  Impl& im = *impl_;
  const Background& bg = im.GetBackground(camera);
  cv::Mat out = bg.image.clone();
  const cv::Rect box = MoverBox(camera, frame, movers);
  if (box.empty()) return out;

  const auto [t0, t1] = FrameExposureUnion(camera, frame);
  const double span = t1 - t0;
  EmbreeScene scene(im.device);
  std::vector<EmbreeGeometry> geoms;
  for (const MovingSphere& m : movers) {
    geoms.push_back(im.MakeMover(m, t0, span));
    scene.Attach(geoms.back());
  }
  scene.Commit();
  const uint64_t frame_key = im.FrameKey(camera, frame);
  const int s2 = im.s2, tn = im.t_count;
  const float inv_t = 1.0f / static_cast<float>(tn);
  im.ForRows(box.y, box.y + box.height, [&](int y0, int y1) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    std::vector<float> times(static_cast<size_t>(s2) * tn);
    std::vector<Eigen::Vector3f> colours(s2);
    for (int y = y0; y < y1; ++y) {
      uint8_t* row = out.ptr<uint8_t>(y);
      for (int x = box.x; x < box.x + box.width; ++x) {
        im.PixelTimes(camera, frame, frame_key, x, y, t0, span, times.data());
        const BgSample* bgs = &bg.samples[(static_cast<size_t>(y) * camera.width + x) * s2];
        for (int s = 0; s < s2; ++s) {
          const SampleRay ray = im.RayAt(camera, x, y, s);
          const Eigen::Vector3f bgc(bgs[s].r, bgs[s].g, bgs[s].b);
          Eigen::Vector3f delta = Eigen::Vector3f::Zero();
          for (int t = 0; t < tn; ++t) {
            RTCRayHit rh = MakeRayHit(ray, bgs[s].depth, times[s * tn + t]);
            rtcIntersect1(scene.get(), &ctx, &rh);
            if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
              delta += im.MoverRadiance(movers[rh.hit.geomID], rh) - bgc;
            }
          }
          // A sample whose rays all miss keeps bgc exactly (bgc + 0).
          colours[s] = bgc + delta * inv_t;
        }
        EncodePixel(colours.data(), s2, row + 3 * x);
      }
    }
  });
  im.device.ThrowIfError("RenderFrame");
  return out;
}

cv::Mat StadiumRenderer::RenderFrameReference(const Camera& camera, int frame,
                                              const std::vector<MovingSphere>& movers) {
  ValidateCamera(camera);
  Impl& im = *impl_;
  const auto [t0, t1] = FrameExposureUnion(camera, frame);
  const double span = t1 - t0;
  EmbreeScene scene(im.device);
  EmbreeGeometry field = im.MakeTriangles();
  const unsigned field_id = scene.Attach(field);
  std::vector<EmbreeGeometry> geoms;
  std::vector<unsigned> mover_of_geom;
  for (size_t i = 0; i < movers.size(); ++i) {
    geoms.push_back(im.MakeMover(movers[i], t0, span));
    const unsigned id = scene.Attach(geoms.back());
    if (mover_of_geom.size() <= id) mover_of_geom.resize(id + 1, 0);
    mover_of_geom[id] = static_cast<unsigned>(i);
  }
  scene.Commit();
  cv::Mat out(camera.height, camera.width, CV_8UC3);
  const uint64_t frame_key = im.FrameKey(camera, frame);
  const int s2 = im.s2, tn = im.t_count;
  const float inv_t = 1.0f / static_cast<float>(tn);
  im.ForRows(0, camera.height, [&](int y0, int y1) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    std::vector<float> times(static_cast<size_t>(s2) * tn);
    std::vector<Eigen::Vector3f> colours(s2);
    for (int y = y0; y < y1; ++y) {
      uint8_t* row = out.ptr<uint8_t>(y);
      for (int x = 0; x < camera.width; ++x) {
        im.PixelTimes(camera, frame, frame_key, x, y, t0, span, times.data());
        for (int s = 0; s < s2; ++s) {
          const SampleRay ray = im.RayAt(camera, x, y, s);
          Eigen::Vector3f sum = Eigen::Vector3f::Zero();
          for (int t = 0; t < tn; ++t) {
            RTCRayHit rh = MakeRayHit(ray, kInf, times[s * tn + t]);
            rtcIntersect1(scene.get(), &ctx, &rh);
            if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID || rh.hit.geomID == field_id) {
              sum += im.StaticRadiance(rh);
            } else {
              sum += im.MoverRadiance(movers[mover_of_geom[rh.hit.geomID]], rh);
            }
          }
          colours[s] = sum * inv_t;
        }
        EncodePixel(colours.data(), s2, row + 3 * x);
      }
    }
  });
  im.device.ThrowIfError("RenderFrameReference");
  return out;
}

}  // namespace lego
