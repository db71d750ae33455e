#include "tracker/core/detections_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/roles.h"

namespace lego {
namespace {

// COCO's category ids for the classes the tracker uses.
std::string CategoryFromCocoId(int id) {
  switch (id) {
    case 1:
      return "person";
    case 37:
      return "ball";
    case 39:
      return "bat";
    case 40:
      return "glove";
    default:
      return fmt::format("coco_{}", id);
  }
}

// COCO's class names mapped onto the tracker's short ones.
std::string NormalizeCategory(const std::string& name) {
  if (name == "baseball bat") return "bat";
  if (name == "baseball glove") return "glove";
  if (name == "sports ball") return "ball";
  return name;
}

// A box lies at least partly inside the video's image (when its size is known).
void RequireBoxInImage(const JsonView& v, const std::string& key, const PixelBox& b,
                       const VideoExtent& video) {
  if (video.width_px <= 0 || video.height_px <= 0) return;
  if (b.right > 0 && b.left < video.width_px && b.bottom > 0 && b.top < video.height_px) return;
  v.Fail(key,
         fmt::format("expected a box overlapping the {}x{} image, got [{:f}, {:f}] - [{:f}, {:f}]",
                     video.width_px, video.height_px, b.left, b.top, b.right, b.bottom));
}

void RequireFrameInVideo(const JsonView& v, const std::string& key, int frame,
                         const VideoExtent& video) {
  if (video.frames > 0 && frame >= video.frames) {
    v.Fail(key, fmt::format("expected a frame of the video, in [0, {}] (it has {} frames), got {}",
                            video.frames - 1, video.frames, frame));
  }
}

Detection DetectionFromJson(const JsonView& v, const VideoExtent& video) {
  if (!v.value().is_object()) {
    throw InputError(v.Where(),
                     std::string("expected a detection object, got ") + v.value().type_name());
  }
  Detection d;
  const char* frame_key = v.Has("frame") ? "frame" : "image_id";
  d.frame = v.Int(frame_key);
  if (d.frame < 0) v.Fail(frame_key, fmt::format("expected a frame number >= 0, got {}", d.frame));
  RequireFrameInVideo(v, frame_key, d.frame, video);
  if (v.Has("category")) {
    d.category = NormalizeCategory(v.String("category"));
    if (d.category.empty()) v.Fail("category", "expected a non-empty category name");
  } else {
    d.category = CategoryFromCocoId(v.Int("category_id"));
  }
  const std::vector<double> bbox = v.Doubles("bbox", 4);
  if (bbox[2] < 0) v.Fail("bbox/2", fmt::format("expected a width >= 0, got {:f}", bbox[2]));
  if (bbox[3] < 0) v.Fail("bbox/3", fmt::format("expected a height >= 0, got {:f}", bbox[3]));
  for (int i = 0; i < 4; ++i) {
    if (std::abs(bbox[i]) > kMaxBoxCoordinatePx) {
      v.Fail(fmt::format("bbox/{}", i),
             fmt::format("expected a pixel coordinate or size within +-{} px, got {:f}",
                         static_cast<int>(kMaxBoxCoordinatePx), bbox[i]));
    }
  }
  d.box = {bbox[0], bbox[1], bbox[0] + bbox[2], bbox[1] + bbox[3]};
  RequireBoxInImage(v, "bbox", d.box, video);
  d.score = v.Double("score");
  if (d.score < 0 || d.score > 1) {
    v.Fail("score", fmt::format("expected a score in [0, 1], got {:f}", d.score));
  }
  return d;
}

nlohmann::json BoxToJson(const PixelBox& b) {
  return {{"left", b.left}, {"top", b.top}, {"right", b.right}, {"bottom", b.bottom}};
}

PixelBox BoxFromJson(const JsonView& v, const VideoExtent& video) {
  v.RequireOnlyKeys({"left", "top", "right", "bottom"});
  PixelBox b{v.Double("left"), v.Double("top"), v.Double("right"), v.Double("bottom")};
  for (const auto& [key, value] : {std::pair{"left", b.left}, std::pair{"top", b.top},
                                   std::pair{"right", b.right}, std::pair{"bottom", b.bottom}}) {
    if (std::abs(value) > kMaxBoxCoordinatePx) {
      v.Fail(key, fmt::format("expected a pixel coordinate within +-{} px",
                              static_cast<int>(kMaxBoxCoordinatePx)));
    }
  }
  if (!(b.right > b.left)) {
    v.Fail("right", fmt::format("expected right > left ({:f}), got {:f}", b.left, b.right));
  }
  if (!(b.bottom > b.top)) {
    v.Fail("bottom", fmt::format("expected bottom > top ({:f}), got {:f}", b.top, b.bottom));
  }
  RequireBoxInImage(v, "", b, video);
  return b;
}

}  // namespace

std::vector<Detection> ReadDetections(const std::string& path) {
  return ReadDetections(path, VideoExtent{}, nullptr);
}

std::vector<Detection> ReadDetections(const std::string& path, const VideoExtent& video,
                                      SideFileInfo* info) {
  if (info) *info = SideFileInfo{};
  const nlohmann::json doc = ReadJsonFile(path);
  const JsonView root(doc, path);
  JsonView list = root;
  if (doc.is_object()) {
    root.RequireFormat("legotracker.detections/1");
    if (info) {
      info->block = root.String("block", "");
      info->play_id = root.String("play_id", "");
    }
    list = root.Array("detections");
  } else if (!doc.is_array()) {
    throw InputError(root.Where(), std::string("expected a COCO results array or a "
                                               "legotracker.detections/1 object, got ") +
                                       doc.type_name());
  }
  std::vector<Detection> out;
  out.reserve(list.Size());
  for (size_t i = 0; i < list.Size(); ++i) out.push_back(DetectionFromJson(list.Element(i), video));
  std::stable_sort(out.begin(), out.end(),
                   [](const Detection& a, const Detection& b) { return a.frame < b.frame; });
  return out;
}

void WriteDetectionsFile(const std::string& path, const std::vector<Detection>& detections,
                         const std::string& block, const std::string& play_id) {
  nlohmann::json list = nlohmann::json::array();
  for (const Detection& d : detections) {
    list.push_back({{"frame", d.frame},
                    {"category", d.category},
                    {"bbox", {d.box.left, d.box.top, d.box.Width(), d.box.Height()}},
                    {"score", d.score}});
  }
  nlohmann::json doc = {
      {"format", "legotracker.detections/1"}, {"block", block}, {"detections", std::move(list)}};
  if (!play_id.empty()) doc["play_id"] = play_id;
  WriteJsonFileAtomic(path, doc, -1);
}

StartHint ReadStartHint(const std::string& path) {
  return ReadStartHint(path, VideoExtent{}, nullptr);
}

StartHint ReadStartHint(const std::string& path, const VideoExtent& video, SideFileInfo* info) {
  if (info) *info = SideFileInfo{};
  const nlohmann::json doc = ReadJsonFile(path);
  const JsonView root(doc, path);
  if (!doc.is_object()) {
    throw InputError(root.Where(),
                     std::string("expected a start hint object, got ") + doc.type_name());
  }
  root.RequireOnlyKeys({"format", "block", "play_id", "frame", RoleName(Role::kPitcher),
                        RoleName(Role::kBatter), "Pitcher", "Batter"});
  if (root.Has("format")) root.RequireFormat("legotracker.hint/1");
  if (info) {
    info->block = root.String("block", "");
    info->play_id = root.String("play_id", "");
  }
  StartHint hint;
  hint.frame = root.Int("frame", 0);
  if (hint.frame < 0)
    root.Fail("frame", fmt::format("expected a frame number >= 0, got {}", hint.frame));
  RequireFrameInVideo(root, "frame", hint.frame, video);
  // The paper's metadata capitalizes the roles; either spelling, not both.
  auto role = [&](const std::string& lower, const std::string& upper) -> std::optional<PixelBox> {
    if (root.Has(lower) && root.Has(upper)) {
      root.Fail(upper, "expected either \"" + lower + "\" or \"" + upper + "\", not both");
    }
    if (root.Has(lower)) return BoxFromJson(root.Object(lower), video);
    if (root.Has(upper)) return BoxFromJson(root.Object(upper), video);
    return std::nullopt;
  };
  hint.pitcher = role(RoleName(Role::kPitcher), "Pitcher");
  hint.batter = role(RoleName(Role::kBatter), "Batter");
  if (!hint.pitcher && !hint.batter) {
    throw InputError(root.Where(),
                     "expected a \"pitcher\" or a \"batter\" box (or both), got neither");
  }
  return hint;
}

void WriteStartHintFile(const std::string& path, const StartHint& hint, const SideFileInfo& info) {
  nlohmann::json doc = {{"format", "legotracker.hint/1"}, {"frame", hint.frame}};
  if (!info.block.empty()) doc["block"] = info.block;
  if (!info.play_id.empty()) doc["play_id"] = info.play_id;
  if (hint.pitcher) doc[RoleName(Role::kPitcher)] = BoxToJson(*hint.pitcher);
  if (hint.batter) doc[RoleName(Role::kBatter)] = BoxToJson(*hint.batter);
  WriteJsonFileAtomic(path, doc);
}

}  // namespace lego
