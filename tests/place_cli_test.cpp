// `legotracker place` end to end on a small spec: every output, the scene
// fragments parse as scenes whose blocks are the planned cameras, one
// layout verified by rendering, and bad specs refused without output.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "eval/sets/scene_set.h"
#include "sim/scene/scene.h"
#include "tests/support/cli_test_support.h"

namespace lego {
namespace {

namespace fs = std::filesystem;
using lego::test::CommandResult;
using lego::test::CountFiles;
using lego::test::FreshDir;
using lego::test::ReadJson;
using lego::test::RunCli;

nlohmann::json TinySpec() {
  return nlohmann::json::parse(R"({
    "format": "legotracker.placement/1",
    "plays": {"family": "default", "seed": 5, "count": 2},
    "blocks": 2,
    "mounts": [{"name": "pts", "points_m": [[0.5, -25, 12], [24, 8, 9], [-24, 8, 9], [0, 60, 20]]}],
    "cameras": [{"name": "small", "width_px": 320, "height_px": 180, "hfov_range_deg": [10, 60],
                 "fps": 120, "shutter_s": 0.002}],
    "top": 3
  })");
}

TEST(CliPlace, WritesRankedLayoutsScenesMapsAndAVerification) {
  const fs::path dir = FreshDir("place");
  // A one-cell detection model (every visible ball found within 0.5 px):
  // the small images here would be below what the shipped model detects.
  std::ofstream(dir / "model.json") << nlohmann::json{
      {"format", "legotracker.detection_error_model/1"},
      {"radius_edges_px", {0, 100}},
      {"blur_edges_px", {0, 1000}},
      {"min_samples", 1},
      {"cells",
       {{{{"frames", 100}, {"detections", 100}, {"sigma_px", 0.5}, {"detect_share", 1.0}}}}},
      {"provenance",
       nlohmann::json::object()}}.dump();
  nlohmann::json doc = TinySpec();
  doc["detection_error_model"] = "model.json";
  const fs::path spec = dir / "spec.json";
  std::ofstream(spec) << doc.dump();
  const fs::path out = dir / "out";
  const CommandResult r =
      RunCli("place " + spec.string() + " --out " + out.string() + " --verify 1 --verify-plays 1 " +
             "--cache " + (dir / "cache").string() + " -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json result = ReadJson(out / "layouts.json");
  EXPECT_EQ(result["format"], "legotracker.placement_result/1");
  EXPECT_EQ(result["candidates"], 4);
  const nlohmann::json& layouts = result["layouts"];
  ASSERT_GE(layouts.size(), 1u);
  ASSERT_LE(layouts.size(), 3u);
  // Feasible layouts first, by objective; the infeasible (objective null) after.
  ASSERT_TRUE(layouts[0]["feasible"].get<bool>()) << layouts.dump(1);
  for (size_t i = 1; i < layouts.size(); ++i) {
    if (!layouts[i]["feasible"].get<bool>()) {
      EXPECT_TRUE(layouts[i]["objective"].is_null());
      continue;
    }
    ASSERT_TRUE(layouts[i - 1]["feasible"].get<bool>());
    EXPECT_LE(layouts[i - 1]["objective"].get<double>(), layouts[i]["objective"].get<double>());
  }
  // The scene fragment is a scene whose blocks are the layout's cameras,
  // given by a full cam_from_world.
  const nlohmann::json scene_doc = ReadJson(out / "layout_1.scene.json");
  const Scene scene = ParseScene(scene_doc, "layout_1.scene.json");
  ASSERT_EQ(scene.blocks.size(), 2u);
  for (size_t b = 0; b < 2; ++b) {
    EXPECT_TRUE(scene_doc["blocks"][b].contains("cam_from_world"));
    const auto& pos = layouts[0]["blocks"][b]["position_m"];
    const Eigen::Vector3d centre = scene.blocks[b].CenterInWorld();
    EXPECT_NEAR((centre - Eigen::Vector3d(pos[0], pos[1], pos[2])).norm(), 0.0, 1e-6);
  }
  // The set fragment expands into plays with those blocks.
  const SceneSet set = LoadSceneSet((out / "layout_1.set.json").string());
  ASSERT_EQ(set.scenes.size(), 1u);
  EXPECT_EQ(set.scenes[0].scene["blocks"], scene_doc["blocks"]);
  for (const char* map : {"map_second_block_release_speed.png", "map_ball_diameter.png",
                          "map_pitcher_coverage.png"}) {
    const cv::Mat img = cv::imread((out / map).string());
    EXPECT_FALSE(img.empty()) << map;
  }
  EXPECT_TRUE(fs::exists(out / "candidates.csv"));
  EXPECT_TRUE(fs::exists(out / "verification.csv"));
  ASSERT_TRUE(layouts[0].contains("measured"));
  EXPECT_EQ(layouts[0]["measured"]["plays"], 1);
  fs::remove_all(dir);
}

TEST(CliPlace, BadSpecsExitTwoNamingTheFieldAndWriteNothing) {
  const fs::path dir = FreshDir("place_bad");
  const fs::path spec = dir / "spec.json";
  const fs::path out = dir / "out";
  nlohmann::json doc = TinySpec();
  doc["cameras"][0]["fps"] = -1;
  std::ofstream(spec) << doc.dump();
  CommandResult r = RunCli("place " + spec.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("spec.json:/cameras/0/fps"), std::string::npos) << r.output;
  EXPECT_EQ(CountFiles(out), 0u);
  // No mount a camera can frame from: all points look straight down.
  doc = TinySpec();
  doc["mounts"][0]["points_m"] = {{0, 9.2, 30}};
  std::ofstream(spec) << doc.dump();
  r = RunCli("place " + spec.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/mounts"), std::string::npos) << r.output;
  EXPECT_EQ(CountFiles(out), 0u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lego
