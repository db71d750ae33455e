// End-to-end tests through the legotracker command line: the verbs a user
// runs, their exit codes, their files, and what they must never leave behind.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli_test_support.h"
#include "tracker/core/units.h"
#include "tracker/core/video_reader.h"

namespace {

namespace fs = std::filesystem;
using lego::test::CommandResult;
using lego::test::CountFiles;
using lego::test::FreshDir;
using lego::test::ReadBytes;
using lego::test::ReadJson;
using lego::test::RunCli;

const std::string kTinyScene = std::string(LEGO_SOURCE_DIR) + "/tests/data/tiny_scene.json";
const std::string kDefaultScene = std::string(LEGO_SOURCE_DIR) + "/scenes/default.json";

// Renders, tracks and scores the tiny scene once for every test below.
class TinySceneRun : public lego::test::CliRunOnce<TinySceneRun> {
 public:
  static constexpr const char* kDirName = "tiny_run";
  static std::string Command(const std::string& out) {
    return "run " + kTinyScene + " --out " + out;
  }
};

TEST_F(TinySceneRun, SucceedsAndWritesEveryOutput) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  for (const char* f :
       {"side.mp4", "diag.mp4", "truth.json", "cameras.json", "track.json", "scores.json"}) {
    EXPECT_TRUE(fs::is_regular_file(*dir_ / f)) << f;
  }
  // No staging leftovers.
  for (const auto& e : fs::directory_iterator(*dir_)) {
    EXPECT_EQ(e.path().filename().string().rfind(".staging", 0), std::string::npos);
  }
  // The table and the per-stage timings are printed.
  EXPECT_NE(result_->output.find("F1"), std::string::npos);
  EXPECT_NE(result_->output.find("ms/frame"), std::string::npos);
}

TEST_F(TinySceneRun, TrackAgreesWithTruth) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  const nlohmann::json scores = ReadJson(*dir_ / "scores.json");
  EXPECT_EQ(scores["format"], "legotracker.scores/1");
  // The side block sees the last 5 m of the flight crossing the image.
  const nlohmann::json& side = scores["blocks"][0];
  ASSERT_EQ(side["name"], "side");
  EXPECT_GE(side["ball"]["f1"].get<double>(), 0.9);
  EXPECT_EQ(side["ball"]["false_positives_invisible"].get<int>(), 0);
  // Two blocks give a 3D fit; the truth's release speed is the flight's
  // initial speed (94.2 mph in the scene file).
  EXPECT_NEAR(scores["truth_release_speed_mph"].get<double>(), 94.2, 1e-6);
  ASSERT_FALSE(scores["multi_block"]["release_speed_mph"].is_null());
  EXPECT_LE(std::abs(scores["multi_block"]["release_speed_error_mph"].get<double>()), 1.5);
  for (const auto& b : scores["blocks"]) {
    ASSERT_FALSE(b["release_frame_error"].is_null()) << b["name"];
    EXPECT_LE(std::abs(b["release_frame_error"].get<int>()), 2) << b["name"];
  }
  // A plane speed the track calls ok lies in the plausible range of its own
  // options (it is evaluated at the block's single-camera release).
  const nlohmann::json track = ReadJson(*dir_ / "track.json");
  const double min_mph = track["options"]["plane"]["min_speed_mph"].get<double>();
  const double max_mph = track["options"]["plane"]["max_speed_mph"].get<double>();
  for (const auto& b : track["blocks"]) {
    const nlohmann::json& plane = b["plane_speed"];
    if (!plane["ok"].get<bool>()) continue;
    EXPECT_GE(plane["release_speed_mph"].get<double>(), min_mph) << b["name"];
    EXPECT_LE(plane["release_speed_mph"].get<double>(), max_mph) << b["name"];
  }
}

