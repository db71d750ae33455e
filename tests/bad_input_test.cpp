// Bad and odd input through the command line, as a new user gives it: each
// case must exit 2 with a message naming the file and the JSON path (or the
// flag), write nothing outside its --out, and leave no finished-looking
// output. The cases are data (a name, what to break, what the message must
// say); the rendered play they break is made once.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <set>
#include <thread>

#include "tests/support/cli_test_support.h"

namespace lego {
namespace {

using namespace ::lego::test;
using nlohmann::json;

const std::string kSource = LEGO_SOURCE_DIR;
const std::string kTinyScene = kSource + "/tests/data/tiny_scene.json";
const std::string kTinyPlayScene = kSource + "/tests/data/tiny_play_scene.json";

void WriteText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}
void WriteJson(const fs::path& p, const json& doc) { WriteText(p, doc.dump(1)); }

// Every regular file under `dir`, relative.
std::set<std::string> FilesUnder(const fs::path& dir) {
  std::set<std::string> out;
  if (!fs::exists(dir)) return out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->is_regular_file()) out.insert(fs::relative(it->path(), dir).string());
  }
  return out;
}

// One case: a sandbox folder holds its inputs; `args` may use {in} (the
// sandbox) and {out} (the --out inside it, which must stay empty).
struct BadInputCase {
  std::string name;
  std::function<void(const fs::path& in)> make_inputs;
  std::string args;
  std::vector<std::string> message_has;  // substrings; {in} is replaced
};

std::string Expand(std::string s, const fs::path& in) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{in}", in.string()},
                                   {"{out}", (in / "out").string()}}) {
    for (size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size())) {
      s.replace(at, key.size(), value);
    }
  }
  return s;
}

// Runs a case; every check is an EXPECT so one run reports all that fail.
void ExpectRefused(const BadInputCase& c) {
  SCOPED_TRACE(c.name);
  // The sandbox sits in its own parent so files written beside it are seen.
  const fs::path parent = FreshDir("bad_" + c.name);
  const fs::path in = parent / "in";
  fs::create_directories(in);
  if (c.make_inputs) c.make_inputs(in);
  const std::set<std::string> before = FilesUnder(parent);
  const CommandResult r = RunCli(Expand(c.args, in));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("legotracker: error: "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  for (const std::string& part : c.message_has) {
    EXPECT_NE(r.output.find(Expand(part, in)), std::string::npos)
        << "message lacks \"" << Expand(part, in) << "\":\n"
        << r.output;
  }
  // Nothing new anywhere: not in --out, not beside it, not a staging folder.
  EXPECT_EQ(FilesUnder(parent), before) << r.output;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(parent, ec);
       it != fs::recursive_directory_iterator(); ++it) {
    EXPECT_EQ(it->path().filename().string().rfind(".staging-", 0), std::string::npos)
        << it->path();
  }
  fs::remove_all(parent);
}

json TinyScene() {
  std::ifstream in(kTinyScene);
  return json::parse(in);
}

// A case that renders the tiny scene after `edit`, naming `path` in the error.
BadInputCase SceneCase(const std::string& name, std::function<void(json&)> edit,
                       std::vector<std::string> message_has, const std::string& verb = "render") {
  BadInputCase c;
  c.name = name;
  c.make_inputs = [edit](const fs::path& in) {
    json scene = TinyScene();
    edit(scene);
    WriteJson(in / "scene.json", scene);
  };
  c.args = verb + " {in}/scene.json --out {out}";
  message_has.insert(message_has.begin(), "{in}/scene.json");
  c.message_has = message_has;
  return c;
}

std::string Nested(const std::string& open, const std::string& close, int depth,
                   const std::string& inner = "1") {
  std::string s;
  s.reserve(depth * (open.size() + close.size()) + inner.size());
  for (int i = 0; i < depth; ++i) s += open;
  s += inner;
  for (int i = 0; i < depth; ++i) s += close;
  return s;
}

// A raw scene text case (not valid as JSON object edits can express).
BadInputCase RawSceneCase(const std::string& name, const std::string& text,
                          std::vector<std::string> message_has) {
  BadInputCase c;
  c.name = name;
  c.make_inputs = [text](const fs::path& in) { WriteText(in / "scene.json", text); };
  c.args = "render {in}/scene.json --out {out}";
  message_has.insert(message_has.begin(), "{in}/scene.json");
  c.message_has = message_has;
  return c;
}

