// libFuzzer target: truth.json (sim/truth/truth.h).
#include "sim/truth/truth.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  if (const auto doc = fuzz::ParseJson(data, size)) {
    fuzz::ExpectOnlyInputError("TruthFromJson", [&] {
      const Truth truth = TruthFromJson(*doc, "fuzz.json");
      for (size_t b = 0; b < truth.blocks.size(); ++b) {
        for (const EventTruth& e : truth.events) EventFrame(truth, b, e.name);
      }
    });
  }
  const std::string path = fuzz::WriteInput(data, size, "truth.json");
  fuzz::ExpectOnlyInputError("ReadTruthFile", [&] { ReadTruthFile(path); });
  return 0;
}
