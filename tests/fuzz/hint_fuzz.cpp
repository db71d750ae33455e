// libFuzzer target: the start hint (tracker/core/detections_io.h
// ReadStartHint).
#include "tests/fuzz/fuzz_util.h"
#include "tracker/core/detections_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  const std::string path = fuzz::WriteInput(data, size, "hint.json");
  fuzz::ExpectOnlyInputError("ReadStartHint", [&] { ReadStartHint(path); });
  return 0;
}