std::vector<BadInputCase> SceneCases() {
  std::vector<BadInputCase> cases;
  auto name = [](const std::string& n) { return [n](json& s) { s["blocks"][0]["name"] = n; }; };
  // Output paths: a block name becomes file names.
  cases.push_back(SceneCase("name_parent", name("../escape"), {"/blocks/0/name", "[A-Za-z0-9"}));
  cases.push_back(SceneCase("name_absolute", name("/tmp/abs_escape"), {"/blocks/0/name"}));
  cases.push_back(SceneCase("name_subdir", name("sub/dir"), {"/blocks/0/name"}));
  cases.push_back(SceneCase("name_dotdot", name(".."), {"/blocks/0/name"}));
  cases.push_back(SceneCase("name_empty", name(""), {"/blocks/0/name"}));
  cases.push_back(SceneCase("name_space", name("a b"), {"/blocks/0/name"}));
  cases.push_back(SceneCase("name_too_long", name(std::string(65, 'a')), {"/blocks/0/name", "64"}));
  cases.push_back(SceneCase("name_dup",
                            [](json& s) { s["blocks"][1]["name"] = s["blocks"][0]["name"]; },
                            {"/blocks/1/name", "unique"}));
  // Nesting: bounded at parse time, before anything recurses.
  cases.push_back(RawSceneCase("nested_top", Nested("[", "]", 100000), {"nested deeper than 256"}));
  cases.push_back(RawSceneCase("nested_objects", Nested("{\"a\":", "}", 100000),
                               {"/a/a/a", "nested deeper than 256"}));
  {
    json scene = TinyScene();
    std::string text = scene.dump();
    const std::string key = "\"type\":\"FF\"";
    text.replace(text.find(key), key.size(),
                 "\"type\":" + Nested("{\"choice\":[", "]}", 50000, "\"FF\""));
    cases.push_back(
        RawSceneCase("nested_pitch_type", text, {"/pitch/type/choice/0", "nested deeper"}));
    text = scene.dump();
    text.insert(1, "\"zzz\":" + Nested("[", "]", 200000) + ",");
    cases.push_back(RawSceneCase("nested_unknown_key", text, {"/zzz/0/0", "nested deeper"}));
  }
  // Unknown keys everywhere, with the nearest known one.
  cases.push_back(SceneCase("unknown_top", [](json& s) { s["durtion_s"] = 2; },
                            {"/durtion_s", "unknown key", "did you mean \"duration_s\""}));
  cases.push_back(SceneCase("unknown_block", [](json& s) { s["blocks"][0]["widht_px"] = 320; },
                            {"/blocks/0/widht_px", "did you mean \"width_px\""}));
  cases.push_back(SceneCase("unknown_render", [](json& s) { s["render"]["time_sample"] = 4; },
                            {"/render/time_sample", "did you mean \"time_samples\""}));
  cases.push_back(SceneCase("unknown_weather", [](json& s) { s["weather"]["temperature_f"] = 70; },
                            {"/weather/temperature_f", "did you mean \"temperature_c\""}));
  cases.push_back(SceneCase("unknown_stadium", [](json& s) { s["stadium"]["wall_hieght_m"] = 3; },
                            {"/stadium/wall_hieght_m", "did you mean \"wall_height_m\""}));
  cases.push_back(SceneCase("unknown_pitch", [](json& s) { s["pitch"]["spin"] = 2000; },
                            {"/pitch/spin", "unknown key"}));
  cases.push_back(SceneCase("unknown_effects",
                            [](json& s) {
                              s["blocks"][0]["effects"] = {{"jiter", {}}};
                            },
                            {"/blocks/0/effects/jiter"}));
  cases.push_back(SceneCase("unknown_detectors",
                            [](json& s) {
                              s["detectors"] = {{"poses", {}}};
                            },
                            {"/detectors/poses"}));
  cases.push_back(SceneCase("cam_from_world_without_translation",
                            [](json& s) {
                              for (const char* key : {"position_m", "look_at_m", "roll_deg"}) {
                                s["blocks"][0].erase(key);
                              }
                              s["blocks"][0]["cam_from_world"] = {{"rotation_wxyz", {1, 0, 0, 0}}};
                            },
                            {"/blocks/0/cam_from_world/translation_m"}));
  cases.push_back(SceneCase("cam_from_world_and_look_at",
                            [](json& s) {
                              s["blocks"][0]["position_m"] = {0, -20, 10};
                              s["blocks"][0]["cam_from_world"] = {{"rotation_wxyz", {1, 0, 0, 0}},
                                                                  {"translation_m", {0, 0, 0}}};
                            },
                            {"/blocks/0/position_m", "either cam_from_world"}));
  cases.push_back(SceneCase("roll_out_of_range", [](json& s) { s["blocks"][0]["roll_deg"] = 500; },
                            {"/blocks/0/roll_deg", "[-180, 180]"}));
  // Sizes refused before any allocation.
  cases.push_back(SceneCase("width_16000",
                            [](json& s) {
                              s["blocks"][0]["width_px"] = 16000;
                              s["blocks"][0]["height_px"] = 16000;
                            },
                            {"/blocks/0/width_px", "at most 8192"}));
  cases.push_back(SceneCase("width_100000",
                            [](json& s) {
                              s["blocks"][1]["width_px"] = 100000;
                              s["blocks"][1]["height_px"] = 100000;
                            },
                            {"/blocks/1/width_px"}));
  cases.push_back(SceneCase("pixels_over_limit",
                            [](json& s) {
                              s["blocks"][0]["width_px"] = 8000;
                              s["blocks"][0]["height_px"] = 8000;
                            },
                            {"/blocks/0/width_px", "pixels per frame"}));
  cases.push_back(SceneCase("height_odd", [](json& s) { s["blocks"][0]["height_px"] = 181; },
                            {"/blocks/0/height_px", "even"}));
  // Numbers.
  cases.push_back(RawSceneCase("number_1e400",
                               "{\"format\": \"legotracker.scene/1\", \"duration_s\": 1e400}",
                               {"/duration_s", "out of range"}));
  cases.push_back(RawSceneCase("nan", "{\"format\": \"legotracker.scene/1\", \"seed\": NaN}",
                               {"/seed", "NaN/Infinity"}));
  cases.push_back(RawSceneCase("truncated_json",
                               "{\"format\": \"legotracker.scene/1\", \"blocks\": [",
                               {"/blocks", "expected valid JSON"}));
  cases.push_back(SceneCase("negative_seed", [](json& s) { s["seed"] = -3; }, {"/seed"}));
  cases.push_back(SceneCase("fps_string", [](json& s) { s["blocks"][0]["fps"] = "fast"; },
                            {"/blocks/0/fps", "expected a finite number"}));
  // `run` checks the tracker options against every block before rendering.
  cases.push_back(SceneCase(
      "run_options_nyquist",
      [](json& s) {
        for (auto& b : s["blocks"]) {
          b["fps"] = 15;
          b["shutter_s"] = 0.01;
        }
        s["tracker_options"]["joint_filter"] = {{"cutoff_hz", 10}};
      },
      {"block \"side\"", "cutoff_hz", "Nyquist"}, "run"));
  // A renamed tracker option is refused, pointing to its new key.
  cases.push_back(SceneCase(
      "run_options_renamed_key",
      [](json& s) {
        s["tracker_options"]["first_movement"] = {{"b", 1.5}};
      },
      {"(tracker_options):/first_movement/b", "renamed", "\"leg_radius_factor\""}, "run"));
  // Paths.
  {
    BadInputCase c;
    c.name = "scene_is_directory";
    c.make_inputs = [](const fs::path& in) { fs::create_directories(in / "dir.json"); };
    c.args = "render {in}/dir.json --out {out}";
    c.message_has = {"{in}/dir.json", "is a directory"};
    cases.push_back(c);
  }
  {
    BadInputCase c;
    c.name = "out_under_a_file";
    c.make_inputs = [](const fs::path& in) { WriteText(in / "file", "x"); };
    c.args = "render " + kTinyScene + " --out {in}/file/out";
    c.message_has = {"{in}/file"};
    cases.push_back(c);
  }
  {
    BadInputCase c;
    c.name = "unknown_verb";
    c.args = "rendr " + kTinyScene + " --out {out}";
    c.message_has = {"unknown verb 'rendr'", "did you mean \"render\""};
    cases.push_back(c);
  }
  return cases;
}

