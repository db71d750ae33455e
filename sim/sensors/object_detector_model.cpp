#include "sim/sensors/object_detector_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "sim/sensors/detector_common.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

using detector_internal::BlurFactor;
using detector_internal::BlurLengthPx;
using detector_internal::StandardNormal;
using detector_internal::Stream;
using detector_internal::Uniform;
using detector_internal::Uniform01;

constexpr uint64_t kBatPurpose = 0x6f626a2d62617400ull;    // "obj-bat"
constexpr uint64_t kGlovePurpose = 0x6f626a2d676c6f76ull;  // "obj-glov"
constexpr uint64_t kFalsePurpose = 0x6f626a2d66616c73ull;  // "obj-fals"

const FrameTruth* FrameAt(const BlockTruth& block, int frame) {
  if (frame < 0 || frame >= static_cast<int>(block.frames.size())) return nullptr;
  return &block.frames[frame];
}

std::optional<Eigen::Vector2d> KnobPx(const FrameTruth* f) {
  if (f == nullptr || !f->bat) return std::nullopt;
  return f->bat->knob_px;
}
std::optional<Eigen::Vector2d> TipPx(const FrameTruth* f) {
  if (f == nullptr || !f->bat) return std::nullopt;
  return f->bat->tip_px;
}
std::optional<Eigen::Vector2d> GlovePx(const FrameTruth* f) {
  if (f == nullptr || !f->glove) return std::nullopt;
  return f->glove->pixel;
}

// Image bounds of pixel centres' cells: [-0.5, width - 0.5] × [-0.5, height - 0.5].
PixelBox ClipToImage(PixelBox b, const Camera& cam) {
  b.left = std::clamp(b.left, -0.5, cam.width - 0.5);
  b.right = std::clamp(b.right, -0.5, cam.width - 0.5);
  b.top = std::clamp(b.top, -0.5, cam.height - 0.5);
  b.bottom = std::clamp(b.bottom, -0.5, cam.height - 0.5);
  return b;
}

// Pixels per metre at the depth of world point p, nullopt behind the camera.
std::optional<double> PixelsPerMetre(const Camera& cam, const Eigen::Vector3d& p_in_world) {
  const double z = (cam.cam_from_world * p_in_world).z();
  if (!(z > 1e-9)) return std::nullopt;
  return cam.fx / z;
}

// The draws of one true object, always taken in the same order.
struct ObjectDraws {
  double u_detect;
  std::array<double, 4> edge;  // N(0, 1) for left, top, right, bottom
  double score;                // N(0, 1)
};

ObjectDraws DrawObject(pcg32& rng) {
  ObjectDraws d;
  d.u_detect = Uniform01(rng);
  for (double& e : d.edge) e = StandardNormal(rng);
  d.score = StandardNormal(rng);
  return d;
}

// blur: the object's streak in its own diameters.
std::optional<Detection> Emit(const std::string& category, int frame, const PixelBox& exact,
                              double p_detect, double blur, const ObjectDraws& d, const Camera& cam,
                              const ObjectDetectorOptions& o) {
  if (!(exact.Area() > 0) || d.u_detect >= p_detect) return std::nullopt;
  const double sw = o.box_noise_fraction * exact.Width();
  const double sh = o.box_noise_fraction * exact.Height();
  const double l = exact.left + sw * d.edge[0], r = exact.right + sw * d.edge[2];
  const double t = exact.top + sh * d.edge[1], b = exact.bottom + sh * d.edge[3];
  Detection det;
  det.frame = frame;
  det.category = category;
  det.box = ClipToImage({std::min(l, r), std::min(t, b), std::max(l, r), std::max(t, b)}, cam);
  det.score = std::clamp(
      o.score_sharp * BlurFactor(blur, o.score_blur_scale_diameters) + o.score_sigma * d.score,
      o.score_min, 1.0);
  return det;
}

}  // namespace

double BatBlurLengthPx(const BlockTruth& block, int frame, double fps, double shutter_s) {
  const FrameTruth* cur = FrameAt(block, frame);
  if (cur == nullptr || !cur->bat) return 0;
  const FrameTruth* prev = FrameAt(block, frame - 1);
  const FrameTruth* next = FrameAt(block, frame + 1);
  return std::max(BlurLengthPx(KnobPx(prev), KnobPx(cur), KnobPx(next), fps, shutter_s),
                  BlurLengthPx(TipPx(prev), TipPx(cur), TipPx(next), fps, shutter_s));
}

