// libFuzzer target: cameras.json (tracker/core/cameras_io.h).
#include "tests/fuzz/fuzz_util.h"
#include "tracker/core/cameras_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  if (const auto doc = fuzz::ParseJson(data, size)) {
    fuzz::ExpectOnlyInputError("CamerasFromJson", [&] {
      const std::vector<Camera> cameras = CamerasFromJson(*doc, "fuzz.json");
      CamerasToJson(cameras).dump();
    });
  }
  const std::string path = fuzz::WriteInput(data, size, "cameras.json");
  fuzz::ExpectOnlyInputError("ReadCamerasFile", [&] { ReadCamerasFile(path); });
  return 0;
}
