#include "tracker/core/openpose_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string_view>
#include <utility>

#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"

namespace lego {
namespace {

// Source layouts, each a list of joint names in the file's order; mapped onto
// COCO-18 by name (kCocoJointNames).
enum class Layout { kCoco18, kBody25, kCoco17 };

// OpenPose's BODY_25 order (poseParameters.cpp, POSE_BODY_25_BODY_PARTS).
constexpr std::array<std::string_view, 25> kBody25Names = {
    "nose",           "neck",        "right_shoulder", "right_elbow",     "right_wrist",
    "left_shoulder",  "left_elbow",  "left_wrist",     "mid_hip",         "right_hip",
    "right_knee",     "right_ankle", "left_hip",       "left_knee",       "left_ankle",
    "right_eye",      "left_eye",    "right_ear",      "left_ear",        "left_big_toe",
    "left_small_toe", "left_heel",   "right_big_toe",  "right_small_toe", "right_heel"};

// The COCO keypoint order (person_keypoints annotations, 17 joints, no neck).
constexpr std::array<std::string_view, 17> kCoco17Names = {
    "nose",           "left_eye",   "right_eye",   "left_ear",   "right_ear",   "left_shoulder",
    "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip",
    "right_hip",      "left_knee",  "right_knee",  "left_ankle", "right_ankle"};

int CocoIndexOf(std::string_view name) {
  for (int i = 0; i < kNumCocoJoints; ++i) {
    if (kCocoJointNames[i] == name) return i;
  }
  return -1;
}

template <size_t N>
std::vector<int> MapByName(const std::array<std::string_view, N>& names) {
  std::vector<int> to_coco18(N);
  for (size_t i = 0; i < N; ++i) to_coco18[i] = CocoIndexOf(names[i]);
  return to_coco18;
}

// For each source joint, its COCO-18 index or -1 (a joint COCO-18 lacks).
const std::vector<int>& SourceToCoco18(Layout layout) {
  static const std::vector<int> coco18 = [] {
    std::vector<int> m(kNumCocoJoints);
    for (int i = 0; i < kNumCocoJoints; ++i) m[i] = i;
    return m;
  }();
  static const std::vector<int> body25 = MapByName(kBody25Names);
  static const std::vector<int> coco17 = MapByName(kCoco17Names);
  switch (layout) {
    case Layout::kCoco18:
      return coco18;
    case Layout::kBody25:
      return body25;
    case Layout::kCoco17:
      break;
  }
  return coco17;
}

// Frame numbers beyond this are refused: the result is indexed by frame, and
// no video has ten million frames (≈ 23 h at 120 fps).
constexpr long long kMaxFrame = 10'000'000;

// The finite number at `array[index]`, else an InputError naming its path.
double NumberAt(const JsonView& array, size_t index) {
  const nlohmann::json& j = array.value()[index];
  if (!j.is_number()) {
    array.Fail(fmt::format("{}", index),
               fmt::format("expected a finite number, got {}", j.type_name()));
  }
  const double v = j.get<double>();
  if (!std::isfinite(v)) array.Fail(fmt::format("{}", index), "expected a finite number");
  return v;
}

// `v` is the keypoint array; triples [x, y, c]. OpenPose: c is the confidence
// (0 = not found). COCO-17: c is the visibility flag or keypoint score
// (> 0 = found) and every found joint gets `coco17_confidence`.
PersonPose PersonFromTriples(const JsonView& v, Layout layout, double coco17_confidence) {
  const std::vector<int>& to_coco18 = SourceToCoco18(layout);
  PersonPose person;
  for (size_t s = 0; s < to_coco18.size(); ++s) {
    const double x = NumberAt(v, 3 * s);
    const double y = NumberAt(v, 3 * s + 1);
    const double c = NumberAt(v, 3 * s + 2);
    if (c < 0) {
      v.Fail(fmt::format("{}", 3 * s + 2),
             fmt::format("expected a {} >= 0, got {:f}",
                         layout == Layout::kCoco17 ? "visibility" : "confidence", c));
    }
    const int d = to_coco18[s];
    if (d < 0) continue;
    Keypoint2d& k = person.joints[d];
    k.px = {x, y};
    k.confidence = layout == Layout::kCoco17 ? (c > 0 ? coco17_confidence : 0.0) : c;
  }
  return person;
}

// An OpenPose person object {"pose_keypoints_2d": [...]}: 18 or 25 triples.
PersonPose PersonFromOpenPose(const JsonView& person) {
  const JsonView kp = person.Array("pose_keypoints_2d");
  Layout layout;
  if (kp.Size() == 3 * 18) {
    layout = Layout::kCoco18;
  } else if (kp.Size() == 3 * 25) {
    layout = Layout::kBody25;
  } else {
    throw InputError(kp.Where(),
                     fmt::format("expected 54 numbers (COCO-18: 18 [x, y, confidence] triples) or "
                                 "75 (BODY_25: 25 triples), got {}",
                                 kp.Size()));
  }
  return PersonFromTriples(kp, layout, 0);
}

// One OpenPose per-frame object {"people": [...]} (other keys ignored).
PoseFrame FrameFromOpenPose(const JsonView& v, int frame) {
  PoseFrame out;
  out.frame = frame;
  const JsonView people = v.Array("people");
  for (size_t i = 0; i < people.Size(); ++i) {
    const JsonView p = people.Element(i);
    if (!p.value().is_object()) {
      throw InputError(p.Where(),
                       std::string("expected a person object, got ") + p.value().type_name());
    }
    out.people.push_back(PersonFromOpenPose(p));
  }
  return out;
}

// Collects frames by number, refusing duplicates, then lays them out by index.
class FrameCollector {
 public:
  // `where` names the source of this frame in a duplicate's message.
  void Add(PoseFrame frame, const std::string& where) {
    auto [it, inserted] = frames_.try_emplace(frame.frame, where, PoseFrame{});
    if (!inserted) {
      throw InputError(where,
                       fmt::format("duplicate frame {} (also in {}); expected each frame once",
                                   frame.frame, it->second.first));
    }
    it->second.second = std::move(frame);
  }
  // Adds the people to frame `frame` (COCO results: one entry per person).
  void AddPerson(int frame, PersonPose person) {
    auto& slot = frames_[frame];
    slot.second.frame = frame;
    slot.second.people.push_back(std::move(person));
  }
  std::vector<PoseFrame> Take() {
    std::vector<PoseFrame> out;
    if (frames_.empty()) return out;
    out.resize(static_cast<size_t>(frames_.rbegin()->first) + 1);
    for (size_t i = 0; i < out.size(); ++i) out[i].frame = static_cast<int>(i);
    for (auto& [n, entry] : frames_) out[n] = std::move(entry.second);
    return out;
  }