TEST_F(TinySceneRun, SeparateVerbsGiveTheSameScores) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  const fs::path dir = FreshDir("tiny_verbs");
  // The tracker options the run verb took from the scene, and the air
  // density it took from the scene's weather.
  const nlohmann::json scene = ReadJson(kTinyScene);
  nlohmann::json options = scene["tracker_options"];
  options["physical_fit"]["air_density_kg_m3"] =
      ReadJson(*dir_ / "track.json")["options"]["physical_fit"]["air_density_kg_m3"];
  std::ofstream(dir / "options.json") << options.dump();
  const CommandResult track =
      RunCli("track " + (*dir_ / "side.mp4").string() + " " + (*dir_ / "diag.mp4").string() +
             " --cameras " + (*dir_ / "cameras.json").string() + " --options " +
             (dir / "options.json").string() + " --out " + (dir / "track.json").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const CommandResult score =
      RunCli("score --truth " + (*dir_ / "truth.json").string() + " --track " +
             (dir / "track.json").string() + " --out " + (dir / "scores.json").string());
  ASSERT_EQ(score.exit_code, 0) << score.output;
  // Timings stay in track.json: the two score files are the same bytes.
  EXPECT_EQ(ReadBytes(*dir_ / "scores.json"), ReadBytes(dir / "scores.json"));
  fs::remove_all(dir);
}

TEST_F(TinySceneRun, PitchesCsvBesideTheTrackLoadsInPandasWithStatcastColumns) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  const fs::path csv = *dir_ / "pitches.csv";
  ASSERT_TRUE(fs::is_regular_file(csv));
  // pandas reads it with no mapping: Statcast's names, floats, one pitch whose
  // vy0 is the track's own Statcast value. (The tiny scene's blocks first see
  // the ball metres after the release, so its release columns are empty.)
  const nlohmann::json track = ReadJson(*dir_ / "track.json");
  const double vy0 = track["multi_block"]["statcast"]["vy0"].get<double>();
  const std::string script = fmt::format(
      "import pandas; d = pandas.read_csv('{}'); "
      "cols = ['release_speed', 'release_pos_x', 'release_pos_z', 'release_extension', 'plate_x', "
      "'plate_z', 'pfx_x', 'pfx_z', 'vx0', 'vy0', 'vz0', 'ax', 'ay', 'az', "
      "'spin_rate_transverse', 'spin_axis']; "
      "assert all(c in d.columns and c + '_sd' in d.columns for c in cols), list(d.columns); "
      "assert len(d) == 1 and d['release_speed'].dtype.kind == 'f'; "
      "assert abs(d['vy0'][0] - ({:.17g})) < 1e-9 and d['vy0'][0] < 0; "
      "assert d['release_extension'].isna().all()",
      csv.string(), vy0);
  EXPECT_EQ(std::system(("/usr/bin/python3 -c \"" + script + "\"").c_str()), 0)
      << "pandas could not read " << csv << " (run scripts/setup for python3-pandas)";
}

TEST_F(TinySceneRun, AClockMovedByAFractionOfFramesIsEstimatedBack) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  // The diag block's clock in cameras.json moved by +1.3 frames: with
  // --estimate-clock-offsets the fit must put it back (correction -1.3
  // frames) and still give the scene's speed.
  const fs::path dir = FreshDir("tiny_clock");
  nlohmann::json cameras = ReadJson(*dir_ / "cameras.json");
  double fps = 0;
  for (auto& b : cameras["blocks"]) {
    if (b["name"] != "diag") continue;
    fps = b["fps"].get<double>();
    b["clock_offset_s"] = b["clock_offset_s"].get<double>() + 1.3 / fps;
  }
  ASSERT_GT(fps, 0);
  std::ofstream(dir / "cameras.json") << cameras.dump();
  const nlohmann::json scene = ReadJson(kTinyScene);
  std::ofstream(dir / "options.json") << scene["tracker_options"].dump();
  const CommandResult r =
      RunCli("track " + (*dir_ / "side.mp4").string() + " " + (*dir_ / "diag.mp4").string() +
             " --cameras " + (dir / "cameras.json").string() + " --options " +
             (dir / "options.json").string() + " --estimate-clock-offsets --out " +
             (dir / "track.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json moved = ReadJson(dir / "track.json")["multi_block"];
  ASSERT_TRUE(moved["ok"].get<bool>()) << moved["reason"];
  EXPECT_EQ(moved["clock_reference"], "side");
  bool found = false;
  for (const auto& c : moved["clocks"]) {
    if (c["block"] != "diag") continue;
    found = true;
    EXPECT_TRUE(c["estimated"].get<bool>());
    EXPECT_NEAR(c["correction_s"].get<double>() * fps, -1.3, 0.1);
  }
  EXPECT_TRUE(found);
  // The scene's release speed (94.2 mph), within the synchronised run's bound.
  EXPECT_NEAR(moved["release_speed_mph"].get<double>(), 94.2, 1.5);
  EXPECT_TRUE(fs::is_regular_file(dir / "pitches.csv"));
  fs::remove_all(dir);
}

TEST(CliBadInput, BrokenSceneExitsTwoNamingThePathAndWritesNothing) {
  const fs::path dir = FreshDir("broken_scene");
  nlohmann::json scene = ReadJson(kTinyScene);
  scene["blocks"][1]["fps"] = -120;
  const fs::path scene_file = dir / "scene.json";
  std::ofstream(scene_file) << scene.dump();
  const fs::path out = dir / "out";
  const CommandResult r = RunCli("run " + scene_file.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/blocks/1/fps"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expected"), std::string::npos) << r.output;
  EXPECT_EQ(CountFiles(out), 0u);

  scene = ReadJson(kTinyScene);
  scene["pitch"].erase("plate_target_m");
  std::ofstream(scene_file) << scene.dump();
  const CommandResult missing = RunCli("render " + scene_file.string() + " --out " + out.string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("/pitch/plate_target_m"), std::string::npos) << missing.output;
  EXPECT_EQ(CountFiles(out), 0u);

  std::ofstream(scene_file) << "{\"format\": \"legotracker.scene/1\", \"duration_s\": NaN}";
  const CommandResult nan = RunCli("render " + scene_file.string() + " --out " + out.string());
  EXPECT_EQ(nan.exit_code, 2);
  EXPECT_NE(nan.output.find("duration_s"), std::string::npos) << nan.output;
  EXPECT_NE(nan.output.find("finite number"), std::string::npos) << nan.output;
  EXPECT_EQ(CountFiles(out), 0u);
  fs::remove_all(dir);
}

