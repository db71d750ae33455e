// The architecture the build relies on (docs/architecture.md): no include
// cycle between modules, and no include across a forbidden arrow between the
// pipeline's folders. The checks run on the real source tree; the first two
// tests show on hand-made graphs that they find what they must.

#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "tests/support/include_graph.h"

namespace lego::test {
namespace {

const std::vector<std::string> kSourceFolders = {"sim", "tracker", "eval", "tests"};

// Who may include whom. The tracker never sees the simulator; the simulator
// sees only the tracker's core (the file formats and cameras they share);
// tests of any folder may use the helpers in tests/support;
// only sim/render, the viewers and the CLI see the renderer (it links Embree
// and FFmpeg); test helpers live in tests/support.
const std::vector<LayerRule> kRules = {
    {"tracker/core", {"tracker/core", "tests/support"}},
    {"tracker/ball", {"tracker/ball", "tracker/core", "tests/support"}},
    {"tracker/players", {"tracker/players", "tracker/ball", "tracker/core", "tests/support"}},
    {"tracker/events",
     {"tracker/events", "tracker/players", "tracker/ball", "tracker/core", "tests/support"}},
    {"tracker/fit3d", {"tracker/fit3d", "tracker/ball", "tracker/core", "tests/support"}},
    {"tracker/", {"tracker/", "tests/support"}},
    {"sim/render", {"sim/", "tracker/core", "tests/support"}},
    {"sim/",
     {"sim/physics", "sim/people", "sim/scene", "sim/sensors", "sim/truth", "tracker/core",
      "tests/support"}},
    {"eval/scoring",
     {"eval/scoring", "sim/physics", "sim/people", "sim/scene", "sim/sensors", "sim/truth",
      "tracker/", "tests/support"}},
    {"eval/regress",
     {"eval/regress", "eval/scoring", "sim/physics", "sim/people", "sim/scene", "sim/sensors",
      "sim/truth", "tracker/", "tests/support"}},
    {"eval/sets", {"eval/sets", "eval/scoring", "sim/", "tracker/", "tests/support"}},
    {"eval/tune", {"eval/tune", "tracker/", "tests/support"}},
    {"eval/place",
     {"eval/place", "eval/sets", "eval/scoring", "sim/", "tracker/", "tests/support"}},
    {"eval/study",
     {"eval/study", "sim/physics", "sim/people", "sim/scene", "sim/sensors", "sim/truth",
      "tracker/", "tests/support"}},
};

TEST(IncludeGraph, FindsACycleAndOnlyIt) {
  const std::map<std::string, std::set<std::string>> graph = {
      {"a", {"b"}}, {"b", {"c"}}, {"c", {"a", "d"}}, {"d", {}}, {"e", {"d"}}};
  const auto cycles = Cycles(graph);
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_EQ(cycles[0], (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_TRUE(Cycles({{"x", {"y"}}, {"y", {}}}).empty());
}

TEST(IncludeGraph, ModulesJoinHeaderAndSourceAndRulesFlagTheWrongArrow) {
  IncludeGraph g;
  g.includes["sim/scene/scene.h"] = {"sim/render/renderer.h"};
  g.includes["sim/render/renderer.h"] = {"sim/scene/scene.h"};
  g.includes["sim/render/renderer.cpp"] = {"sim/render/renderer.h", "tracker/core/camera.h"};
  g.includes["tracker/core/camera.h"] = {};
  const auto modules = ModuleGraph(g);
  EXPECT_EQ(modules.at("sim/render/renderer"),
            (std::set<std::string>{"sim/scene/scene", "tracker/core/camera"}));
  EXPECT_EQ(Cycles(modules).size(), 1u);
  EXPECT_EQ(ForbiddenIncludes(g, kRules),
            (std::vector<std::string>{"sim/scene/scene.h -> sim/render/renderer.h"}));
}

std::string Listed(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += "  " + l + "\n";
  return out;
}

TEST(Layering, TheModuleGraphHasNoCycle) {
  const IncludeGraph graph = ReadIncludeGraph(LEGO_SOURCE_DIR, kSourceFolders);
  const auto modules = ModuleGraph(graph);
  ASSERT_GT(modules.size(), 100u) << "the source tree was not found at " << LEGO_SOURCE_DIR;
  size_t edges = 0;
  for (const auto& [m, deps] : modules) edges += deps.size();
  std::cout << modules.size() << " modules, " << edges << " include edges\n";
  for (const auto& cycle : Cycles(modules)) ADD_FAILURE() << "include cycle:\n" << Listed(cycle);
}

TEST(Layering, NoFileIncludesAcrossAForbiddenArrow) {
  const IncludeGraph graph = ReadIncludeGraph(LEGO_SOURCE_DIR, kSourceFolders);
  const std::vector<std::string> bad = ForbiddenIncludes(graph, kRules);
  EXPECT_TRUE(bad.empty()) << bad.size() << " forbidden includes:\n" << Listed(bad);
}

}  // namespace
}  // namespace lego::test
