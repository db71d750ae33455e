#include "eval/bench/render_bench.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <opencv2/core.hpp>

#include "sim/render/render_job.h"
#include "sim/render/renderer.h"
#include "sim/scene/play.h"
#include "tracker/core/elapsed.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

void RenderBenchOptions::Check() const {
  if (fast_frames < 1) throw InputError("RenderBenchOptions.fast_frames", "expected >= 1");
  if (reference_frames < 1 || reference_frames > fast_frames) {
    throw InputError("RenderBenchOptions.reference_frames", "expected in [1, fast_frames]");
  }
  if (!(fps == 0 || (std::isfinite(fps) && fps >= 1 && fps <= 1000))) {
    throw InputError("RenderBenchOptions.fps", "expected 0 (keep the block's) or in [1, 1000]");
  }
  if (!std::isfinite(lead_s))
    throw InputError("RenderBenchOptions.lead_s", "expected a finite number");
}

namespace {

// The index of the benchmarked block: options.block, or the first.
size_t BenchBlockIndex(const Scene& scene, const RenderBenchOptions& options) {
  if (scene.blocks.empty())
    throw InputError(scene.file + ": /blocks", "the scene has no camera blocks");
  size_t index = 0;
  if (!options.block.empty()) {
    while (index < scene.blocks.size() && scene.blocks[index].name != options.block) ++index;
    if (index == scene.blocks.size()) {
      throw InputError("--block", "no camera block named '" + options.block + "' in " + scene.file);
    }
  }
  return index;
}

// The block's camera at options.fps (0 keeps its rate), shutter and rolling
// shutter shortened to fit the frame period.
Camera BenchCamera(const Camera& block, const RenderBenchOptions& options) {
  Camera camera = block;
  if (options.fps > 0) {
    camera.fps = options.fps;
    camera.shutter_s = std::min(camera.shutter_s, 1.0 / options.fps);
    camera.rolling_shutter_s =
        std::min(camera.rolling_shutter_s, 1.0 / options.fps - camera.shutter_s);
  }
  return camera;
}

// The frame range of the benchmark: options.lead_s before the release, as
// many fast frames as the block holds up to options.fast_frames.
void ChooseBenchFrames(const Scene& scene, size_t index, const Camera& camera, const Play& play,
                       const RenderBenchOptions& options, RenderBenchResult* r) {
  r->block = camera.name;
  r->width = camera.width;
  r->height = camera.height;
  r->fps = camera.fps;
  r->first_frame = std::max(0, camera.FrameAtTime(play.ReleaseTime() - options.lead_s));
  Scene retimed = scene;
  retimed.blocks[index] = camera;
  const int available = retimed.FrameCount(index);
  r->first_frame = std::min(r->first_frame, std::max(0, available - options.fast_frames));
  r->fast_frames = std::min(options.fast_frames, available - r->first_frame);
  if (r->fast_frames < 1)
    throw InputError(scene.file + ": /duration_s", "too short for one frame of the block");
  r->reference_frames = std::min(options.reference_frames, r->fast_frames);
}

// The frames rendered by both renderers, spread evenly over the fast frames.
std::vector<int> ReferenceFrameNumbers(const RenderBenchResult& r) {
  std::vector<int> reference_at;
  for (int k = 0; k < r.reference_frames; ++k) {
    reference_at.push_back(
        r.first_frame +
        (r.reference_frames == 1 ? 0 : k * (r.fast_frames - 1) / (r.reference_frames - 1)));
  }
  return reference_at;
}

// Renders and times the fast frames; returns the images of `reference_at`.
std::vector<cv::Mat> TimeFastFrames(StadiumRenderer& renderer, const Camera& camera,
                                    const std::vector<MovingSphere>& spheres,
                                    const std::vector<MovingBody>& bodies,
                                    const std::vector<int>& reference_at, RenderBenchResult* r) {
  std::vector<cv::Mat> fast_images;
  spdlog::info("bench {}: {} fast frames {}x{} at {} fps from frame {}", r->block, r->fast_frames,
               r->width, r->height, r->fps, r->first_frame);
  // The static background is rendered once per block and reused by every
  // frame; it is timed apart so the rate is that of a long render.
  const auto background_start = Clock::now();
  renderer.RenderBackground(camera);
  r->background_seconds = SecondsSince(background_start);
  renderer.ResetStageStats();
  const std::clock_t fast_cpu_start = std::clock();
  const auto fast_start = Clock::now();
  for (int i = 0; i < r->fast_frames; ++i) {
    const int frame = r->first_frame + i;
    cv::Mat image = renderer.RenderFrame(camera, frame, spheres, bodies);
    if (std::find(reference_at.begin(), reference_at.end(), frame) != reference_at.end()) {
      fast_images.push_back(image);
    }
  }
  r->fast_seconds = SecondsSince(fast_start);
  r->fast_cpu_seconds = static_cast<double>(std::clock() - fast_cpu_start) / CLOCKS_PER_SEC;
  r->fast_stages = renderer.stage_stats();
  return fast_images;
}

// Renders and times the brute-force frames of `reference_at`.
std::vector<cv::Mat> TimeReferenceFrames(StadiumRenderer& renderer, const Camera& camera,
                                         const std::vector<MovingSphere>& spheres,
                                         const std::vector<MovingBody>& bodies,
                                         const std::vector<int>& reference_at,
                                         RenderBenchResult* r) {
  spdlog::info("bench {}: {} brute-force frames", r->block, r->reference_frames);
  const auto reference_start = Clock::now();
  std::vector<cv::Mat> reference_images;
  for (int frame : reference_at) {
    reference_images.push_back(renderer.RenderFrameReference(camera, frame, spheres, bodies));
  }
  r->reference_seconds = SecondsSince(reference_start);
  return reference_images;
}

// The mean and largest absolute difference of the fast and brute-force images.
void CompareImages(const std::vector<cv::Mat>& fast_images,
                   const std::vector<cv::Mat>& reference_images, RenderBenchResult* r) {
  double abs_sum = 0;
  double values = 0;
  for (size_t k = 0; k < reference_images.size(); ++k) {
    cv::Mat diff;
    cv::absdiff(fast_images[k], reference_images[k], diff);
    const cv::Scalar channel_sums = cv::sum(diff);
    abs_sum += channel_sums[0] + channel_sums[1] + channel_sums[2];
    values += static_cast<double>(diff.total()) * diff.channels();
    double max_value = 0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &max_value);
    r->max_abs_difference = std::max(r->max_abs_difference, static_cast<int>(max_value));
  }
  r->mean_abs_difference = abs_sum / values;
}

}  // namespace