TEST_F(TinySceneRun, EvaluateAggregatesRunFolders) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  // The same run twice: as a run folder and as a folder of run folders.
  const fs::path runs = FreshDir("evaluate_runs");
  fs::create_directories(runs / "a");
  // A second play with the same scores: evaluate counts each play_id once,
  // so the copy is named as another play.
  nlohmann::json copy = ReadJson(*dir_ / "scores.json");
  copy["play_id"] = "second-play";
  std::ofstream(runs / "a" / "scores.json") << copy.dump();
  const fs::path summary = runs / "summary.json";
  const CommandResult r =
      RunCli("evaluate " + dir_->string() + " " + runs.string() + " --out " + summary.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("release_frame"), std::string::npos) << r.output;
  const nlohmann::json scores = ReadJson(*dir_ / "scores.json");
  const nlohmann::json sum = ReadJson(summary);
  EXPECT_EQ(sum["format"], "legotracker.score_summary/1");
  ASSERT_EQ(sum["blocks"].size(), scores["blocks"].size());
  for (size_t i = 0; i < scores["blocks"].size(); ++i) {
    const nlohmann::json& b = scores["blocks"][i];
    const nlohmann::json& s = sum["blocks"][i];
    EXPECT_EQ(s["name"], b["name"]);
    EXPECT_EQ(s["plays"], 2);
    // Oracle: the play's own release error, counted twice.
    const nlohmann::json& release = s["events"]["release_frame"];
    EXPECT_EQ(release["plays_with_truth"], 2);
    const bool within =
        !b["release_frame_error"].is_null() && std::abs(b["release_frame_error"].get<int>()) <= 1;
    EXPECT_EQ(release["within"], within ? 2 : 0);
    EXPECT_EQ(s["counts"]["ball_true_positives_per_positive"]["count"],
              2 * b["ball"]["true_positives"].get<int>());
  }
  EXPECT_EQ(RunCli("evaluate " + dir_->string() + " --tolerance first_step=3").exit_code, 2);
  EXPECT_EQ(RunCli("evaluate " + (runs / "missing").string()).exit_code, 2);
  fs::remove_all(runs);
}