std::vector<Detection> SimulateObjectFrame(const BlockTruth& block, int frame, const Camera& camera,
                                           const ObjectDetectorOptions& options, uint64_t seed) {
  options.Check();
  const FrameTruth* cur = FrameAt(block, frame);
  if (cur == nullptr) {
    throw InputError("SimulateObjectFrame.frame",
                     fmt::format("must be in [0, {}) (got {})", block.frames.size(), frame));
  }
  const ObjectDetectorOptions& o = options;
  std::vector<Detection> out;

  pcg32 bat_rng = Stream(seed, kBatPurpose, block.name, frame, 0);
  const ObjectDraws bat_draws = DrawObject(bat_rng);
  if (cur->bat && (cur->bat->knob_in_image || cur->bat->tip_in_image) &&
      cur->bat->knob_px.allFinite() && cur->bat->tip_px.allFinite()) {
    const BatFrameTruth& bat = *cur->bat;
    if (const auto ppm = PixelsPerMetre(camera, 0.5 * (bat.knob_m + bat.tip_m))) {
      const double pad = *ppm * o.bat_radius_m;
      const PixelBox exact = ClipToImage({std::min(bat.knob_px.x(), bat.tip_px.x()) - pad,
                                          std::min(bat.knob_px.y(), bat.tip_px.y()) - pad,
                                          std::max(bat.knob_px.x(), bat.tip_px.x()) + pad,
                                          std::max(bat.knob_px.y(), bat.tip_px.y()) + pad},
                                         camera);
      const double blur = BatBlurLengthPx(block, frame, camera.fps, camera.shutter_s) / (2 * pad);
      const double p = o.bat_sharp_probability * BlurFactor(blur, o.bat_blur_scale_diameters);
      if (auto d = Emit("bat", frame, exact, p, blur, bat_draws, camera, o)) out.push_back(*d);
    }
  }

  pcg32 glove_rng = Stream(seed, kGlovePurpose, block.name, frame, 0);
  const ObjectDraws glove_draws = DrawObject(glove_rng);
  if (cur->glove && cur->glove->in_image && cur->glove->pixel.allFinite()) {
    const GloveFrameTruth& glove = *cur->glove;
    if (const auto ppm = PixelsPerMetre(camera, glove.position_m)) {
      const double half = *ppm * o.glove_radius_m;
      const Eigen::Vector2d& c = glove.pixel;
      const PixelBox exact =
          ClipToImage({c.x() - half, c.y() - half, c.x() + half, c.y() + half}, camera);
      const double blur =
          BlurLengthPx(GlovePx(FrameAt(block, frame - 1)), c, GlovePx(FrameAt(block, frame + 1)),
                       camera.fps, camera.shutter_s) /
          (2 * half);
      const double p = o.glove_sharp_probability * BlurFactor(blur, o.glove_blur_scale_diameters);
      if (auto d = Emit("glove", frame, exact, p, blur, glove_draws, camera, o)) {
        out.push_back(*d);
      }
    }
  }

  const char* kFalseCategories[2] = {"bat", "glove"};
  const double kFalseProbability[2] = {o.false_bat_probability, o.false_glove_probability};
  for (int c = 0; c < 2; ++c) {
    pcg32 rng = Stream(seed, kFalsePurpose, block.name, frame, static_cast<uint64_t>(c));
    const double u = Uniform01(rng);
    const double cx = Uniform(rng, -0.5, camera.width - 0.5);
    const double cy = Uniform(rng, -0.5, camera.height - 0.5);
    const double w = Uniform(rng, o.false_min_size, o.false_max_size) * camera.height;
    const double h = Uniform(rng, o.false_min_size, o.false_max_size) * camera.height;
    const double score = Uniform(rng, o.score_min, o.false_score_max);
    if (u >= kFalseProbability[c]) continue;
    Detection d;
    d.frame = frame;
    d.category = kFalseCategories[c];
    d.box = ClipToImage({cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2}, camera);
    d.score = score;
    out.push_back(d);
  }
  return out;
}

std::vector<Detection> SimulateObjectDetector(const BlockTruth& block, const Camera& camera,
                                              const ObjectDetectorOptions& options, uint64_t seed) {
  options.Check();
  std::vector<Detection> out;
  for (int i = 0; i < static_cast<int>(block.frames.size()); ++i) {
    const std::vector<Detection> f = SimulateObjectFrame(block, i, camera, options, seed);
    out.insert(out.end(), f.begin(), f.end());
  }
  return out;
}

}  // namespace lego
