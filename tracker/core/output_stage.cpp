#include "tracker/core/output_stage.h"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <unistd.h>

#include "tracker/core/input_error.h"

namespace lego {
namespace fs = std::filesystem;

OutputStage::OutputStage(const std::string& out_dir) : out_dir_(out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir_, ec);
  if (ec || !fs::is_directory(out_dir_)) {
    throw InputError(out_dir_, "cannot create the output directory (" + ec.message() + ")");
  }
  // Unique per process and per stage, so two stages on one folder never share.
  static std::atomic<int> counter{0};
  stage_dir_ = (fs::path(out_dir_) / (".staging-" + std::to_string(::getpid()) + "-" +
                                      std::to_string(counter++)))
                   .string();
  fs::remove_all(stage_dir_, ec);
  fs::create_directories(stage_dir_, ec);
  if (ec) throw InputError(stage_dir_, "cannot create a staging directory (" + ec.message() + ")");
}

OutputStage::~OutputStage() {
  std::error_code ec;
  fs::remove_all(stage_dir_, ec);
}

std::string OutputStage::Path(const std::string& name) {
  if (std::find(names_.begin(), names_.end(), name) == names_.end()) names_.push_back(name);
  const fs::path p = fs::path(stage_dir_) / name;
  fs::create_directories(p.parent_path());
  return p.string();
}

std::string OutputStage::FinalPath(const std::string& name) const {
  return (fs::path(out_dir_) / name).string();
}

void OutputStage::Commit() {
  for (const auto& name : names_) {
    const fs::path from = fs::path(stage_dir_) / name;
    if (!fs::exists(from)) continue;
    const fs::path to = fs::path(out_dir_) / name;
    fs::create_directories(to.parent_path());
    std::error_code ec;
    fs::remove_all(to, ec);
    fs::rename(from, to);
  }
  committed_ = true;
  std::error_code ec;
  fs::remove_all(stage_dir_, ec);
}

}  // namespace lego
