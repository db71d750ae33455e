#include "tracker/core/detections_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "tests/support/test_util.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"

namespace lego {
namespace {

using ::lego::testing::InputErrorText;
using ::lego::testing::TempDir;
using ::lego::testing::WriteText;
using ::testing::HasSubstr;

TEST(DetectionsIo, RoundTrip) {
  TempDir dir;
  const std::vector<Detection> in = {{0, "bat", {100.25, 200.5, 180.75, 215.125}, 0.93},
                                     {0, "glove", {640, 300, 660, 330}, 0.61},
                                     {3, "person", {10, 20, 110, 320}, 1.0},
                                     {7, "bat", {1.1, 2.2, 3.3, 4.4}, 0.0}};
  const std::string path = dir.File("play.detections.json");
  WriteDetectionsFile(path, in, "high_first");
  const nlohmann::json doc = ReadJsonFile(path);
  EXPECT_EQ(doc.at("format"), "legotracker.detections/1");
  EXPECT_EQ(doc.at("block"), "high_first");
  EXPECT_EQ(doc.at("detections").at(0).at("bbox").at(2), 80.5);  // COCO width
  const std::vector<Detection> out = ReadDetections(path);
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(out[i].frame, in[i].frame);
    EXPECT_EQ(out[i].category, in[i].category);
    EXPECT_EQ(out[i].score, in[i].score);
    EXPECT_EQ(out[i].box.left, in[i].box.left);
    EXPECT_EQ(out[i].box.top, in[i].box.top);
    // right = left + (right - left): equal up to rounding.
    EXPECT_NEAR(out[i].box.right, in[i].box.right, 1e-12);
    EXPECT_NEAR(out[i].box.bottom, in[i].box.bottom, 1e-12);
  }
}

TEST(DetectionsIo, CocoResultsArray) {
  TempDir dir;
  const std::string path = dir.File("coco.json");
  WriteText(path, R"([
    {"image_id": 5, "category_id": 39, "bbox": [10, 20, 30, 40], "score": 0.9},
    {"image_id": 2, "category_id": 1, "bbox": [0, 0, 1, 2], "score": 0.5, "id": 17},
    {"image_id": 5, "category": "baseball glove", "bbox": [1, 1, 0, 0], "score": 0.2},
    {"frame": 2, "category_id": 3, "bbox": [5, 5, 5, 5], "score": 0.7},
    {"frame": 9, "category_id": 37, "bbox": [5, 5, 5, 5], "score": 0.7},
    {"frame": 9, "category": "sports ball", "bbox": [5, 5, 5, 5], "score": 0.7},
    {"frame": 9, "category": "bat", "bbox": [5, 5, 5, 5], "score": 0.7}])");
  const std::vector<Detection> d = ReadDetections(path);
  ASSERT_EQ(d.size(), 7u);
  // Sorted by frame, file order within a frame.
  EXPECT_EQ(d[0].frame, 2);
  EXPECT_EQ(d[0].category, "person");
  EXPECT_EQ(d[1].frame, 2);
  EXPECT_EQ(d[1].category, "coco_3");  // COCO's car: kept, under its id
  EXPECT_EQ(d[2].frame, 5);
  EXPECT_EQ(d[2].category, "bat");
  EXPECT_EQ(d[2].box.left, 10);
  EXPECT_EQ(d[2].box.top, 20);
  EXPECT_EQ(d[2].box.right, 40);
  EXPECT_EQ(d[2].box.bottom, 60);
  EXPECT_EQ(d[2].score, 0.9);
  EXPECT_EQ(d[3].category, "glove");
  EXPECT_EQ(d[3].box.Area(), 0);
  EXPECT_EQ(d[4].category, "ball");
  EXPECT_EQ(d[5].category, "ball");
  EXPECT_EQ(d[6].category, "bat");
}

// Writes `text` as `name` in `dir` and returns the InputError `read` throws.
std::string ErrorReading(const TempDir& dir, const std::string& name, const std::string& text,
                         const std::function<void(const std::string&)>& read) {
  const std::string path = dir.File(name);
  WriteText(path, text);
  return InputErrorText([&] { read(path); });
}

