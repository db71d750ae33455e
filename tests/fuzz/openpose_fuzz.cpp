// libFuzzer target: an OpenPose file (tracker/core/openpose_io.h ReadPoses):
// a legotracker.openpose/1 file, or one OpenPose per-frame file on its own
// (read twice: under a plain name, and under a <name>_<frame:012d>_keypoints
// name that gives its frame number).
#include "tests/fuzz/fuzz_util.h"
#include "tracker/core/openpose_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  for (const char* name : {"poses.json", "clip_000000000042_keypoints.json"}) {
    const std::string path = fuzz::WriteInput(data, size, name);
    fuzz::ExpectOnlyInputError("ReadPoses", [&] {
      OpenPoseFileInfo info;
      ReadPoses(path, &info);
    });
  }
  return 0;
}
