// libFuzzer target: tracker options (tracker/pipeline/tracker_options.h).
#include "tests/fuzz/fuzz_util.h"
#include "tracker/pipeline/tracker_options.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  if (const auto doc = fuzz::ParseJson(data, size)) {
    fuzz::ExpectOnlyInputError("TrackerOptionsFromJson", [&] {
      const TrackerOptions options = TrackerOptionsFromJson(*doc, "fuzz.json");
      TrackerOptionsToJson(options).dump();
    });
  }
  const std::string path = fuzz::WriteInput(data, size, "tracker_options.json");
  fuzz::ExpectOnlyInputError("ReadTrackerOptionsFile", [&] { ReadTrackerOptionsFile(path); });
  return 0;
}