std::string DetectionsError(const TempDir& dir, const std::string& text) {
  return ErrorReading(dir, "det.json", text, [](const std::string& p) { ReadDetections(p); });
}

TEST(DetectionsIo, BadInputNamesFileAndJsonPath) {
  TempDir dir;
  const std::string ok = R"("frame": 1, "category": "bat", "score": 0.5)";
  EXPECT_THAT(DetectionsError(dir, "[{" + ok + R"(, "bbox": [0, 0, -1, 2]}])"),
              HasSubstr("det.json:/0/bbox/2: expected a width >= 0"));
  EXPECT_THAT(DetectionsError(dir, "[{" + ok + R"(, "bbox": [0, 0, 1, 2]}, {)" + ok +
                                       R"(, "bbox": [0, 0, 1, -2]}])"),
              HasSubstr("det.json:/1/bbox/3: expected a height >= 0"));
  EXPECT_THAT(DetectionsError(dir, "[{" + ok + R"(, "bbox": [0, 0, 1]}])"),
              HasSubstr("det.json:/0/bbox: expected an array of 4 finite numbers"));
  EXPECT_THAT(DetectionsError(dir, "[{" + ok + R"(, "bbox": [0, "a", 1, 1]}])"),
              HasSubstr("det.json:/0/bbox/1: expected a finite number"));
  EXPECT_THAT(DetectionsError(
                  dir, R"([{"frame": 1, "category": "bat", "score": 1.5, "bbox": [0, 0, 1, 1]}])"),
              HasSubstr("det.json:/0/score: expected a score in [0, 1]"));
  EXPECT_THAT(DetectionsError(dir, R"([{"frame": 1, "category": "bat", "bbox": [0, 0, 1, 1]}])"),
              HasSubstr("det.json:/0/score: missing"));
  EXPECT_THAT(DetectionsError(
                  dir, R"([{"frame": -1, "category": "bat", "score": 1, "bbox": [0, 0, 1, 1]}])"),
              HasSubstr("det.json:/0/frame: expected a frame number >= 0"));
  EXPECT_THAT(
      DetectionsError(
          dir, R"([{"image_id": 1.5, "category": "bat", "score": 1, "bbox": [0, 0, 1, 1]}])"),
      HasSubstr("det.json:/0/image_id: expected an integer"));
  EXPECT_THAT(DetectionsError(dir, R"([{"frame": 1, "score": 1, "bbox": [0, 0, 1, 1]}])"),
              HasSubstr("det.json:/0/category_id: missing"));
  EXPECT_THAT(
      DetectionsError(dir, R"([{"frame": 1, "category": "", "score": 1, "bbox": [0, 0, 1, 1]}])"),
      HasSubstr("det.json:/0/category: expected a non-empty category name"));
  EXPECT_THAT(DetectionsError(dir, "[3]"), HasSubstr("det.json:/0: expected a detection object"));
  EXPECT_THAT(DetectionsError(dir, R"({"detections": []})"),
              HasSubstr("det.json:/format: missing"));
  EXPECT_THAT(DetectionsError(dir, R"({"format": "legotracker.detections/1"})"),
              HasSubstr("det.json:/detections: missing"));
  EXPECT_THAT(DetectionsError(
                  dir, R"({"format": "legotracker.detections/1", "detections": [{"frame": 0}]})"),
              HasSubstr("det.json:/detections/0/"));
  EXPECT_THAT(DetectionsError(dir, "12"), HasSubstr("det.json:/: expected a COCO results array"));
  EXPECT_THAT(DetectionsError(dir, R"([{"frame": 1, "bbox": [Infinity, 0, 1, 1]}])"),
              HasSubstr("det.json"));
}

