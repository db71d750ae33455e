// libFuzzer target: track.json (tracker/pipeline/track_result.h).
#include "tests/fuzz/fuzz_util.h"
#include "tracker/pipeline/track_result.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  if (const auto doc = fuzz::ParseJson(data, size)) {
    fuzz::ExpectOnlyInputError("TrackResultFromJson",
                               [&] { TrackResultFromJson(*doc, "fuzz.json"); });
  }
  const std::string path = fuzz::WriteInput(data, size, "track.json");
  fuzz::ExpectOnlyInputError("ReadTrackFile", [&] { ReadTrackFile(path); });
  return 0;
}