TEST_F(TinySceneRun, MissingVideoAndMismatchedCamerasExitTwo) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  const fs::path dir = FreshDir("bad_track");
  const fs::path out = dir / "track.json";
  const CommandResult missing =
      RunCli("track " + (dir / "nowhere.mp4").string() + " --out " + out.string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("nowhere.mp4"), std::string::npos) << missing.output;
  EXPECT_FALSE(fs::exists(out));

  // A calibration whose block is larger than the video.
  nlohmann::json cameras = ReadJson(*dir_ / "cameras.json");
  cameras["blocks"][0]["width_px"] = 640;
  std::ofstream(dir / "cameras.json") << cameras.dump();
  const CommandResult mismatch = RunCli("track " + (*dir_ / "side.mp4").string() + " --cameras " +
                                        (dir / "cameras.json").string() + " --out " + out.string());
  EXPECT_EQ(mismatch.exit_code, 2);
  EXPECT_NE(mismatch.output.find("640"), std::string::npos) << mismatch.output;
  EXPECT_FALSE(fs::exists(out));

  // A video whose file stem names no block.
  fs::copy_file(*dir_ / "side.mp4", dir / "left.mp4");
  const CommandResult unknown =
      RunCli("track " + (dir / "left.mp4").string() + " --cameras " +
             (*dir_ / "cameras.json").string() + " --out " + out.string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("\"left\""), std::string::npos) << unknown.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST(CliDeterminism, DefaultSceneRendersToTheSameBytesWithOneAndTwoThreads) {
  // The default play, cut to its first 0.6 s (the pitcher starts moving at
  // 0.2 s) and its blocks to 480x270 (the same views), so the test stays
  // short while people, bat and glove are drawn.
  nlohmann::json scene;
  std::ifstream(kDefaultScene) >> scene;
  scene["duration_s"] = 0.6;
  for (nlohmann::json& block : scene["blocks"]) {
    block["width_px"] = 480;
    block["height_px"] = 270;
  }
  const fs::path scene_dir = FreshDir("det_scene");
  const std::string scene_file = (scene_dir / "default_short.json").string();
  std::ofstream(scene_file) << scene.dump(1);
  const fs::path a = FreshDir("det_a"), b = FreshDir("det_b");
  const CommandResult ra = RunCli("render " + scene_file + " --out " + a.string() + " -j 1");
  const CommandResult rb = RunCli("render " + scene_file + " --out " + b.string() + " -j 2");
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  ASSERT_EQ(rb.exit_code, 0) << rb.output;
  size_t compared = 0;
  for (const auto& e : fs::directory_iterator(a)) {
    const fs::path other = b / e.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_TRUE(ReadBytes(e.path()) == ReadBytes(other)) << e.path().filename();
    ++compared;
  }
  // Two videos, truth.json, cameras.json, and per block the simulated
  // detectors' two files and the start hint.
  EXPECT_EQ(compared, 10u);
  fs::remove_all(a);
  fs::remove_all(b);
  fs::remove_all(scene_dir);
}