TEST(StartHintIo, RoundTrip) {
  TempDir dir;
  StartHint in;
  in.frame = 12;
  in.pitcher = PixelBox{600.5, 200, 680, 420.25};
  in.batter = PixelBox{300, 350, 360, 560};
  const std::string path = dir.File("hint.json");
  WriteStartHintFile(path, in);
  EXPECT_EQ(ReadJsonFile(path).at("format"), "legotracker.hint/1");
  const StartHint out = ReadStartHint(path);
  EXPECT_EQ(out.frame, 12);
  ASSERT_TRUE(out.pitcher && out.batter);
  EXPECT_EQ(out.pitcher->left, 600.5);
  EXPECT_EQ(out.pitcher->top, 200);
  EXPECT_EQ(out.pitcher->right, 680);
  EXPECT_EQ(out.pitcher->bottom, 420.25);
  EXPECT_EQ(out.batter->left, 300);
  EXPECT_EQ(out.batter->bottom, 560);

  in.pitcher.reset();
  WriteStartHintFile(path, in);
  const StartHint batter_only = ReadStartHint(path);
  EXPECT_FALSE(batter_only.pitcher);
  ASSERT_TRUE(batter_only.batter);
  EXPECT_FALSE(ReadJsonFile(path).contains("pitcher"));
}

TEST(StartHintIo, PaperMetadataSpellingAndDefaults) {
  TempDir dir;
  const std::string path = dir.File("hint.json");
  WriteText(path, R"({"Pitcher": {"left": 1, "right": 3, "top": 2, "bottom": 9}})");
  const StartHint h = ReadStartHint(path);
  EXPECT_EQ(h.frame, 0);
  ASSERT_TRUE(h.pitcher);
  EXPECT_FALSE(h.batter);
  EXPECT_EQ(h.pitcher->right, 3);
  EXPECT_EQ(h.pitcher->bottom, 9);
}

std::string HintError(const TempDir& dir, const std::string& text) {
  return ErrorReading(dir, "hint.json", text, [](const std::string& p) { ReadStartHint(p); });
}

TEST(StartHintIo, BadInputNamesFileAndJsonPath) {
  TempDir dir;
  const std::string box = R"({"left": 1, "top": 2, "right": 3, "bottom": 4})";
  EXPECT_THAT(HintError(dir, R"({"frame": 0})"),
              HasSubstr("hint.json:/: expected a \"pitcher\" or a \"batter\" box"));
  EXPECT_THAT(HintError(dir, R"({"picher": )" + box + "}"),
              HasSubstr("hint.json:/picher: unknown key"));
  EXPECT_THAT(HintError(dir, R"({"batter": {"left": 5, "top": 2, "right": 3, "bottom": 4}})"),
              HasSubstr("hint.json:/batter/right: expected right > left"));
  EXPECT_THAT(HintError(dir, R"({"batter": {"left": 1, "top": 4, "right": 3, "bottom": 4}})"),
              HasSubstr("hint.json:/batter/bottom: expected bottom > top"));
  EXPECT_THAT(HintError(dir, R"({"batter": {"left": 1, "top": 2, "right": 3}})"),
              HasSubstr("hint.json:/batter/bottom: missing"));
  EXPECT_THAT(
      HintError(dir, R"({"batter": {"left": 1, "top": 2, "right": 3, "bottom": 4, "width": 2}})"),
      HasSubstr("hint.json:/batter/width: unknown key"));
  EXPECT_THAT(HintError(dir, R"({"batter": [1, 2, 3, 4]})"),
              HasSubstr("hint.json:/batter: expected an object"));
  EXPECT_THAT(HintError(dir, R"({"frame": -3, "batter": )" + box + "}"),
              HasSubstr("hint.json:/frame: expected a frame number >= 0"));
  EXPECT_THAT(HintError(dir, R"({"format": "legotracker.scene/1", "batter": )" + box + "}"),
              HasSubstr("hint.json:/format: expected \"legotracker.hint/1\""));
  EXPECT_THAT(HintError(dir, R"({"batter": )" + box + R"(, "Batter": )" + box + "}"),
              HasSubstr("hint.json:/Batter: expected either \"batter\" or \"Batter\""));
  EXPECT_THAT(HintError(dir, "[1]"), HasSubstr("hint.json:/: expected a start hint object"));
}

}  // namespace
}  // namespace lego
