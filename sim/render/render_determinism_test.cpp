// The same scene gives the same bytes whatever the thread count (docs/cli.md,
// render): issue 14's scene, shortened. Its second block is not a preset
// (own position, look-at and shutter); its MP4 used to differ from run to run
// at -j 2 although every rendered frame was the same: x264's AVX-512 code
// read heap memory it had never written (sim/render/video_writer.cpp).
#include <gtest/gtest.h>
#include <malloc.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim/people/crowd.h"
#include "sim/render/render_job.h"
#include "sim/render/renderer.h"
#include "sim/render/video_writer.h"
#include "sim/scene/play.h"
#include "sim/scene/scene.h"

namespace lego {
namespace {

namespace fs = std::filesystem;

// Draw 0 of the default scene seen by issue 14's two blocks, cut to the
// 0.4 s after 1.6 s (24 frames per block at 480x270, 60 fps).
Scene TwoBlockScene() {
  nlohmann::json doc = nlohmann::json::parse(EmbeddedDefaultSceneText());
  doc["duration_s"] = 2.0;
  doc["blocks"] = nlohmann::json::parse(R"([
    {"preset": "high_first", "width_px": 480, "height_px": 270, "fps": 60, "clock_offset_s": 1.6},
    {"name": "third_base", "position_m": [-20, 10, 8], "look_at_m": [0, 9, 1],
     "width_px": 480, "height_px": 270, "hfov_deg": 45, "fps": 60, "shutter_s": 0.001,
     "clock_offset_s": 1.6}])");
  return ParseScene(doc, "render_determinism_test");
}

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path FreshDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("lego_determinism_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

// Every file RunRenderJob writes, by name.
std::vector<std::pair<std::string, std::string>> RenderFiles(Scene scene, int threads,
                                                             const std::string& tag) {
  scene.render.num_threads = threads;
  const tbb::global_control allow(tbb::global_control::max_allowed_parallelism,
                                  static_cast<size_t>(threads));
  const fs::path dir = FreshDir(tag);
  RunRenderJob(scene, dir.string());
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file()) files.emplace_back(e.path().filename().string(), ReadBytes(e.path()));
  }
  std::sort(files.begin(), files.end());
  fs::remove_all(dir);
  return files;
}

TEST(RenderJobDeterminism, TwoBlocksGiveTheSameBytesWithOneTwoAndFourThreads) {
  const Scene scene = TwoBlockScene();
  const auto reference = RenderFiles(scene, 1, "j1");
  ASSERT_GE(reference.size(), 4u);  // two videos, truth.json, cameras.json
  for (const int threads : {2, 4, 2, 4}) {
    const auto files = RenderFiles(scene, threads, "j" + std::to_string(threads));
    ASSERT_EQ(files.size(), reference.size()) << threads << " threads";
    for (size_t i = 0; i < files.size(); ++i) {
      EXPECT_EQ(files[i].first, reference[i].first);
      EXPECT_TRUE(files[i].second == reference[i].second)
          << files[i].first << " differs with " << threads << " threads";
    }
  }
}

// The root cause directly: the same frames give the same MP4 whatever the
// heap held before (glibc's M_PERTURB fills every new allocation with a
// given byte). The frames are the third_base block's first 8.
TEST(VideoWriterDeterminism, BytesDoNotDependOnWhatTheHeapHeld) {
#if defined(__SANITIZE_ADDRESS__)
  // ASan's allocator replaces glibc's (mallopt(M_PERTURB) has no effect and
  // new blocks are filled with one fixed byte), so the heap cannot be made to
  // hold different contents here; the release suite runs this check.
  GTEST_SKIP() << "needs glibc's allocator (M_PERTURB); not under AddressSanitizer";
#endif
  const Scene scene = TwoBlockScene();
  const Play play(scene);
  RenderOptions render = scene.render;
  render.num_threads = 1;
  StadiumRenderer renderer(scene.stadium, render, scene.seed);
  const std::vector<MovingSphere> spheres = PlaySpheres(play, scene.flight.ball_radius_m);
  const Camera& cam = scene.blocks[1];
  const std::vector<MovingBody> bodies =
      BlockBodies(PlayBodies(play), MovingSpectators(scene.stadium, scene.seed), cam);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 8; ++i) frames.push_back(renderer.RenderFrame(cam, i, spheres, bodies));

  const fs::path dir = FreshDir("heap");
  fs::create_directories(dir);
  std::vector<std::string> bytes;
  for (const int perturb : {165, 77, 0}) {
    ASSERT_EQ(mallopt(M_PERTURB, perturb), 1);
    const fs::path file = dir / ("perturb_" + std::to_string(perturb) + ".mp4");
    {
      VideoFileWriter writer(file.string(), cam.fps, cv::Size(cam.width, cam.height), scene.video);
      for (const cv::Mat& f : frames) writer.Write(f);
      writer.Close();
    }
    mallopt(M_PERTURB, 0);
    bytes.push_back(ReadBytes(file));
  }
  fs::remove_all(dir);
  ASSERT_FALSE(bytes[0].empty());
  EXPECT_TRUE(bytes[0] == bytes[1]) << "M_PERTURB 165 and 77 give different MP4s";
  EXPECT_TRUE(bytes[0] == bytes[2]) << "M_PERTURB 165 and 0 give different MP4s";
}

}  // namespace
}  // namespace lego
