#pragma once

#include <string>

#include "sim/render/renderer.h"
#include "sim/scene/scene.h"

namespace lego {

// What `legotracker bench` measures: the renderer's fast path (cached
// background, ray-cast mover boxes) against its brute-force reference on the
// same frames of one block of a play, with the people moving.
struct RenderBenchOptions {
  // Block to render (its name); empty = the scene's first block.
  std::string block;
  // Frame rate the block is re-timed to (its shutter is capped at 1/fps and
  // its rolling-shutter read-out kept within the frame time); 0 keeps the
  // block's own. The target is a 240 fps block.
  double fps = 240;
  // Frames rendered by the fast path, consecutive, starting `lead_s` before
  // the release, so pitcher, ball, and later batter move during them. More
  // frames average out the per-frame variation. The cached static background
  // is rendered (and timed) apart, before them: a real block renders it once
  // for hundreds of frames.
  int fast_frames = 96;
  // Frames rendered by the brute-force path, spread evenly over the fast
  // frames (each is also compared with the fast path's image). ~1 s each.
  int reference_frames = 3;
  double lead_s = 0.1;
  // Throws lego::InputError naming the field: fast_frames >= 1,
  // reference_frames in [1, fast_frames], fps 0 or in [1, 1000], lead_s finite.
  void Check() const;
};

struct RenderBenchResult {
  std::string block;
  int width = 0, height = 0;
  double fps = 0;
  int first_frame = 0;
  int fast_frames = 0, reference_frames = 0;
  double background_seconds = 0;                   // the fast path's one-off background render
  double fast_seconds = 0, reference_seconds = 0;  // wall time of the frame renders
  // Process CPU time of the fast frames, summed over threads: on a loaded
  // machine, CPU time / cores bounds what an idle machine would take.
  double fast_cpu_seconds = 0;
  double fast_frames_per_s = 0, reference_frames_per_s = 0;
  double speedup = 0;  // fast_frames_per_s / reference_frames_per_s
  // Where the fast frames' wall time went, summed over them.
  RenderStageStats fast_stages;
  // Fast against reference on the reference frames, 8-bit levels over all
  // channels: the mean absolute difference and the largest one.
  double mean_abs_difference = 0;
  int max_abs_difference = 0;
};

// Runs the benchmark on `scene` (which must have a play with people, else
// InputError: the benchmark is about frames with players). Both paths use the
// scene's render options (threads included) and the same renderer object.
RenderBenchResult RunRenderBench(const Scene& scene, const RenderBenchOptions& options);

// A few lines for the terminal: both rates, the ratio, the agreement.
std::string FormatRenderBench(const RenderBenchResult& result);

}  // namespace lego
