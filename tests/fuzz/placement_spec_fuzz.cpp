// libFuzzer target: placement specs (eval/place/placement_spec.h).
#include "eval/place/placement_spec.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  if (const auto doc = fuzz::ParseJson(data, size)) {
    fuzz::ExpectOnlyInputError("PlacementSpecFromJson", [&] {
      const PlacementSpec spec = PlacementSpecFromJson(*doc, "fuzz.json");
      // The mount points of a parsed spec, on a flat stadium.
      size_t points = 0;
      for (const MountRegion& r : spec.mounts) {
        points += MountPoints(r, [](double, double) { return 0.0; }).size();
      }
      (void)points;
    });
  }
  const std::string path = fuzz::WriteInput(data, size, "placement.json");
  fuzz::ExpectOnlyInputError("LoadPlacementSpec", [&] { LoadPlacementSpec(path); });
  return 0;
}
