// libFuzzer target: tuning spaces (eval/tune/tune_space.h).
#include "eval/tune/tune_space.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  if (const auto doc = fuzz::ParseJson(data, size)) {
    fuzz::ExpectOnlyInputError("TuneSpaceFromJson", [&] {
      TuneSpace s = TuneSpaceFromJson(*doc, "fuzz.json");
      s.grid_steps = 2;  // bound the grid's size
      double points = 1;
      for (const auto& p : s.parameters) {
        points *= p.type == TuneParameter::Type::kChoice ? double(p.values.size()) : 2.0;
      }
      if (points <= 256) {
        for (const auto& p : s.GridPoints()) s.OverlayAt(p).dump();
      }
      for (const auto& p : s.RandomPoints(3, 1)) s.OverlayAt(p).dump();
    });
  }
  const std::string path = fuzz::WriteInput(data, size, "space.json");
  fuzz::ExpectOnlyInputError("ReadTuneSpace", [&] { ReadTuneSpace(path); });
  return 0;
}
