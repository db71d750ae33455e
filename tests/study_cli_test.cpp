// `legotracker study plane` through the command line: a small run writes its
// outputs and gives the same numbers with 1 and 2 threads; a bad spec exits 2
// naming the file and the field, and leaves no output.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using lego::test::CommandResult;
using lego::test::FreshDir;
using lego::test::ReadBytes;
using lego::test::ReadJson;
using lego::test::RunCli;

TEST(StudyCli, PlaneWritesItsOutputsIndependentlyOfThreads) {
  const fs::path dir = FreshDir("study_plane");
  const CommandResult one =
      RunCli("-q study plane --plays 6 --seed 3 -j 1 --out " + (dir / "j1").string());
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const CommandResult two =
      RunCli("-q study plane --plays 6 --seed 3 -j 2 --out " + (dir / "j2").string());
  ASSERT_EQ(two.exit_code, 0) << two.output;
  for (const char* name : {"study.json", "plane_study.csv", "spec.json"}) {
    EXPECT_TRUE(fs::exists(dir / "j1" / name)) << name;
  }
  EXPECT_EQ(ReadBytes(dir / "j1" / "plane_study.csv"), ReadBytes(dir / "j2" / "plane_study.csv"));
  nlohmann::json a = ReadJson(dir / "j1" / "study.json");
  nlohmann::json b = ReadJson(dir / "j2" / "study.json");
  EXPECT_EQ(a["format"], "legotracker.plane_study/1");
  EXPECT_EQ(a["plays"], 6);
  a.erase("seconds");
  b.erase("seconds");
  EXPECT_EQ(a, b);
  EXPECT_NE(one.output.find("high_side_30fps"), std::string::npos) << one.output;
  fs::remove_all(dir);
}

TEST(StudyCli, BadSpecExitsTwoNamingFileAndFieldAndWritesNothing) {
  const fs::path dir = FreshDir("study_plane_bad");
  const fs::path spec = dir / "spec.json";
  std::ofstream(spec) << R"({"format": "legotracker.plane_study_spec/1",
    "configs": [{"name": "a", "position_m": [-30, 9, 12], "look_at_m": [0, 9, 1], "fps": -30}]})";
  const fs::path out = dir / "out";
  const CommandResult r = RunCli("study plane --spec " + spec.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(spec.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/configs/0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fps"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

}  // namespace
