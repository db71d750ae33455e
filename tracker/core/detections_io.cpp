#include "tracker/core/detections_io.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"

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
      return "coco_" + std::to_string(id);
  }
}

// COCO's class names mapped onto the tracker's short ones.
std::string NormalizeCategory(const std::string& name) {
  if (name == "baseball bat") return "bat";
  if (name == "baseball glove") return "glove";
  if (name == "sports ball") return "ball";
  return name;
}

Detection DetectionFromJson(const JsonView& v) {
  if (!v.value().is_object()) {
    throw InputError(v.Where(),
                     std::string("expected a detection object, got ") + v.value().type_name());
  }
  Detection d;
  const char* frame_key = v.Has("frame") ? "frame" : "image_id";
  d.frame = v.Int(frame_key);
  if (d.frame < 0)
    v.Fail(frame_key, "expected a frame number >= 0, got " + std::to_string(d.frame));
  if (v.Has("category")) {
    d.category = NormalizeCategory(v.String("category"));
    if (d.category.empty()) v.Fail("category", "expected a non-empty category name");
  } else {
    d.category = CategoryFromCocoId(v.Int("category_id"));
  }
  const std::vector<double> bbox = v.Doubles("bbox", 4);
  if (bbox[2] < 0) v.Fail("bbox/2", "expected a width >= 0, got " + std::to_string(bbox[2]));
  if (bbox[3] < 0) v.Fail("bbox/3", "expected a height >= 0, got " + std::to_string(bbox[3]));
  d.box = {bbox[0], bbox[1], bbox[0] + bbox[2], bbox[1] + bbox[3]};
  d.score = v.Double("score");
  if (d.score < 0 || d.score > 1) {
    v.Fail("score", "expected a score in [0, 1], got " + std::to_string(d.score));
  }
  return d;
}

nlohmann::json BoxToJson(const PixelBox& b) {
  return {{"left", b.left}, {"top", b.top}, {"right", b.right}, {"bottom", b.bottom}};
}

PixelBox BoxFromJson(const JsonView& v) {
  for (auto it = v.value().begin(); it != v.value().end(); ++it) {
    if (it.key() != "left" && it.key() != "top" && it.key() != "right" && it.key() != "bottom") {
      v.Fail(it.key(), "unknown key; expected only left, top, right, bottom");
    }
  }
  PixelBox b{v.Double("left"), v.Double("top"), v.Double("right"), v.Double("bottom")};
  if (!(b.right > b.left)) {
    v.Fail("right", "expected right > left (" + std::to_string(b.left) + "), got " +
                        std::to_string(b.right));
  }
  if (!(b.bottom > b.top)) {
    v.Fail("bottom", "expected bottom > top (" + std::to_string(b.top) + "), got " +
                         std::to_string(b.bottom));
  }
  return b;
}

}  // namespace

std::vector<Detection> ReadDetections(const std::string& path) {
  const nlohmann::json doc = ReadJsonFile(path);
  const JsonView root(doc, path);
  JsonView list = root;
  if (doc.is_object()) {
    root.RequireFormat("legotracker.detections/1");
    list = root.Array("detections");
  } else if (!doc.is_array()) {
    throw InputError(root.Where(), std::string("expected a COCO results array or a "
                                               "legotracker.detections/1 object, got ") +
                                       doc.type_name());
  }
  std::vector<Detection> out;
  out.reserve(list.Size());
  for (size_t i = 0; i < list.Size(); ++i) out.push_back(DetectionFromJson(list.Element(i)));
  std::stable_sort(out.begin(), out.end(),
                   [](const Detection& a, const Detection& b) { return a.frame < b.frame; });
  return out;
}

void WriteDetectionsFile(const std::string& path, const std::vector<Detection>& detections,
                         const std::string& block) {
  nlohmann::json list = nlohmann::json::array();
  for (const Detection& d : detections) {
    list.push_back({{"frame", d.frame},
                    {"category", d.category},
                    {"bbox", {d.box.left, d.box.top, d.box.Width(), d.box.Height()}},
                    {"score", d.score}});
  }
  WriteJsonFileAtomic(
      path,
      {{"format", "legotracker.detections/1"}, {"block", block}, {"detections", std::move(list)}},
      -1);
}

StartHint ReadStartHint(const std::string& path) {
  const nlohmann::json doc = ReadJsonFile(path);
  const JsonView root(doc, path);
  if (!doc.is_object()) {
    throw InputError(root.Where(),
                     std::string("expected a start hint object, got ") + doc.type_name());
  }
  static const std::set<std::string> kKeys = {"format", "frame",   "pitcher",
                                              "batter", "Pitcher", "Batter"};
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (!kKeys.count(it.key())) {
      root.Fail(it.key(), "unknown key; expected format, frame, pitcher, batter");
    }
  }
  if (root.Has("format")) root.RequireFormat("legotracker.hint/1");
  StartHint hint;
  hint.frame = root.Int("frame", 0);
  if (hint.frame < 0)
    root.Fail("frame", "expected a frame number >= 0, got " + std::to_string(hint.frame));
  // The paper's metadata capitalizes the roles; either spelling, not both.
  auto role = [&](const std::string& lower, const std::string& upper) -> std::optional<PixelBox> {
    if (root.Has(lower) && root.Has(upper)) {
      root.Fail(upper, "expected either \"" + lower + "\" or \"" + upper + "\", not both");
    }
    if (root.Has(lower)) return BoxFromJson(root.Object(lower));
    if (root.Has(upper)) return BoxFromJson(root.Object(upper));
    return std::nullopt;
  };
  hint.pitcher = role("pitcher", "Pitcher");
  hint.batter = role("batter", "Batter");
  if (!hint.pitcher && !hint.batter) {
    throw InputError(root.Where(),
                     "expected a \"pitcher\" or a \"batter\" box (or both), got neither");
  }
  return hint;
}

void WriteStartHintFile(const std::string& path, const StartHint& hint) {
  nlohmann::json doc = {{"format", "legotracker.hint/1"}, {"frame", hint.frame}};
  if (hint.pitcher) doc["pitcher"] = BoxToJson(*hint.pitcher);
  if (hint.batter) doc["batter"] = BoxToJson(*hint.batter);
  WriteJsonFileAtomic(path, doc);
}

}  // namespace lego