 private:
  std::map<int, std::pair<std::string, PoseFrame>> frames_;
};

// The largest frame number a source may hold: kMaxFrame, or the last frame of
// the video it belongs to when that is known.
long long MaxFrame(const VideoExtent& video) {
  return video.frames > 0 ? std::min<long long>(kMaxFrame, video.frames - 1) : kMaxFrame;
}

std::string FrameRangeText(const VideoExtent& video) {
  return video.frames > 0 ? fmt::format("a frame of the video, in [0, {}] (it has {} frames)",
                                        video.frames - 1, video.frames)
                          : fmt::format("a frame number in [0, {}]", kMaxFrame);
}

int FrameNumber(const JsonView& v, const std::string& key, const VideoExtent& video) {
  const int n = v.Int(key);
  if (n < 0 || n > MaxFrame(video)) {
    v.Fail(key, fmt::format("expected {}, got {}", FrameRangeText(video), n));
  }
  return n;
}

// `<name>_<frame:012d>_keypoints.json`: the frame number, or -1 when the name
// does not have that shape.
// (By hand: GCC 12's std::regex warns under the sanitizers.)
long long FrameFromFileName(const std::string& file_name) {
  static const std::string kSuffix = "_keypoints.json";
  constexpr size_t kDigits = 12;
  if (file_name.size() < kSuffix.size() + kDigits + 1) return -1;
  if (file_name.compare(file_name.size() - kSuffix.size(), kSuffix.size(), kSuffix) != 0) {
    return -1;
  }
  const size_t digits_at = file_name.size() - kSuffix.size() - kDigits;
  if (file_name[digits_at - 1] != '_') return -1;
  long long n = 0;
  for (size_t i = digits_at; i < digits_at + kDigits; ++i) {
    if (file_name[i] < '0' || file_name[i] > '9') return -1;
    n = 10 * n + (file_name[i] - '0');
  }
  return n;
}

int CheckedFileFrame(long long n, const std::string& file, const VideoExtent& video) {
  if (n > MaxFrame(video)) {
    throw InputError(file, fmt::format("frame number {} in the file name; expected {}", n,
                                       FrameRangeText(video)));
  }
  return static_cast<int>(n);
}

std::vector<PoseFrame> ReadOpenPoseFolder(const std::string& dir, const VideoExtent& video) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, int>> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file()) continue;
    const long long n = FrameFromFileName(it->path().filename().string());
    if (n < 0) continue;  // not an OpenPose pose file (a video, a README, ...)
    files.emplace_back(it->path().string(), CheckedFileFrame(n, it->path().string(), video));
  }
  if (ec) throw InputError(dir, "cannot list the folder (" + ec.message() + ")");
  if (files.empty()) {
    throw InputError(dir,
                     "no OpenPose files in this folder; expected files named "
                     "<name>_<frame:012d>_keypoints.json");
  }
  std::sort(files.begin(), files.end());  // deterministic messages
  FrameCollector frames;
  for (const auto& [file, n] : files) {
    const nlohmann::json doc = ReadJsonFile(file);
    const JsonView v(doc, file);
    if (!doc.is_object()) {
      throw InputError(v.Where(), std::string("expected an OpenPose frame object {\"people\": "
                                              "[...]}, got ") +
                                      doc.type_name());
    }
    frames.Add(FrameFromOpenPose(v, n), file);
  }
  return frames.Take();
}

