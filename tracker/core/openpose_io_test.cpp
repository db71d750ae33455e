#include "tracker/core/openpose_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <map>
#include <string>

#include "tests/support/test_util.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/random_streams.h"

namespace lego {
namespace {

using ::lego::testing::InputErrorText;
using ::lego::testing::TempDir;
using ::lego::testing::WriteText;
using ::testing::HasSubstr;

constexpr int kRHip = CocoIndex(CocoJoint::kRightHip);

// Frames 0, 1, 3 with a few people; frame 2 absent, some joints not found.
std::vector<PoseFrame> TestFrames() {
  pcg32 rng(7, 1);
  std::vector<PoseFrame> frames;
  for (int f : {0, 1, 3}) {
    PoseFrame frame;
    frame.frame = f;
    for (int p = 0; p < f + 1; ++p) {
      PersonPose person;
      for (int j = 0; j < kNumCocoJoints; ++j) {
        if ((j + p + f) % 5 == 0) continue;  // not found
        const double x = UniformRange(rng, 0, 1920);
        const double y = UniformRange(rng, 0, 1920);
        person.joints[j].px = {x, y};
        person.joints[j].confidence = UniformRange(rng, 0.05, 1.0);
      }
      frame.people.push_back(person);
    }
    frames.push_back(frame);
  }
  return frames;
}

void ExpectSamePoses(const std::vector<PoseFrame>& out, const std::vector<PoseFrame>& in) {
  // The result is indexed by frame; frame 2 is empty.
  ASSERT_EQ(out.size(), 4u);
  for (size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i].frame, static_cast<int>(i));
  EXPECT_TRUE(out[2].people.empty());
  for (const PoseFrame& f : in) {
    SCOPED_TRACE(f.frame);
    const PoseFrame& g = out[f.frame];
    ASSERT_EQ(g.people.size(), f.people.size());
    for (size_t p = 0; p < f.people.size(); ++p) {
      for (int j = 0; j < kNumCocoJoints; ++j) {
        const Keypoint2d& a = f.people[p].joints[j];
        const Keypoint2d& b = g.people[p].joints[j];
        EXPECT_EQ(b.Found(), a.Found()) << p << " " << j;
        if (a.Found()) {
          EXPECT_EQ(b.px, a.px);
          EXPECT_EQ(b.confidence, a.confidence);
        }
      }
    }
  }
}

TEST(OpenPoseIo, LegoFileRoundTrip) {
  TempDir dir;
  const std::string path = dir.File("block.openpose.json");
  const OpenPoseFileInfo info{"high_home", 119.88, 1280, 720, ""};
  WriteOpenPoseFile(path, TestFrames(), info);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp" + std::to_string(::getpid())));
  OpenPoseFileInfo got;
  ExpectSamePoses(ReadPoses(path, &got), TestFrames());
  EXPECT_EQ(got.block, "high_home");
  EXPECT_EQ(got.fps, 119.88);
  EXPECT_EQ(got.width_px, 1280);
  EXPECT_EQ(got.height_px, 720);
  const nlohmann::json doc = ReadJsonFile(path);
  EXPECT_EQ(doc.at("format"), "legotracker.openpose/1");
  EXPECT_EQ(doc.at("frames").at(0).at("version"), 1.3);
}

TEST(OpenPoseIo, FolderRoundTripIgnoresOtherFiles) {
  TempDir dir;
  WriteOpenPoseFolder(dir.path().string(), "clip", TestFrames());
  EXPECT_TRUE(std::filesystem::exists(dir.File("clip_000000000003_keypoints.json")));
  WriteText(dir.File("README.txt"), "not a pose file");
  WriteText(dir.File("clip.mp4"), "");
  WriteText(dir.File("clip_keypoints.json"), "[1, 2");  // no frame number: not ours
  ExpectSamePoses(ReadPoses(dir.path().string()), TestFrames());
}

TEST(OpenPoseIo, PerFrameJsonIsOpenPoseLayout) {
  const nlohmann::json j = PoseFrameToOpenPoseJson(TestFrames()[1]);
  EXPECT_EQ(j.at("version"), 1.3);
  ASSERT_EQ(j.at("people").size(), 2u);
  const auto& p = j.at("people").at(0);
  EXPECT_EQ(p.at("person_id"), nlohmann::json::array({-1}));
  ASSERT_EQ(p.at("pose_keypoints_2d").size(), 54u);
  EXPECT_TRUE(p.at("face_keypoints_2d").empty());
  // Joint 4 of person 0 in frame 1 is not found ((4 + 0 + 1) % 5 == 0): zeros.
  for (int k = 0; k < 3; ++k) EXPECT_EQ(p.at("pose_keypoints_2d").at(3 * 4 + k), 0.0);
  const PoseFrame back = PoseFrameFromOpenPoseJson(j, "mem", 1);
  EXPECT_EQ(back.frame, 1);
  EXPECT_FALSE(back.people[0].joints[4].Found());
  EXPECT_EQ(back.people[0].joints[5].px, TestFrames()[1].people[0].joints[5].px);
}

// `count` [x, y, c] triples: joint s at (x0 + s, y0 + s) with third value c,
// except the overrides.
std::string Triples(int count, double x0, double y0, double c,
                    const std::map<int, std::array<double, 3>>& overrides) {
  std::string s = "[";
  for (int i = 0; i < count; ++i) {
    std::array<double, 3> t = {x0 + i, y0 + i, c};
    if (overrides.count(i)) t = overrides.at(i);
    s += (i ? ", " : "") + std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
         std::to_string(t[2]);
  }
  return s + "]";
}

// BODY_25: joint s at (1000 + s, 2000 + s), confidence 0.5.
std::string Body25Array(const std::map<int, std::array<double, 3>>& overrides) {
  return Triples(25, 1000, 2000, 0.5, overrides);
}

// COCO-17: joint s at (500 + s, 600 + s), v = 2.
std::string Coco17Array(const std::map<int, std::array<double, 3>>& overrides) {
  return Triples(17, 500, 600, 2, overrides);
}

TEST(OpenPoseIo, Body25FolderMappedByName) {
  TempDir dir;
  // BODY_25: 9 RHip at (10, 20); 8 MidHip and 19-24 feet have no COCO-18 slot;
  // 13 LKnee not found.
  WriteText(dir.File("video_000000000002_keypoints.json"),
            R"({"version": 1.3, "people": [{"person_id": [-1], "pose_keypoints_2d": )" +
                Body25Array({{9, {10, 20, 0.75}}, {13, {0, 0, 0}}}) +
                R"(, "face_keypoints_2d": [], "hand_left_keypoints_2d": []}]})");
  const std::vector<PoseFrame> poses = ReadPoses(dir.path().string());
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_TRUE(poses[0].people.empty());
  EXPECT_TRUE(poses[1].people.empty());
  ASSERT_EQ(poses[2].people.size(), 1u);
  const PersonPose& p = poses[2].people[0];
  EXPECT_EQ(p.joints[kRHip].px, Eigen::Vector2d(10, 20));
  EXPECT_EQ(p.joints[kRHip].confidence, 0.75);
  // COCO-18 index -> BODY_25 index, from the two official orders.
  const int kCoco18FromBody25[18] = {0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18};
  for (int j = 0; j < kNumCocoJoints; ++j) {
    SCOPED_TRACE(kCocoJointNames[j]);
    const int s = kCoco18FromBody25[j];
    if (s == 13) {
      EXPECT_FALSE(p.joints[j].Found());
    } else if (s != 9) {
      EXPECT_EQ(p.joints[j].px, Eigen::Vector2d(1000 + s, 2000 + s));
      EXPECT_EQ(p.joints[j].confidence, 0.5);
    }
  }
  EXPECT_EQ(p.joints[CocoIndex(CocoJoint::kLeftAnkle)].px, Eigen::Vector2d(1014, 2014));
  EXPECT_EQ(p.joints[CocoIndex(CocoJoint::kLeftEar)].px, Eigen::Vector2d(1018, 2018));
}

TEST(OpenPoseIo, SingleCoco18FrameFileTakesFrameFromName) {
  TempDir dir;
  std::string kp = "[";
  for (int i = 0; i < 18; ++i) {
    kp += (i ? ", " : "") + std::to_string(i == kRHip ? 10 : 300 + i) + ", " +
          std::to_string(i == kRHip ? 20 : 400 + i) + ", 0.9";
  }
  kp += "]";
  const std::string path = dir.File("x_000000000004_keypoints.json");
  WriteText(path, R"({"version": 1.3, "people": [{"pose_keypoints_2d": )" + kp + "}]}");
  const std::vector<PoseFrame> poses = ReadPoses(path);
  ASSERT_EQ(poses.size(), 5u);
  ASSERT_EQ(poses[4].people.size(), 1u);
  EXPECT_EQ(poses[4].people[0].joints[kRHip].px, Eigen::Vector2d(10, 20));
  EXPECT_EQ(poses[4].people[0].joints[0].px, Eigen::Vector2d(300, 400));
}

TEST(OpenPoseIo, Coco17ResultsMappedByName) {
  TempDir dir;
  const std::string path = dir.File("keypoints.json");
  // COCO-17: 12 right_hip at (10, 20); 3 left_ear not visible (v = 0). Two
  // people in image 1, one (without score) in image 0.
  WriteText(path, "[{\"image_id\": 1, \"category_id\": 1, \"score\": 0.8, \"keypoints\": " +
                      Coco17Array({{12, {10, 20, 2}}, {3, {0, 0, 0}}}) +
                      "}, {\"image_id\": 0, \"keypoints\": " + Coco17Array({}) +
                      "}, {\"image_id\": 1, \"score\": 0.6, \"keypoints\": " +
                      Coco17Array({{12, {11, 21, 1}}}) + "}]");
  const std::vector<PoseFrame> poses = ReadPoses(path);
  ASSERT_EQ(poses.size(), 2u);
  ASSERT_EQ(poses[0].people.size(), 1u);
  ASSERT_EQ(poses[1].people.size(), 2u);
  const PersonPose& a = poses[1].people[0];
  EXPECT_EQ(a.joints[kRHip].px, Eigen::Vector2d(10, 20));
  EXPECT_EQ(a.joints[kRHip].confidence, 0.8);  // the person's score
  EXPECT_FALSE(a.joints[CocoIndex(CocoJoint::kLeftEar)].Found());
  EXPECT_FALSE(a.joints[CocoIndex(CocoJoint::kNeck)].Found());  // COCO-17 has none
  EXPECT_EQ(poses[1].people[1].joints[kRHip].px, Eigen::Vector2d(11, 21));
  EXPECT_EQ(poses[1].people[1].joints[kRHip].confidence, 0.6);
  EXPECT_EQ(poses[0].people[0].joints[kRHip].confidence, 1.0);  // no score
  // COCO-18 index -> COCO-17 index (-1: neck), from the two official orders.
  const int kCoco18FromCoco17[18] = {0, -1, 6, 8, 10, 5, 7, 9, 12, 14, 16, 11, 13, 15, 2, 1, 4, 3};
  const PersonPose& b = poses[0].people[0];
  for (int j = 0; j < kNumCocoJoints; ++j) {
    SCOPED_TRACE(kCocoJointNames[j]);
    const int s = kCoco18FromCoco17[j];
    EXPECT_EQ(b.joints[j].Found(), s >= 0);
    if (s >= 0) {
      EXPECT_EQ(b.joints[j].px, Eigen::Vector2d(500 + s, 600 + s));
    }
  }
}

TEST(OpenPoseIo, EmptyListsGiveNoFrames) {
  TempDir dir;
  WriteText(dir.File("a.json"), "[]");
  EXPECT_TRUE(ReadPoses(dir.File("a.json")).empty());
  WriteText(dir.File("b.json"), R"({"format": "legotracker.openpose/1", "frames": []})");
  EXPECT_TRUE(ReadPoses(dir.File("b.json")).empty());
}

// Writes `text` as a file and returns ReadPoses' error message.
std::string ErrorFor(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.File(name);
  WriteText(path, text);
  return InputErrorText([&] { ReadPoses(path); });
}

TEST(OpenPoseIo, BadInputNamesFileAndJsonPath) {
  TempDir dir;
  const std::string frame = "f_000000000000_keypoints.json";
  EXPECT_THAT(ErrorFor(dir, frame, R"({"people": [{"pose_keypoints_2d": [1, 2, 3]}]})"),
              HasSubstr(frame + ":/people/0/pose_keypoints_2d: expected 54 numbers"));
  EXPECT_THAT(
      ErrorFor(dir, frame,
               R"({"people": [{"pose_keypoints_2d": )" + Body25Array({{2, {1, 2, -0.5}}}) + "}]}"),
      HasSubstr(frame + ":/people/0/pose_keypoints_2d/8: expected a confidence >= 0"));
  std::string with_string = Body25Array({});
  with_string.replace(with_string.find("1001.000000"), 11, "\"x\"");
  EXPECT_THAT(
      ErrorFor(dir, frame, R"({"people": [{}, {"pose_keypoints_2d": )" + with_string + "}]}"),
      HasSubstr(frame + ":/people/0/pose_keypoints_2d: missing"));
  EXPECT_THAT(ErrorFor(dir, frame, R"({"people": [{"pose_keypoints_2d": )" + with_string + "}]}"),
              HasSubstr(frame + ":/people/0/pose_keypoints_2d/3: expected a finite number"));
  EXPECT_THAT(ErrorFor(dir, frame, R"({"people": [{"pose_keypoints_2d": [NaN]}]})"),
              HasSubstr("NaN/Infinity is not a JSON number"));
  EXPECT_THAT(ErrorFor(dir, frame, R"({"people": [{"pose_keypoints_2d": [1e400]}]})"),
              HasSubstr(frame));
  EXPECT_THAT(ErrorFor(dir, frame, R"({"version": 1.3})"), HasSubstr(frame + ":/people: missing"));
  EXPECT_THAT(ErrorFor(dir, frame, R"({"people": [3]})"),
              HasSubstr(frame + ":/people/0: expected a person object"));
  EXPECT_THAT(ErrorFor(dir, "x.json", R"({"version": 1.3, "people": 3})"),
              HasSubstr("x.json:/people: expected an array"));
  EXPECT_THAT(ErrorFor(dir, "x.json", R"({"frames": []})"),
              HasSubstr("x.json:/: expected a legotracker.openpose/1 object"));
  EXPECT_THAT(ErrorFor(dir, "x.json", R"("poses")"),
              HasSubstr("x.json:/: expected a legotracker.openpose/1 object"));
  EXPECT_THAT(ErrorFor(dir, "x.json", R"({"format": "legotracker.scene/1", "frames": []})"),
              HasSubstr("x.json:/format: expected \"legotracker.openpose/1\""));
  // legotracker.openpose/1 frames.
  const std::string head = R"({"format": "legotracker.openpose/1", "frames": [)";
  EXPECT_THAT(
      ErrorFor(dir, "x.json", head + R"({"frame": 0, "people": []}, {"frame": 0, "people": []}]})"),
      HasSubstr("x.json:/frames/1: duplicate frame 0 (also in " + dir.File("x.json") +
                ":/frames/0)"));
  EXPECT_THAT(ErrorFor(dir, "x.json", head + R"({"frame": -2, "people": []}]})"),
              HasSubstr("x.json:/frames/0/frame: expected a frame number in [0, 10000000]"));
  EXPECT_THAT(ErrorFor(dir, "x.json", head + R"({"people": []}]})"),
              HasSubstr("x.json:/frames/0/frame: missing"));
  EXPECT_THAT(
      ErrorFor(dir, "x.json", head + R"({"frame": 1, "people": [{"pose_keypoints_2d": [1]}]}]})"),
      HasSubstr("x.json:/frames/0/people/0/pose_keypoints_2d: expected 54 numbers"));
  EXPECT_THAT(
      ErrorFor(dir, "x.json", R"({"format": "legotracker.openpose/1", "fps": -1, "frames": []})"),
      HasSubstr("x.json:/fps: expected a number >= 0"));
  // COCO-17 results.
  EXPECT_THAT(ErrorFor(dir, "c.json", R"([{"image_id": 0, "keypoints": [1, 2, 3]}])"),
              HasSubstr("c.json:/0/keypoints: expected 51 numbers"));
  EXPECT_THAT(ErrorFor(dir, "c.json", R"([{"image_id": -1, "keypoints": []}])"),
              HasSubstr("c.json:/0/image_id: expected a frame number"));
  EXPECT_THAT(ErrorFor(dir, "c.json", R"([{"keypoints": []}])"),
              HasSubstr("c.json:/0/image_id: missing"));
  EXPECT_THAT(
      ErrorFor(dir, "c.json",
               "[{\"image_id\": 0, \"keypoints\": " + Coco17Array({{4, {1, 1, -1}}}) + "}]"),
      HasSubstr("c.json:/0/keypoints/14: expected a visibility >= 0"));
  EXPECT_THAT(ErrorFor(dir, "c.json", R"([{"image_id": 0, "score": -0.1, "keypoints": []}])"),
              HasSubstr("c.json:/0/score: expected a number >= 0"));
  EXPECT_THAT(ErrorFor(dir, "c.json", "[7]"), HasSubstr("c.json:/0: expected a keypoint result"));
  EXPECT_THAT(InputErrorText([&] { ReadPoses(dir.File("absent.json")); }),
              HasSubstr("absent.json: cannot open file"));
}

TEST(OpenPoseIo, BadFolderNamesTheFile) {
  TempDir dir;
  const std::string empty_dir = dir.File("empty");
  std::filesystem::create_directories(empty_dir);
  WriteText(empty_dir + "/notes.txt", "x");
  EXPECT_THAT(InputErrorText([&] { ReadPoses(empty_dir); }),
              HasSubstr("empty: no OpenPose files in this folder"));

  const std::string dup_dir = dir.File("dup");
  std::filesystem::create_directories(dup_dir);
  WriteText(dup_dir + "/a_000000000007_keypoints.json", R"({"people": []})");
  WriteText(dup_dir + "/b_000000000007_keypoints.json", R"({"people": []})");
  EXPECT_THAT(InputErrorText([&] { ReadPoses(dup_dir); }),
              HasSubstr("b_000000000007_keypoints.json: duplicate frame 7 (also in " + dup_dir +
                        "/a_000000000007_keypoints.json)"));

  const std::string bad_dir = dir.File("bad");
  std::filesystem::create_directories(bad_dir);
  WriteText(bad_dir + "/v_000000000000_keypoints.json", R"({"people": []})");
  WriteText(bad_dir + "/v_000000000001_keypoints.json",
            R"({"people": [{"pose_keypoints_2d": [0, 0]}]})");
  EXPECT_THAT(InputErrorText([&] { ReadPoses(bad_dir); }),
              HasSubstr("v_000000000001_keypoints.json:/people/0/pose_keypoints_2d: expected 54"));

  const std::string far_dir = dir.File("far");
  std::filesystem::create_directories(far_dir);
  WriteText(far_dir + "/v_999999999999_keypoints.json", R"({"people": []})");
  EXPECT_THAT(InputErrorText([&] { ReadPoses(far_dir); }),
              HasSubstr("v_999999999999_keypoints.json: frame number 999999999999"));
}

}  // namespace
}  // namespace lego
