// libFuzzer target: a COCO-17 keypoint results file (a JSON array of
// {"image_id", "keypoints", "score"}), read by tracker/core/openpose_io.h
// ReadPoses. COCO-18 people (OpenPose's 18-triple layout) are fuzzed by the
// openpose targets.
#include "tests/fuzz/fuzz_util.h"
#include "tracker/core/openpose_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  const std::string path = fuzz::WriteInput(data, size, "keypoints.json");
  fuzz::ExpectOnlyInputError("ReadPoses(COCO)", [&] {
    const std::vector<PoseFrame> frames = ReadPoses(path);
    for (const PoseFrame& f : frames) {
      for (const PersonPose& p : f.people) TorsoLegBox(p);
    }
  });
  return 0;
}
