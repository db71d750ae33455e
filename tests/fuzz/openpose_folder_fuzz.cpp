// libFuzzer target: one entry of an OpenPose per-frame folder
// (tracker/core/openpose_io.h): PoseFrameFromOpenPoseJson on the parsed
// entry, and ReadPoses on a folder holding it. An input starting with '@'
// gives the entry's file name on its first line ("@<name>\n<json>"), so file
// names are fuzzed too; otherwise it is clip_000000000007_keypoints.json.
#include <string_view>

#include "tests/fuzz/fuzz_util.h"
#include "tracker/core/openpose_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  std::string name = "clip_000000000007_keypoints.json";
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (!text.empty() && text[0] == '@') {
    const size_t eol = text.find('\n');
    if (eol == std::string_view::npos) return 0;
    name = std::string(text.substr(1, eol - 1));
    // One plain file name inside the folder.
    if (name.empty() || name == "." || name == ".." ||
        name.find_first_of(std::string_view("/\0", 2)) != std::string::npos || name.size() > 200) {
      return 0;
    }
    data += eol + 1;
    size -= eol + 1;
  }
  if (const auto doc = fuzz::ParseJson(data, size)) {
    fuzz::ExpectOnlyInputError("PoseFrameFromOpenPoseJson",
                               [&] { PoseFrameFromOpenPoseJson(*doc, "fuzz.json", 7); });
  }
  const std::filesystem::path dir = fuzz::ScratchDir() / "openpose";
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir);
  fuzz::WriteInput(data, size, "openpose/" + name);
  fuzz::ExpectOnlyInputError("ReadPoses(folder)", [&] { ReadPoses(dir.string()); });
  return 0;
}
