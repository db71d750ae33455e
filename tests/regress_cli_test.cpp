// The regression gate through the command line: a scene set rendered once
// into a cache, `regress` passing against its own baseline with identical
// score bytes on a second run, and failing with exit 1, naming the metrics,
// when the tracker gets worse.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>
#include <string>

#include "tests/support/cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using lego::test::CommandResult;
using lego::test::FreshDir;
using lego::test::ReadBytes;
using lego::test::ReadJson;
using lego::test::RunCli;

const std::string kTinyScene = std::string(LEGO_SOURCE_DIR) + "/tests/data/tiny_scene.json";

void WriteJson(const fs::path& p, const nlohmann::json& doc) { std::ofstream(p) << doc.dump(1); }

// Two plays of the tiny scene (its own seed and seed 7), rendered once.
class RegressCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(FreshDir("regress_cli"));
    WriteJson(
        *dir_ / "set.json",
        {{"format", "legotracker.scene_set/1"},
         {"scenes", {{{"scene", kTinyScene}}, {{"scene", kTinyScene}, {"patch", {{"seed", 7}}}}}}});
    first_render_ = new CommandResult(RunCli("set render " + Set() + " --cache " + Cache()));
    update_ = new CommandResult(
        RunCli("regress " + Set() + " --baseline " + Baseline() + " --update --cache " + Cache()));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete first_render_;
    delete update_;
  }
  static std::string Set() { return (*dir_ / "set.json").string(); }
  static std::string Cache() { return (*dir_ / "cache").string(); }
  static std::string Baseline() { return (*dir_ / "baseline.json").string(); }
  static fs::path* dir_;
  static CommandResult* first_render_;
  static CommandResult* update_;
};
fs::path* RegressCli::dir_ = nullptr;
CommandResult* RegressCli::first_render_ = nullptr;
CommandResult* RegressCli::update_ = nullptr;

TEST_F(RegressCli, SetRenderFillsTheCacheOnceAndThenReusesIt) {
  ASSERT_EQ(first_render_->exit_code, 0) << first_render_->output;
  EXPECT_NE(first_render_->output.find("2 rendered"), std::string::npos) << first_render_->output;
  int entries = 0;
  for (const auto& e : fs::directory_iterator(Cache())) {
    const std::string name = e.path().filename().string();
    EXPECT_NE(name[0], '.') << "staging folder left: " << name;
    EXPECT_TRUE(fs::is_regular_file(e.path() / "truth.json")) << name;
    EXPECT_TRUE(fs::is_regular_file(e.path() / "scene.json")) << name;
    ++entries;
  }
  EXPECT_EQ(entries, 2);  // two seeds: two plays, two keys
  const CommandResult again = RunCli("set render " + Set() + " --cache " + Cache());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("0 rendered, 2 already cached"), std::string::npos) << again.output;
}

TEST_F(RegressCli, TheUnchangedTrackerPassesWithIdenticalScoreBytes) {
  ASSERT_EQ(update_->exit_code, 0) << update_->output;
  const nlohmann::json baseline = ReadJson(Baseline());
  EXPECT_EQ(baseline["format"], "legotracker.regress_baseline/1");
  EXPECT_GT(baseline["metrics"].size(), 6u);
  const fs::path a = *dir_ / "run_a", b = *dir_ / "run_b";
  const std::string junit = (*dir_ / "junit.xml").string();
  const CommandResult ra = RunCli("regress " + Set() + " --baseline " + Baseline() + " --cache " +
                                  Cache() + " --out " + a.string() + " --junit " + junit);
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  const CommandResult rb = RunCli("regress " + Set() + " --baseline " + Baseline() + " --cache " +
                                  Cache() + " --out " + b.string() + " -j 1");
  ASSERT_EQ(rb.exit_code, 0) << rb.output;
  for (const char* play : {"e0_0000", "e1_0000"}) {
    EXPECT_EQ(ReadBytes(a / play / "scores.json"), ReadBytes(b / play / "scores.json")) << play;
  }
  EXPECT_EQ(ReadBytes(a / "metrics.json"), ReadBytes(b / "metrics.json"));
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file(junit.c_str()));
  const pugi::xml_node suite = doc.child("testsuites").child("testsuite");
  EXPECT_EQ(suite.attribute("failures").as_int(), 0);
  EXPECT_EQ(static_cast<size_t>(suite.attribute("tests").as_int()), baseline["metrics"].size());
}

