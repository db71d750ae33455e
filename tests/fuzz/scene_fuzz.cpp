// libFuzzer target: scene files (sim/scene/scene.h), distributions included (a
// family parses as its draw 0).
#include "sim/scene/scene.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  if (const auto doc = fuzz::ParseJson(data, size)) {
    fuzz::ExpectOnlyInputError("ParseScene", [&] {
      const Scene scene = ParseScene(*doc, "fuzz.json");
      for (size_t b = 0; b < scene.blocks.size(); ++b) scene.FrameCount(b);
    });
  }
  const std::string path = fuzz::WriteInput(data, size, "scene.json");
  fuzz::ExpectOnlyInputError("LoadScene", [&] { LoadScene(path); });
  return 0;
}