TEST(BadInput, ScenesAndPathsAreRefusedNamingFileAndPath) {
  for (const BadInputCase& c : SceneCases()) ExpectRefused(c);
}

// The tiny play rendered once (one 320x180 block at 30 fps, with people and
// side files, cameras.json): the cases below break a copy of one of its files.
class RenderedPlay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(FreshDir("bad_input_play"));
    const CommandResult r = RunCli("render " + kTinyPlayScene + " --out " + dir_->string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const CommandResult t =
        RunCli("track " + (*dir_ / "cam.mp4").string() + " --cameras " +
               (*dir_ / "cameras.json").string() + " --out " + (*dir_ / "track.json").string());
    ASSERT_EQ(t.exit_code, 0) << t.output;
    const CommandResult s =
        RunCli("score --truth " + (*dir_ / "truth.json").string() + " --track " +
               (*dir_ / "track.json").string() + " --out " + (*dir_ / "scores.json").string());
    ASSERT_EQ(s.exit_code, 0) << s.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }

  static json Read(const std::string& file) { return ReadJson(*dir_ / file); }

  // Copies the rendered play into `in` with `file` replaced by `edit` of it.
  static std::function<void(const fs::path&)> CopyWith(const std::string& file,
                                                       std::function<void(json&)> edit) {
    return [file, edit](const fs::path& in) {
      for (const char* f : {"cam.mp4", "cameras.json", "truth.json", "track.json", "scores.json",
                            "cam.openpose.json", "cam.detections.json", "cam.hint.json"}) {
        fs::copy_file(*dir_ / f, in / f);
      }
      if (file.empty()) return;
      json doc = Read(file);
      edit(doc);
      fs::remove(in / file);
      WriteJson(in / file, doc);
    };
  }

  // `track` of the copied play with `file` edited; the error names it.
  static BadInputCase TrackCase(const std::string& name, const std::string& file,
                                std::function<void(json&)> edit, std::vector<std::string> has,
                                const std::string& extra_args = "") {
    BadInputCase c;
    c.name = name;
    c.make_inputs = CopyWith(file, edit);
    c.args = "track {in}/cam.mp4 --cameras {in}/cameras.json --out {out}/track.json " + extra_args;
    has.insert(has.begin(), "{in}/" + file);
    c.message_has = has;
    return c;
  }

  static BadInputCase ScoreCase(const std::string& name, const std::string& file,
                                std::function<void(json&)> edit, std::vector<std::string> has) {
    BadInputCase c;
    c.name = name;
    c.make_inputs = CopyWith(file, edit);
    c.args = "score --truth {in}/truth.json --track {in}/track.json --out {out}/scores.json";
    has.insert(has.begin(), "{in}/" + file);
    c.message_has = has;
    return c;
  }

  static fs::path* dir_;
};
fs::path* RenderedPlay::dir_ = nullptr;