TEST_F(RegressCli, AStricterBallThresholdFailsAndNamesTheMetricsThatFell) {
  ASSERT_EQ(update_->exit_code, 0) << update_->output;
  const fs::path options = *dir_ / "strict.json";
  WriteJson(options, {{"gbcv", {{"confidence_threshold", 2.6}}}});
  const std::string junit = (*dir_ / "junit_strict.xml").string();
  const CommandResult r =
      RunCli("regress " + Set() + " --baseline " + Baseline() + " --cache " + Cache() +
             " --tracker-options " + options.string() + " --junit " + junit);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("ball_recall"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("WORSE"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("metrics worse than the baseline"), std::string::npos) << r.output;
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file(junit.c_str()));
  EXPECT_GT(doc.child("testsuites").child("testsuite").attribute("failures").as_int(), 0);
}

TEST_F(RegressCli, BadSetsAndBaselinesAreNamed) {
  const fs::path bad = *dir_ / "bad_set.json";
  WriteJson(bad, {{"format", "legotracker.scene_set/1"},
                  {"scenes", {{{"scene", kTinyScene}, {"cuont", 3}}}}});
  const CommandResult r = RunCli("set render " + bad.string() + " --cache " + Cache());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/scenes/0/cuont"), std::string::npos) << r.output;
  const CommandResult missing = RunCli("regress " + Set() + " --baseline " +
                                       (*dir_ / "none.json").string() + " --cache " + Cache());
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("none.json"), std::string::npos) << missing.output;
}

// A two-point grid whose answer is known: at confidence 2.6 (above a1 + a2 =
// 2) no triple passes and the ball F1 is 0, so the best trial is 1.8. The
// --tracker-options file lies under both trials and ends up in
// best_options.json beside the best trial's value.
TEST_F(RegressCli, TuneFindsTheKnownBestPointAndKeepsTheStartingOptions) {
  ASSERT_EQ(first_render_->exit_code, 0) << first_render_->output;
  const fs::path space = *dir_ / "space.json", start = *dir_ / "start.json";
  WriteJson(
      space,
      {{"format", "legotracker.tune_space/1"},
       {"parameters",
        {{{"option", "gbcv.confidence_threshold"}, {"type", "choice"}, {"values", {2.6, 1.8}}}}},
       {"objective", {{"ball_f1", 1.0}}}});
  WriteJson(start, {{"extension", {{"max_missing_frames", 2}}}});
  const fs::path out = *dir_ / "tune";
  const CommandResult r =
      RunCli("tune " + Set() + " --space " + space.string() + " --method grid --cache " + Cache() +
             " --tracker-options " + start.string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json best = ReadJson(out / "best_options.json");
  EXPECT_EQ(best["gbcv"]["confidence_threshold"], 1.8);
  EXPECT_EQ(best["extension"]["max_missing_frames"], 2);
  std::ifstream trials(out / "trials.jsonl");
  std::string line;
  int n = 0;
  while (std::getline(trials, line)) {
    const nlohmann::json t = nlohmann::json::parse(line);
    const double confidence = t["options"]["gbcv"]["confidence_threshold"];
    if (confidence > 2) {
      EXPECT_EQ(t["metrics"]["ball_f1"], 0.0) << line;
    } else {
      EXPECT_GT(t["metrics"]["ball_f1"], 0.5) << line;
    }
    ++n;
  }
  EXPECT_EQ(n, 2);
}

}  // namespace
