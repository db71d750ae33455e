// libFuzzer target: distribution nodes (sim/scene/scene_sampling.h), the expansion
// `legotracker sample` does; each draw is then parsed as a scene.
#include "sim/scene/scene.h"
#include "sim/scene/scene_sampling.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  const auto doc = fuzz::ParseJson(data, size);
  if (!doc) return 0;
  IsDistributionNode(*doc);
  ContainsDistribution(*doc);
  // The sample verb's seed is the document's "seed" when it has one.
  uint64_t seed = 1;
  if (doc->is_object() && doc->contains("seed") && (*doc)["seed"].is_number_unsigned()) {
    seed = (*doc)["seed"].get<uint64_t>();
  }
  for (int index : {0, 1}) {
    fuzz::ExpectOnlyInputError("SampleConcreteScene", [&] {
      const nlohmann::json concrete = SampleConcreteScene(*doc, seed, index, "fuzz.json");
      if (ContainsDistribution(concrete)) {
        std::fprintf(stderr, "fuzz: a sampled scene still holds a distribution\n");
        std::abort();
      }
      try {
        ParseScene(concrete, "fuzz.json");
      } catch (const InputError&) {
      }
    });
  }
  return 0;
}