std::vector<PoseFrame> ReadLegoOpenPose(const JsonView& root, OpenPoseFileInfo* info,
                                        const VideoExtent& video) {
  root.RequireFormat("legotracker.openpose/1");
  OpenPoseFileInfo file_info;
  file_info.block = root.String("block", "");
  file_info.play_id = root.String("play_id", "");
  file_info.fps = root.NonNegativeDouble("fps", 0.0);
  file_info.width_px = root.Int("width_px", 0);
  file_info.height_px = root.Int("height_px", 0);
  if (file_info.width_px < 0) root.Fail("width_px", "expected an integer >= 0");
  if (file_info.height_px < 0) root.Fail("height_px", "expected an integer >= 0");
  const JsonView list = root.Array("frames");
  FrameCollector frames;
  for (size_t i = 0; i < list.Size(); ++i) {
    const JsonView f = list.Element(i);
    if (!f.value().is_object()) {
      throw InputError(f.Where(),
                       std::string("expected a frame object, got ") + f.value().type_name());
    }
    frames.Add(FrameFromOpenPose(f, FrameNumber(f, "frame", video)), f.Where());
  }
  if (info) *info = file_info;
  return frames.Take();
}

std::vector<PoseFrame> ReadCoco17Results(const JsonView& root, const VideoExtent& video) {
  FrameCollector frames;
  for (size_t i = 0; i < root.Size(); ++i) {
    const JsonView r = root.Element(i);
    if (!r.value().is_object()) {
      throw InputError(r.Where(), std::string("expected a keypoint result object, got ") +
                                      r.value().type_name());
    }
    const int frame = FrameNumber(r, r.Has("frame") ? "frame" : "image_id", video);
    const double score = r.NonNegativeDouble("score", 1.0);
    const JsonView kp = r.Array("keypoints");
    if (kp.Size() != 3 * 17) {
      throw InputError(kp.Where(),
                       fmt::format("expected 51 numbers (COCO-17: 17 [x, y, visibility] "
                                   "triples), got {}",
                                   kp.Size()));
    }
    frames.AddPerson(frame, PersonFromTriples(kp, Layout::kCoco17, score > 0 ? score : 1.0));
  }
  return frames.Take();
}

}  // namespace

std::vector<PoseFrame> ReadPoses(const std::string& path) { return ReadPoses(path, nullptr); }