// Every camera and sensor effect on, aux EXRs and PNG frames: the same bytes
// with one and two threads for every file, the MP4s included (one block
// lossless, the other lossy: x264 runs on one thread either way), and
// cameras.json holds the perturbed calibration while truth keeps its own.
TEST(CliDeterminism, AllEffectsAndAuxGiveTheSameBytesWithOneAndTwoThreads) {
  nlohmann::json scene;
  std::ifstream(kTinyScene) >> scene;
  scene["duration_s"] = 0.15;
  scene["render"]["png_frames"] = true;
  scene["blocks"][0]["rolling_shutter_s"] = 0.004;
  scene["blocks"][0]["effects"] = nlohmann::json::parse(R"({
      "jitter": {"std_deg": [0.1, 0.1, 0.05], "correlation_time_s": 0.05},
      "noise": {"full_well_e": 4000, "read_noise_e": 4},
      "white_balance": [1.1, 1.0, 0.9], "gamma": 2.2, "crf": 0})");
  scene["blocks"][0]["calibration_error"] = nlohmann::json::parse(
      R"({"focal_px": 4, "principal_point_px": 2, "rotation_deg": 0.1, "translation_m": 0.05})");
  const fs::path scene_dir = FreshDir("fx_scene");
  const std::string scene_file = (scene_dir / "effects.json").string();
  std::ofstream(scene_file) << scene.dump(1);
  const fs::path a = FreshDir("fx_a"), b = FreshDir("fx_b");
  const CommandResult ra = RunCli("render " + scene_file + " --aux --out " + a.string() + " -j 1");
  const CommandResult rb = RunCli("render " + scene_file + " --aux --out " + b.string() + " -j 2");
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  ASSERT_EQ(rb.exit_code, 0) << rb.output;
  size_t compared = 0, exr = 0;
  for (auto it = fs::recursive_directory_iterator(a); it != fs::recursive_directory_iterator();
       ++it) {
    if (!it->is_regular_file()) continue;
    const fs::path rel = fs::relative(it->path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_TRUE(ReadBytes(it->path()) == ReadBytes(b / rel)) << rel;
    ++compared;
    if (rel.extension() == ".exr") ++exr;
  }
  EXPECT_GT(exr, 6u);
  EXPECT_GT(compared, 2 * exr);
  // "side" is lossless (crf 0): its MP4 decodes to exactly the PNG frames.
  lego::VideoInfo info;
  const std::vector<cv::Mat> side = lego::ReadVideoBgr((a / "side.mp4").string(), &info);
  ASSERT_GT(side.size(), 2u);
  for (size_t i = 0; i < side.size(); ++i) {
    char name[64];
    std::snprintf(name, sizeof(name), "side/frame_%06zu.png", i);
    const cv::Mat png = cv::imread((a / name).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(png.empty()) << name;
    EXPECT_EQ(cv::norm(side[i], png, cv::NORM_INF), 0.0) << name;
  }
  // The "side" block's calibration is off; "diag" has none.
  const nlohmann::json cams = ReadJson(a / "cameras.json");
  const double fx_side = cams["blocks"][0]["K"][0][0], cx_side = cams["blocks"][0]["K"][0][2];
  EXPECT_NE(cx_side, 159.5);
  EXPECT_NEAR(fx_side, 160.0 / std::tan(30.0 * lego::kPi / 180.0), 30.0);
  EXPECT_NE(fx_side, 160.0 / std::tan(30.0 * lego::kPi / 180.0));
  EXPECT_DOUBLE_EQ(static_cast<double>(cams["blocks"][1]["K"][0][2]), 159.5);
  fs::remove_all(a);
  fs::remove_all(b);
  fs::remove_all(scene_dir);
}

// The synopses docs/cli.md gives for each verb: the "legotracker VERB ..."
// lines (with their indented continuation lines) of the code blocks under the
// "## VERB" heading.
std::map<std::string, std::vector<std::string>> DocumentedSynopses() {
  std::ifstream in(std::string(LEGO_SOURCE_DIR) + "/docs/cli.md");
  std::map<std::string, std::vector<std::string>> out;
  std::string line, section;
  bool in_code = false, continues = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      in_code = !in_code;
      continues = false;
      continue;
    }
    if (!in_code) {
      if (line.rfind("## ", 0) == 0) section = line.substr(3);
      continue;
    }
    const std::string prefix = "legotracker " + section + " ";
    if (!section.empty() && line.rfind(prefix, 0) == 0) {
      out[section].push_back(line.substr(prefix.size()));
      continues = true;
    } else if (continues && !line.empty() && line[0] == ' ') {
      out[section].back() += line;
    } else {
      continues = false;
    }
  }
  return out;
}

// The options (-x, --name) of a synopsis, each with whether it stands outside
// every [...] (required).
std::vector<std::pair<std::string, bool>> SynopsisOptions(const std::string& synopsis) {
  std::vector<std::pair<std::string, bool>> out;
  std::istringstream words(synopsis);
  std::string w;
  int depth = 0;
  while (words >> w) {
    size_t i = 0;
    for (; i < w.size() && w[i] == '['; ++i) ++depth;
    const std::string name = w.substr(i, w.find(']', i) - i);
    if (name.size() > 1 && name[0] == '-') out.emplace_back(name, depth == 0);
    depth -= static_cast<int>(std::count(w.begin(), w.end(), ']'));
  }
  return out;
}

// The option lines of a --help ("  -o,--out TEXT REQUIRED  Output directory"),
// keyed by each of the option's names.
std::map<std::string, std::string> HelpOptionLines(const std::string& help) {
  std::map<std::string, std::string> out;
  std::istringstream lines(help);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("  -", 0) != 0) continue;
    std::istringstream first(line);
    std::string names, name;
    first >> names;
    std::istringstream split(names);
    while (std::getline(split, name, ',')) out[name] = line;
  }
  return out;
}

