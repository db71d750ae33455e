// libFuzzer target: object detections (tracker/core/detections_io.h
// ReadDetections): COCO results array or legotracker.detections/1.
#include "tests/fuzz/fuzz_util.h"
#include "tracker/core/detections_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  const std::string path = fuzz::WriteInput(data, size, "detections.json");
  fuzz::ExpectOnlyInputError("ReadDetections", [&] { ReadDetections(path); });
  return 0;
}