TEST_F(RenderedPlay, SideFilesOutsideTheirVideoAreRefused) {
  const int frames = Read("truth.json")["blocks"][0]["frame_count"].get<int>();
  ASSERT_EQ(frames, 60);  // 2 s at 30 fps
  std::vector<BadInputCase> cases;
  cases.push_back(TrackCase("pose_frame_100000", "cam.openpose.json",
                            [](json& d) { d["frames"][0]["frame"] = 100000; },
                            {"/frames/0/frame", "[0, 59]"}));
  cases.push_back(TrackCase("pose_frame_1e7", "cam.openpose.json",
                            [](json& d) { d["frames"][3]["frame"] = 10000000; },
                            {"/frames/3/frame", "60 frames"}));
  cases.push_back(TrackCase("pose_frame_negative", "cam.openpose.json",
                            [](json& d) { d["frames"][0]["frame"] = -1; }, {"/frames/0/frame"}));
  cases.push_back(TrackCase("pose_width", "cam.openpose.json", [](json& d) { d["width_px"] = 640; },
                            {"/width_px", "320x180"}));
  cases.push_back(
      TrackCase("pose_fps", "cam.openpose.json", [](json& d) { d["fps"] = 60; }, {"/fps", "60"}));
  cases.push_back(TrackCase("pose_block", "cam.openpose.json",
                            [](json& d) { d["block"] = "other"; }, {"/block", "\"other\""}));
  cases.push_back(TrackCase("pose_other_play", "cam.openpose.json",
                            [](json& d) { d["play_id"] = "0123456789abcdef"; },
                            {"0123456789abcdef", "{in}/cameras.json"}));
  cases.push_back(TrackCase("detection_1e300", "cam.detections.json",
                            [](json& d) { d["detections"][0]["bbox"][0] = 1e300; },
                            {"/detections/0/bbox/0"}));
  cases.push_back(TrackCase("detection_outside", "cam.detections.json",
                            [](json& d) {
                              d["detections"][1]["bbox"] = {5000, 5000, 10, 10};
                            },
                            {"/detections/1/bbox", "overlapping the 320x180 image"}));
  cases.push_back(TrackCase("detection_frame_past", "cam.detections.json",
                            [](json& d) { d["detections"][0]["frame"] = 60; },
                            {"/detections/0/frame", "[0, 59]"}));
  cases.push_back(TrackCase("detection_block", "cam.detections.json",
                            [](json& d) { d["block"] = "nope"; }, {"/block"}));
  cases.push_back(TrackCase("detection_other_play", "cam.detections.json",
                            [](json& d) { d["play_id"] = "feedfacefeedface"; },
                            {"feedfacefeedface"}));
  cases.push_back(
      TrackCase("hint_outside", "cam.hint.json",
                [](json& d) {
                  d["pitcher"] = {{"left", -500}, {"top", -500}, {"right", -400}, {"bottom", -300}};
                },
                {"/pitcher", "overlapping"}));
  cases.push_back(TrackCase("hint_frame_past", "cam.hint.json", [](json& d) { d["frame"] = 61; },
                            {"/frame", "[0, 59]"}));
  cases.push_back(TrackCase("hint_unknown_key", "cam.hint.json", [](json& d) { d["pitchr"] = {}; },
                            {"/pitchr", "did you mean \"pitcher\""}));
  cases.push_back(
      TrackCase("hint_block", "cam.hint.json", [](json& d) { d["block"] = "x"; }, {"/block"}));
  cases.push_back(TrackCase("cameras_unknown_key", "cameras.json",
                            [](json& d) { d["blocks"][0]["fsp"] = 30; },
                            {"/blocks/0/fsp", "did you mean \"fps\""}));
  cases.push_back(TrackCase("cameras_other_play", "cameras.json",
                            [](json& d) { d["play_id"] = "aaaaaaaaaaaaaaaa"; },
                            {"aaaaaaaaaaaaaaaa"}));
  cases.push_back(TrackCase("cameras_width", "cameras.json",
                            [](json& d) { d["blocks"][0]["width_px"] = 640; }, {"640x"}));
  cases.push_back(TrackCase("options_nyquist", "", nullptr, {"block \"cam\"", "cutoff_hz"},
                            "--options {in}/options.json"));
  cases.back().message_has.erase(cases.back().message_has.begin());
  {
    auto copy = cases.back().make_inputs;
    cases.back().make_inputs = [copy](const fs::path& in) {
      copy(in);
      WriteJson(in / "options.json", {{"joint_filter", {{"cutoff_hz", 16}}}});
    };
  }
  for (const BadInputCase& c : cases) ExpectRefused(c);
}