TEST(CliHelp, EveryVerbExplainsItself) {
  // The verbs eval/cli/main.cpp registers, listed by hand: the top-level help
  // must list exactly these, so a verb added or dropped fails here.
  const std::vector<std::string> verbs = {
      "render",           "track", "score", "evaluate", "run",  "sample", "stats",
      "overlay",          "bench", "set",   "regress",  "tune", "ablate", "place",
      "detection-errors", "study"};
  const CommandResult top = RunCli("--help");
  ASSERT_EQ(top.exit_code, 0) << top.output;
  std::set<std::string> listed;
  {
    std::istringstream lines(top.output.substr(top.output.find("Subcommands:")));
    std::string line;
    std::getline(lines, line);
    while (std::getline(lines, line)) {
      if (line.size() > 2 && line.rfind("  ", 0) == 0 && line[2] != ' ') {
        listed.insert(line.substr(2, line.find(' ', 2) - 2));
      }
    }
  }
  EXPECT_EQ(listed, std::set<std::string>(verbs.begin(), verbs.end())) << top.output;

  // Each verb's --help is held against its synopsis in docs/cli.md: every
  // documented option is offered, marked REQUIRED exactly when every synopsis
  // of the verb has it outside [...], and every offered option is documented.
  const auto docs = DocumentedSynopses();
  // One command ("track", or "set render" for a verb with sub-verbs) against
  // its synopses.
  auto check_command = [](const std::string& verb, const std::vector<std::string>& synopses) {
    SCOPED_TRACE(verb);
    std::map<std::string, int> unbracketed;  // option -> synopses that require it
    for (const std::string& synopsis : synopses) {
      for (const auto& [name, required] : SynopsisOptions(synopsis)) {
        unbracketed[name] += required ? 1 : 0;
      }
    }
    const CommandResult r = RunCli(verb + " --help");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const size_t usage = r.output.find("Usage: ");
    ASSERT_NE(usage, std::string::npos) << r.output;
    const std::string usage_line = r.output.substr(usage, r.output.find('\n', usage) - usage);
    EXPECT_NE(usage_line.find(" " + verb + " "), std::string::npos) << usage_line;
    const std::map<std::string, std::string> help = HelpOptionLines(r.output);
    bool has_required = false;
    for (const auto& [name, count] : unbracketed) {
      const bool required = count == static_cast<int>(synopses.size());
      has_required = has_required || required;
      const auto it = help.find(name);
      if (it == help.end()) {
        ADD_FAILURE() << name << " is documented but not in --help:\n" << r.output;
        continue;
      }
      EXPECT_EQ(it->second.find(" REQUIRED") != std::string::npos, required) << it->second;
    }
    for (const auto& [name, line] : help) {
      if (name == "-h" || name == "--help") continue;
      // An option is documented under one of its names (-o,--out as --out).
      bool documented = false;
      std::istringstream split(line.substr(2, line.find(' ', 2) - 2));
      std::string alias;
      while (std::getline(split, alias, ',')) documented = documented || unbracketed.count(alias);
      EXPECT_TRUE(documented) << line << " is not in docs/cli.md's synopsis of " << verb;
    }
    // Without its required options the verb refuses to start (exit 2, bad input).
    if (has_required) {
      const CommandResult bare = RunCli(verb);
      EXPECT_EQ(bare.exit_code, 2) << bare.output;
      EXPECT_NE(bare.output.find("required"), std::string::npos) << bare.output;
    }
  };
  for (const std::string& verb : verbs) {
    SCOPED_TRACE(verb);
    ASSERT_TRUE(docs.count(verb)) << "docs/cli.md has no synopsis of " << verb;
    // A verb with sub-verbs ("set render", "set list"): each is held against
    // the synopses that start with its name.
    const CommandResult top_help = RunCli(verb + " --help");
    std::vector<std::string> subverbs;
    if (const size_t at = top_help.output.find("Subcommands:"); at != std::string::npos) {
      std::istringstream lines(top_help.output.substr(at));
      std::string line;
      std::getline(lines, line);
      while (std::getline(lines, line)) {
        if (line.size() > 2 && line.rfind("  ", 0) == 0 && line[2] != ' ') {
          subverbs.push_back(line.substr(2, line.find(' ', 2) - 2));
        }
      }
    }
    if (subverbs.empty()) {
      check_command(verb, docs.at(verb));
      continue;
    }
    for (const std::string& sub : subverbs) {
      std::vector<std::string> synopses;
      for (const std::string& s : docs.at(verb)) {
        if (s.rfind(sub + " ", 0) == 0) synopses.push_back(s.substr(sub.size() + 1));
      }
      EXPECT_FALSE(synopses.empty()) << "docs/cli.md has no synopsis of " << verb << " " << sub;
      check_command(verb + " " + sub, synopses);
    }
  }
  EXPECT_EQ(RunCli("no-such-verb").exit_code, 2);
}

}  // namespace

