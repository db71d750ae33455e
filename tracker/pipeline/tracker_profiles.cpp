#include "tracker/pipeline/tracker_profiles.h"

#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/embedded_tracker_profiles.h"

namespace lego {

std::vector<std::string> TrackerProfileNames() { return {"default", "paper"}; }

nlohmann::json TrackerProfileDocument(const std::string& name, const std::string& where) {
  const char* text = nullptr;
  if (name == "default") text = kEmbeddedDefaultProfile;
  if (name == "paper") text = kEmbeddedPaperProfile;
  if (!text) {
    std::string names;
    for (const std::string& n : TrackerProfileNames()) {
      names += (names.empty() ? "\"" : ", \"") + n + "\"";
    }
    throw InputError(where, "unknown tracker profile \"" + name + "\"; expected one of " + names);
  }
  return ParseJsonText(text, "scenes/profiles/" + name + ".json (compiled in)");
}

}  // namespace lego