std::vector<PoseFrame> ReadPoses(const std::string& path, OpenPoseFileInfo* info) {
  return ReadPoses(path, info, VideoExtent{});
}

std::vector<PoseFrame> ReadPoses(const std::string& path, OpenPoseFileInfo* info,
                                 const VideoExtent& video) {
  if (info) *info = OpenPoseFileInfo{};
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return ReadOpenPoseFolder(path, video);
  const nlohmann::json doc = ReadJsonFile(path);
  const JsonView root(doc, path);
  if (doc.is_array()) return ReadCoco17Results(root, video);
  if (doc.is_object() && doc.contains("format")) return ReadLegoOpenPose(root, info, video);
  const long long n = FrameFromFileName(std::filesystem::path(path).filename().string());
  if (doc.is_object() && (doc.contains("people") || n >= 0)) {
    // One OpenPose per-frame file on its own.
    FrameCollector frames;
    frames.Add(FrameFromOpenPose(root, n < 0 ? 0 : CheckedFileFrame(n, path, video)), path);
    return frames.Take();
  }
  throw InputError(
      root.Where(),
      std::string("expected a legotracker.openpose/1 object, an OpenPose frame "
                  "object {\"people\": [...]} or a COCO keypoint results array, "
                  "got ") +
          (doc.is_object() ? "an object without \"format\" or \"people\"" : doc.type_name()));
}

PoseFrame PoseFrameFromOpenPoseJson(const nlohmann::json& doc, const std::string& where,
                                    int frame) {
  const JsonView v(doc, where);
  if (!doc.is_object()) {
    throw InputError(v.Where(),
                     std::string("expected an OpenPose frame object, got ") + doc.type_name());
  }
  return FrameFromOpenPose(v, frame);
}

nlohmann::json PoseFrameToOpenPoseJson(const PoseFrame& frame) {
  nlohmann::json people = nlohmann::json::array();
  for (const PersonPose& p : frame.people) {
    nlohmann::json kp = nlohmann::json::array();
    for (const Keypoint2d& k : p.joints) {
      if (k.Found()) {
        kp.push_back(k.px.x());
        kp.push_back(k.px.y());
        kp.push_back(k.confidence);
      } else {
        kp.push_back(0.0);
        kp.push_back(0.0);
        kp.push_back(0.0);
      }
    }
    const nlohmann::json empty = nlohmann::json::array();
    people.push_back({{"person_id", {-1}},
                      {"pose_keypoints_2d", std::move(kp)},
                      {"face_keypoints_2d", empty},
                      {"hand_left_keypoints_2d", empty},
                      {"hand_right_keypoints_2d", empty},
                      {"pose_keypoints_3d", empty},
                      {"face_keypoints_3d", empty},
                      {"hand_left_keypoints_3d", empty},
                      {"hand_right_keypoints_3d", empty}});
  }
  return {{"version", 1.3}, {"people", std::move(people)}};
}

void WriteOpenPoseFile(const std::string& path, const std::vector<PoseFrame>& frames,
                       const OpenPoseFileInfo& info) {
  nlohmann::json list = nlohmann::json::array();
  for (const PoseFrame& f : frames) {
    nlohmann::json j = PoseFrameToOpenPoseJson(f);
    j["frame"] = f.frame;
    list.push_back(std::move(j));
  }
  nlohmann::json doc = {{"format", "legotracker.openpose/1"},
                        {"block", info.block},
                        {"fps", info.fps},
                        {"width_px", info.width_px},
                        {"height_px", info.height_px},
                        {"frames", std::move(list)}};
  if (!info.play_id.empty()) doc["play_id"] = info.play_id;
  WriteJsonFileAtomic(path, doc, -1);
}

std::string OpenPoseFrameFileName(const std::string& name, int frame) {
  return fmt::format("{}_{:012d}_keypoints.json", name, frame);
}

void WriteOpenPoseFolder(const std::string& dir, const std::string& name,
                         const std::vector<PoseFrame>& frames) {
  for (const PoseFrame& f : frames) {
    WriteJsonFileAtomic(
        (std::filesystem::path(dir) / OpenPoseFrameFileName(name, f.frame)).string(),
        PoseFrameToOpenPoseJson(f), -1);
  }
}

}  // namespace lego