namespace lego {
namespace {

using namespace ::lego::test;

const std::string kTinyPlayScene =
    std::string(LEGO_SOURCE_DIR) + "/tests/data/tiny_play_scene.json";

// Renders the tiny play once: one 320x180 block at 30 fps, 2 s, with people.
class TinyPlayRender : public lego::test::CliRunOnce<TinyPlayRender> {
 public:
  static constexpr const char* kDirName = "tiny_play";
  static std::string Command(const std::string& out) {
    return "render " + kTinyPlayScene + " --out " + out;
  }
};

TEST_F(TinyPlayRender, WritesSimulatedDetectorsAndHintsThatTrackReadsBesideTheVideo) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  for (const char* f : {"cam.openpose.json", "cam.detections.json", "cam.hint.json"}) {
    ASSERT_TRUE(fs::is_regular_file(*dir_ / f)) << f;
  }
  const nlohmann::json poses = ReadJson(*dir_ / "cam.openpose.json");
  EXPECT_EQ(poses["format"], "legotracker.openpose/1");
  EXPECT_EQ(poses["frames"].size(), 60u);  // 2 s at 30 fps
  const nlohmann::json hint = ReadJson(*dir_ / "cam.hint.json");
  EXPECT_TRUE(hint.contains("pitcher") && hint.contains("batter")) << hint.dump();

  // Uncalibrated: no cameras.json, the side files are found by name.
  const fs::path track = *dir_ / "track.json";
  const CommandResult r =
      RunCli("track " + (*dir_ / "cam.mp4").string() + " --out " + track.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("players: localization"), std::string::npos) << r.output;
  const nlohmann::json t = ReadJson(track);
  const nlohmann::json& play = t["blocks"][0]["play"];
  // The pitcher and batter are in view all along: localization finds them in
  // most frames (the simulated estimator misses some joints, never whole people).
  EXPECT_GT(play["players"]["pitcher"]["found_frames"].get<int>(), 40);
  EXPECT_GT(play["players"]["batter"]["found_frames"].get<int>(), 40);
  // Scoring against truth gives the per-module lines.
  const CommandResult s = RunCli("score --truth " + (*dir_ / "truth.json").string() + " --track " +
                                 track.string() + " --out " + (*dir_ / "scores.json").string());
  ASSERT_EQ(s.exit_code, 0) << s.output;
  EXPECT_NE(s.output.find("right person"), std::string::npos) << s.output;
}

TEST_F(TinyPlayRender, RealFootageLayoutsWithoutCameraFile) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  // Footage the simulator did not make: the clip re-encoded at 1.5x the size
  // by FFmpeg, its poses rewritten as a folder of real OpenPose per-frame
  // files (BODY_25 layout, coordinates scaled), the hint scaled likewise.
  const fs::path dir = FreshDir("real_footage");
  const fs::path clip = dir / "clip.mp4";
  const std::string ffmpeg = "ffmpeg -loglevel error -y -i " + (*dir_ / "cam.mp4").string() +
                             " -vf scale=480:270 -c:v libx264 -pix_fmt yuv420p " + clip.string();
  ASSERT_EQ(std::system(ffmpeg.c_str()), 0);
  const nlohmann::json poses = ReadJson(*dir_ / "cam.openpose.json");
  const fs::path folder = dir / "openpose";
  fs::create_directories(folder);
  // COCO-18 index of each BODY_25 keypoint 0..18 (8 = mid-hip has none).
  const int coco_of_body25[19] = {0, 1, 2, 3, 4, 5, 6, 7, -1, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17};
  for (const auto& frame : poses["frames"]) {
    nlohmann::json people = nlohmann::json::array();
    for (const auto& person : frame["people"]) {
      const auto& k = person["pose_keypoints_2d"];
      std::vector<double> body25(75, 0.0);
      for (int b = 0; b < 19; ++b) {
        const int c = coco_of_body25[b];
        if (c < 0) continue;
        body25[3 * b] = 1.5 * k[3 * c].get<double>();
        body25[3 * b + 1] = 1.5 * k[3 * c + 1].get<double>();
        body25[3 * b + 2] = k[3 * c + 2].get<double>();
      }
      people.push_back({{"person_id", {-1}}, {"pose_keypoints_2d", body25}});
    }
    char name[64];
    std::snprintf(name, sizeof(name), "clip_%012d_keypoints.json", frame["frame"].get<int>());
    std::ofstream(folder / name) << nlohmann::json{{"version", 1.3}, {"people", people}}.dump();
  }
  nlohmann::json hint = ReadJson(*dir_ / "cam.hint.json");
  for (const char* role : {"pitcher", "batter"}) {
    for (const char* side : {"left", "top", "right", "bottom"}) {
      hint[role][side] = 1.5 * hint[role][side].get<double>();
    }
  }
  // A hint written for this footage, not render's for block "cam": without
  // render's block and play identity (track refuses a side file naming
  // another block than its video).
  hint.erase("block");
  hint.erase("play_id");
  std::ofstream(dir / "hint.json") << hint.dump();

