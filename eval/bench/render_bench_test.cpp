#include "eval/bench/render_bench.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "sim/scene/play.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

// Draw 0 of the shipped default scene with its first block shrunk to 192x108
// (same view: the intrinsics scale with the image).
Scene SmallDefaultScene() {
  Scene scene = ParseScene(nlohmann::json::parse(EmbeddedDefaultSceneText()), "default.json");
  Camera& c = scene.blocks[0];
  const double k = 192.0 / c.width;
  c.width = 192;
  c.height = 108;
  c.fx *= k;
  c.fy *= k;
  c.cx *= k;
  c.cy *= k;
  return scene;
}

// The benchmark renders what it says, and its fast path agrees with the brute
// force (the independent oracle) on the shared frames.
TEST(RenderBench, RendersTheFramesAndBothPathsAgree) {
  RenderBenchOptions options;
  options.fast_frames = 6;
  options.reference_frames = 2;
  const Scene scene = SmallDefaultScene();
  const RenderBenchResult r = RunRenderBench(scene, options);
  EXPECT_EQ(r.block, scene.blocks[0].name);
  EXPECT_EQ(r.width, 192);
  EXPECT_EQ(r.height, 108);
  EXPECT_EQ(r.fps, 240);
  EXPECT_EQ(r.fast_frames, 6);
  EXPECT_EQ(r.reference_frames, 2);
  // Frames start `lead_s` before the release at 240 fps.
  const Play play(scene);
  Camera retimed = scene.blocks[0];
  retimed.fps = 240;
  EXPECT_EQ(r.first_frame, retimed.FrameAtTime(play.ReleaseTime() - options.lead_s));
  EXPECT_GT(r.fast_frames_per_s, 0);
  EXPECT_GT(r.reference_frames_per_s, 0);
  EXPECT_NEAR(r.speedup, r.fast_frames_per_s / r.reference_frames_per_s, 1e-9 * r.speedup);
  EXPECT_LT(r.mean_abs_difference, 1.0);
  EXPECT_NE(FormatRenderBench(r).find("speed-up"), std::string::npos);
  // The stages are parts of the fast frames' wall time: they add up to no
  // more than it, and every fast frame is counted once. The region lies in
  // the image, and only its pixels' 2x2 samples can get time rays.
  const RenderStageStats& st = r.fast_stages;
  EXPECT_EQ(st.frames, r.fast_frames);
  EXPECT_GT(st.total(), 0);
  EXPECT_LE(st.total(), r.fast_seconds);
  EXPECT_GT(st.region_pixels, 0);
  EXPECT_LE(st.region_pixels, double(r.fast_frames) * r.width * r.height);
  EXPECT_LE(st.hull_samples, 4 * st.region_pixels);
  EXPECT_NE(FormatRenderBench(r).find("by stage"), std::string::npos);
}

TEST(RenderBench, BadInputNamesWhatIsWrong) {
  const Scene scene = SmallDefaultScene();
  RenderBenchOptions options;
  options.block = "no_such_block";
  try {
    RunRenderBench(scene, options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_block"), std::string::npos);
  }
  options = RenderBenchOptions();
  options.reference_frames = options.fast_frames + 1;
  EXPECT_THROW(RunRenderBench(scene, options), InputError);
  Scene ball_only = scene;
  ball_only.play.reset();
  try {
    RunRenderBench(ball_only, RenderBenchOptions());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/play"), std::string::npos);
  }
}

}  // namespace
}  // namespace lego
