// libFuzzer target: ablation plans (eval/ablate/ablation_plan.h).
#include "eval/ablate/ablation_plan.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  if (const auto doc = fuzz::ParseJson(data, size)) {
    fuzz::ExpectOnlyInputError("AblationPlanFromJson",
                               [&] { AblationPlanFromJson(*doc, "fuzz.json"); });
  }
  return 0;
}