  const fs::path track = dir / "track.json";
  const CommandResult r =
      RunCli("track " + clip.string() + " --openpose " + folder.string() + " --hint " +
             (dir / "hint.json").string() + " --out " + track.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json t = ReadJson(track);
  const nlohmann::json& b = t["blocks"][0];
  EXPECT_EQ(b["width_px"], 480);
  EXPECT_FALSE(b["has_camera"].get<bool>());
  EXPECT_GT(b["play"]["players"]["pitcher"]["found_frames"].get<int>(), 40);
  EXPECT_GT(b["play"]["players"]["batter"]["found_frames"].get<int>(), 40);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lego

namespace lego {
namespace {

// --tracker-profile paper: the dumped options are the paper profile's (the
// authors' online GBCV, no camera-aware derivation), an option file still
// applies over it, and an unknown profile is bad input naming the flag.
TEST(CliProfiles, TrackDumpsThePaperProfileAndOptionsStillApplyOverIt) {
  const std::string video = "/nonexistent/high_home.mp4";  // --dump-options alone reads no video
  const CommandResult paper = RunCli("track " + video + " --dump-options --tracker-profile paper");
  ASSERT_EQ(paper.exit_code, 0) << paper.output;
  const nlohmann::json dumped = nlohmann::json::parse(paper.output.substr(paper.output.find('[')));
  const nlohmann::json& o = dumped.at(0).at("options");
  EXPECT_EQ(o.at("profile"), "paper");
  EXPECT_EQ(o.at("gbcv").at("method"), "online");
  EXPECT_EQ(o.at("joint_filter").at("cutoff_hz"), 1.5);
  EXPECT_EQ(o.at("view_defaults").at("enabled"), false);

  const fs::path dir = FreshDir("cli_profiles");
  const std::string options = (dir / "o.json").string();
  std::ofstream(options) << R"({"gbcv": {"confidence_threshold": 1.7}})";
  const CommandResult over =
      RunCli("track " + video + " --dump-options --tracker-profile paper --options " + options);
  ASSERT_EQ(over.exit_code, 0) << over.output;
  const nlohmann::json o2 =
      nlohmann::json::parse(over.output.substr(over.output.find('['))).at(0).at("options");
  EXPECT_EQ(o2.at("gbcv").at("method"), "online");
  EXPECT_EQ(o2.at("gbcv").at("confidence_threshold"), 1.7);

  const CommandResult bad = RunCli("track " + video + " --dump-options --tracker-profile papr");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--tracker-profile"), std::string::npos) << bad.output;
  // Without --dump-options, --out is required.
  const CommandResult no_out = RunCli("track " + video);
  EXPECT_EQ(no_out.exit_code, 2) << no_out.output;
  EXPECT_NE(no_out.output.find("--out"), std::string::npos) << no_out.output;
}

}  // namespace
}  // namespace lego
