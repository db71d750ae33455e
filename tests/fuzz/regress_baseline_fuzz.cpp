// libFuzzer target: regression baselines (eval/regress/regression_gate.h).
#include "eval/regress/regression_gate.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  if (const auto doc = fuzz::ParseJson(data, size)) {
    fuzz::ExpectOnlyInputError("GateBaselineFromJson", [&] {
      const GateBaseline b = GateBaselineFromJson(*doc, "fuzz.json");
      std::vector<GateMetric> now;
      for (const auto& e : b.entries) now.push_back(e.metric);
      const GateResult r = CompareWithBaseline(b, now);
      FormatGateResult(r, true);
      b.ToJson().dump();
    });
  }
  const std::string path = fuzz::WriteInput(data, size, "baseline.json");
  fuzz::ExpectOnlyInputError("ReadGateBaseline", [&] { ReadGateBaseline(path); });
  return 0;
}