RenderBenchResult RunRenderBench(const Scene& scene, const RenderBenchOptions& options) {
  options.Check();
  const size_t index = BenchBlockIndex(scene, options);
  const Play play(scene);
  if (!play.has_people()) {
    throw InputError(scene.file + ": /play", "the render benchmark needs a play with people");
  }
  const Camera camera = BenchCamera(scene.blocks[index], options);
  RenderBenchResult r;
  ChooseBenchFrames(scene, index, camera, play, options, &r);

  StadiumRenderer renderer(scene.stadium, scene.render, scene.seed);
  // The block's camera and sensor effects, as `render` applies them.
  if (index < scene.block_effects.size()) {
    renderer.SetCameraEffects(camera.name, scene.block_effects[index].camera);
  }
  const std::vector<MovingSphere> spheres = PlaySpheres(play, scene.flight.ball_radius_m);
  // As `render` draws the block: the people, the bat and the moving spectators.
  const std::vector<MovingBody> bodies =
      BlockBodies(PlayBodies(play), MovingSpectators(scene.stadium, scene.seed), camera);

  const std::vector<int> reference_at = ReferenceFrameNumbers(r);
  const std::vector<cv::Mat> fast_images =
      TimeFastFrames(renderer, camera, spheres, bodies, reference_at, &r);
  const std::vector<cv::Mat> reference_images =
      TimeReferenceFrames(renderer, camera, spheres, bodies, reference_at, &r);
  CompareImages(fast_images, reference_images, &r);
  r.fast_frames_per_s = r.fast_frames / r.fast_seconds;
  r.reference_frames_per_s = r.reference_frames / r.reference_seconds;
  r.speedup = r.fast_frames_per_s / r.reference_frames_per_s;
  return r;
}

std::string FormatRenderBench(const RenderBenchResult& r) {
  std::string text = fmt::format(
      "render bench, block {}, {}x{} at {:g} fps, frames from {}, with players\n"
      "  background     rendered once per block in {:.2f} s (not in the rates)\n"
      "  fast path      {:4} frames in {:7.2f} s: {:7.2f} frames/s ({:6.1f} ms/frame)\n"
      "  brute force    {:4} frames in {:7.2f} s: {:7.2f} frames/s ({:6.1f} ms/frame)\n"
      "  fast path CPU  {:.1f} ms/frame summed over all threads\n"
      "  speed-up       {:.1f}x\n"
      "  agreement      mean |fast - reference| {:.3f} levels, max {} levels\n",
      r.block, r.width, r.height, r.fps, r.first_frame, r.background_seconds, r.fast_frames,
      r.fast_seconds, r.fast_frames_per_s, 1000 * r.fast_seconds / r.fast_frames,
      r.reference_frames, r.reference_seconds, r.reference_frames_per_s,
      1000 * r.reference_seconds / r.reference_frames, 1000 * r.fast_cpu_seconds / r.fast_frames,
      r.speedup, r.mean_abs_difference, r.max_abs_difference);
  const RenderStageStats& st = r.fast_stages;
  const double per_frame_ms = 1000.0 / std::max(1, r.fast_frames);
  text += fmt::format(
      "  fast path wall time per frame, by stage (ms): motion {:.1f}, boxes {:.1f}, "
      "background {:.1f},\n    scene {:.1f}, rays {:.1f}, sensor {:.1f}; per frame {:.0f} region "
      "pixels ({:.1f} %), {:.0f} samples with time rays\n",
      st.motion * per_frame_ms, st.boxes * per_frame_ms, st.background * per_frame_ms,
      st.scene * per_frame_ms, st.rays * per_frame_ms, st.sensor * per_frame_ms,
      st.region_pixels / std::max(1, r.fast_frames),
      100.0 * st.region_pixels / std::max(1, r.fast_frames) / (double(r.width) * r.height),
      st.hull_samples / std::max(1, r.fast_frames));
  return text;
}

}  // namespace lego