TEST_F(RenderedPlay, ACutVideoIsRefusedUnlessAllowed) {
  const fs::path parent = FreshDir("bad_input_cut");
  // A faststart copy (the index first, as streamed files have it) cut to its
  // first 60 %: the container still declares 60 frames, fewer decode.
  const fs::path faststart = parent / "faststart.mp4";
  ASSERT_EQ(std::system(("ffmpeg -loglevel error -y -i " + (*dir_ / "cam.mp4").string() +
                         " -c copy -movflags +faststart " + faststart.string())
                            .c_str()),
            0);
  const std::string bytes = ReadBytes(faststart);
  WriteText(parent / "in" / "cam.mp4", bytes.substr(0, bytes.size() * 6 / 10));
  BadInputCase c;
  c.name = "cut_video";
  c.make_inputs = [&](const fs::path& in) {
    WriteText(in / "cam.mp4", bytes.substr(0, bytes.size() * 6 / 10));
  };
  c.args = "track {in}/cam.mp4 --out {out}/track.json";
  c.message_has = {"{in}/cam.mp4", "of the 60 frames", "--allow-truncated"};
  ExpectRefused(c);
  // Asked for, the frames that decode are tracked.
  const CommandResult r = RunCli("track " + (parent / "in" / "cam.mp4").string() +
                                 " --allow-truncated --out " + (parent / "t.json").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const json t = ReadJson(parent / "t.json");
  EXPECT_LT(t["blocks"][0]["frame_count"].get<int>(), 60);
  EXPECT_GT(t["blocks"][0]["frame_count"].get<int>(), 0);
  fs::remove_all(parent);
}

TEST_F(RenderedPlay, FailedOutputsLeaveNoFinishedLookingFile) {
  std::vector<BadInputCase> cases;
  {
    BadInputCase c;
    c.name = "overlay_unwritable";
    c.make_inputs = CopyWith("", nullptr);
    c.make_inputs = [inner = c.make_inputs](const fs::path& in) {
      inner(in);
      WriteText(in / "blocker", "a file where the overlay folder should be");
    };
    c.args =
        "track {in}/cam.mp4 --cameras {in}/cameras.json --out {out}/track.json "
        "--overlay {in}/blocker/ovl.mp4";
    c.message_has = {"{in}/blocker"};
    cases.push_back(c);
  }
  {
    BadInputCase c;
    c.name = "track_out_under_file";
    c.make_inputs = [](const fs::path& in) {
      fs::copy_file(*dir_ / "cam.mp4", in / "cam.mp4");
      WriteText(in / "blocker", "x");
    };
    c.args = "track {in}/cam.mp4 --out {in}/blocker/track.json";
    c.message_has = {"{in}/blocker"};
    cases.push_back(c);
  }
  {
    BadInputCase c;
    c.name = "track_out_is_dir";
    c.make_inputs = [](const fs::path& in) {
      fs::copy_file(*dir_ / "cam.mp4", in / "cam.mp4");
      fs::create_directories(in / "out" / "t");
    };
    c.args = "track {in}/cam.mp4 --out {out}/t";
    c.message_has = {"{out}/t", "is a directory"};
    cases.push_back(c);
  }
  for (const BadInputCase& c : cases) ExpectRefused(c);
}

TEST_F(RenderedPlay, ScoreOverlayAndEvaluateRefuseFilesOfAnotherPlay) {
  std::vector<BadInputCase> cases;
  cases.push_back(ScoreCase("score_other_play", "truth.json",
                            [](json& d) { d["play_id"] = "0000000000000000"; },
                            {"0000000000000000", "/play_id"}));
  cases.back().message_has[0] = "{in}/track.json";
  cases.push_back(ScoreCase("score_no_blocks", "track.json",
                            [](json& d) { d["blocks"] = json::array(); }, {"/blocks", "none"}));
  cases.push_back(ScoreCase("score_frame_count", "track.json",
                            [](json& d) { d["blocks"][0]["frame_count"] = 336; },
                            {"/blocks/0/frame_count", "336"}));
  cases.push_back(ScoreCase("score_size", "track.json",
                            [](json& d) { d["blocks"][0]["width_px"] = 960; },
                            {"/blocks/0/width_px"}));
  cases.push_back(ScoreCase("score_fps", "track.json", [](json& d) { d["blocks"][0]["fps"] = 120; },
                            {"/blocks/0/fps"}));
  cases.push_back(ScoreCase("score_block_name", "track.json",
                            [](json& d) { d["blocks"][0]["name"] = "elsewhere"; },
                            {"/blocks/0/name", "elsewhere"}));
  cases.push_back(ScoreCase("score_track_format", "track.json",
                            [](json& d) { d["format"] = "legotracker.track/0"; }, {"/format"}));
  {
    BadInputCase c;
    c.name = "overlay_other_play";
    c.make_inputs = CopyWith("truth.json", [](json& d) { d["play_id"] = "1111111111111111"; });
    c.args = "overlay --truth {in}/truth.json --video {in}/cam.mp4 --frame 3 --out {out}/f.png";
    c.message_has = {"{in}/cam.mp4", "1111111111111111"};
    cases.push_back(c);
  }
  {
    BadInputCase c;
    c.name = "overlay_other_length";
    c.make_inputs = CopyWith("truth.json", [](json& d) { d["blocks"][0]["frame_count"] = 90; });
    c.args = "overlay --truth {in}/truth.json --video {in}/cam.mp4 --frame 3 --out {out}/f.png";
    c.message_has = {"{in}/cam.mp4", "90"};
    cases.push_back(c);
  }
  {
    BadInputCase c;
    c.name = "evaluate_same_file_thrice";
    c.make_inputs = CopyWith("", nullptr);
    c.args = "evaluate {in}/scores.json {in}/scores.json {in} --out {out}/summary.json";
    c.message_has = {"{in}/scores.json", "given twice"};
    cases.push_back(c);
  }
  {
    BadInputCase c;
    c.name = "evaluate_same_play_twice";
    c.make_inputs = [](const fs::path& in) {
      fs::create_directories(in / "a");
      fs::create_directories(in / "b");
      fs::copy_file(*dir_ / "scores.json", in / "a" / "scores.json");
      fs::copy_file(*dir_ / "scores.json", in / "b" / "scores.json");
    };
    c.args = "evaluate {in}/a {in}/b --out {out}/summary.json";
    c.message_has = {"/play_id", "each play once"};
    cases.push_back(c);
  }
  for (const BadInputCase& c : cases) ExpectRefused(c);
}

TEST_F(RenderedPlay, RenderedFilesNameTheirPlay) {
  // One identity in every file of one render, and a different one for
  // another seed of the same scene (the hash covers the whole scene).
  const std::string id = Read("truth.json")["play_id"].get<std::string>();
  EXPECT_EQ(id.size(), 16u);
  EXPECT_EQ(Read("cameras.json")["play_id"], id);
  EXPECT_EQ(Read("cam.openpose.json")["play_id"], id);
  EXPECT_EQ(Read("cam.detections.json")["play_id"], id);
  EXPECT_EQ(Read("cam.hint.json")["play_id"], id);
  EXPECT_EQ(Read("track.json")["play_id"], id);
  EXPECT_EQ(Read("scores.json")["play_id"], id);
}

// A stage left by a process that died (kill -9) is removed by the next run
// into the same folder; one of a live process is left alone.
TEST(StagingCleanup, StaleStagesOfDeadProcessesAreRemoved) {
  const fs::path out = FreshDir("stale_stage");
  const pid_t child = fork();
  if (child == 0) _exit(0);
  ASSERT_GT(child, 0);
  waitpid(child, nullptr, 0);  // now surely dead (and its pid not reused so soon)
  const fs::path dead = out / (".staging-" + std::to_string(child) + "-0");
  const fs::path live = out / (".staging-" + std::to_string(::getpid()) + "-7");
  WriteText(dead / "cam.mp4", "half a video");
  WriteText(live / "cam.mp4", "a video being written");
  const CommandResult r = RunCli("render " + kTinyScene + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  fs::remove_all(out);
}

// SIGTERM or SIGINT in the middle of a render: the staging folder goes with
// the process, which dies of the signal.
TEST(StagingCleanup, StoppingSignalsRemoveTheStage) {
  for (const int sig : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(sig);
    const fs::path out = FreshDir("signal_stage_" + std::to_string(sig));
    const pid_t child = fork();
    if (child == 0) {
      // A play long enough to be stopped in the middle (~10 s of rendering).
      execl(LEGO_CLI_PATH, LEGO_CLI_PATH, "-q", "render", kTinyPlayScene.c_str(), "--out",
            out.c_str(), "-j", "1", static_cast<char*>(nullptr));
      _exit(127);
    }
    ASSERT_GT(child, 0);
    // Wait until the stage holds a file (rendering has begun), at most 60 s.
    bool staged = false;
    for (int i = 0; i < 600 && !staged; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(out, ec)) {
        if (e.path().filename().string().rfind(".staging-", 0) == 0 && !fs::is_empty(e.path())) {
          staged = true;
        }
      }
    }
    ASSERT_TRUE(staged);
    kill(child, sig);
    int status = 0;
    waitpid(child, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_TRUE(FilesUnder(out).empty());
    std::error_code ec;
    EXPECT_EQ(std::distance(fs::directory_iterator(out, ec), fs::directory_iterator()), 0);
    fs::remove_all(out);
  }
}

}  // namespace
}  // namespace lego
