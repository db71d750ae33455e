// libFuzzer target: detection error models (eval/place/detection_error_model.h).
#include "eval/place/detection_error_model.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  if (const auto doc = fuzz::ParseJson(data, size)) {
    fuzz::ExpectOnlyInputError("DetectionErrorModel::FromJson", [&] {
      const DetectionErrorModel m = DetectionErrorModel::FromJson(*doc, "fuzz.json");
      // A parsed model answers every lookup.
      for (double r : {0.0, 1.7, 1e9}) {
        for (double b : {0.0, 5.0, 1e9}) {
          const auto e = m.Lookup(r, b);
          if (!(e.sigma_px >= 0) || !(e.detect_share >= 0 && e.detect_share <= 1)) std::abort();
        }
      }
    });
  }
  return 0;
}
