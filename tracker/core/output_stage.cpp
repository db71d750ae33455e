#include "tracker/core/output_stage.h"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <fstream>

#include "tracker/core/input_error.h"
#include "tracker/core/signal_cleanup.h"

namespace lego {
namespace fs = std::filesystem;
namespace {

constexpr const char* kStagingPrefix = ".staging-";

// Removes `.staging-<pid>-<n>` folders in `out_dir` whose process is gone.
void RemoveStaleStages(const fs::path& out_dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(out_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kStagingPrefix, 0) != 0) continue;
    const std::string rest = name.substr(std::string(kStagingPrefix).size());
    const size_t dash = rest.find('-');
    if (dash == 0 || dash == std::string::npos) continue;
    if (rest.find_first_not_of("0123456789") != dash) continue;
    const long pid = std::stol(rest.substr(0, dash));
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive
    std::error_code ignored;
    fs::remove_all(entry.path(), ignored);
  }
}

void CreateFolder(const fs::path& dir, const std::string& what) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(dir.string(), "cannot create " + what + " (" +
                                       (ec ? ec.message() : "a file is in the way") +
                                       "); expected a writable folder");
  }
}

}  // namespace

fs::path PathInside(const std::string& out_dir, const std::string& name) {
  const fs::path relative(name);
  bool ok = !name.empty() && relative.is_relative() && !relative.has_root_name();
  for (const fs::path& part : relative) {
    const std::string p = part.string();
    if (p.empty() || p == "." || p == "..") ok = false;
  }
  if (!ok) {
    throw InputError(name, "expected a relative file name inside the output folder " + out_dir +
                               " (no '..', '.', empty or absolute parts)");
  }
  return fs::path(out_dir) / relative;
}

OutputStage::OutputStage(const std::string& out_dir) : out_dir_(out_dir) {
  CreateFolder(out_dir_, "the output directory");
  RemoveStaleStages(out_dir_);
  // Unique per process and per stage, so two stages on one folder never share.
  static std::atomic<int> counter{0};
  stage_dir_ =
      (fs::path(out_dir_) / fmt::format("{}{}-{}", kStagingPrefix, ::getpid(), counter++)).string();
  std::error_code ec;
  fs::remove_all(stage_dir_, ec);
  cleanup_ = std::make_unique<SignalCleanupRegistration>(stage_dir_);
  CreateFolder(stage_dir_, "a staging directory");
}

OutputStage::~OutputStage() {
  std::error_code ec;
  fs::remove_all(stage_dir_, ec);
}

std::string OutputStage::Path(const std::string& name) {
  const fs::path p = PathInside(stage_dir_, name);
  if (std::find(names_.begin(), names_.end(), name) == names_.end()) names_.push_back(name);
  CreateFolder(p.parent_path(), "a staging folder");
  return p.string();
}

std::string OutputStage::FinalPath(const std::string& name) const {
  return PathInside(out_dir_, name).string();
}

void OutputStage::Commit() {
  for (const auto& name : names_) {
    const fs::path from = PathInside(stage_dir_, name);
    if (!fs::exists(from)) continue;
    const fs::path to = PathInside(out_dir_, name);
    CreateFolder(to.parent_path(), "an output folder");
    std::error_code ec;
    fs::remove_all(to, ec);
    fs::rename(from, to, ec);
    if (ec)
      throw InputError(to.string(), "cannot move the output into place (" + ec.message() + ")");
  }
  committed_ = true;
  std::error_code ec;
  fs::remove_all(stage_dir_, ec);
}

FileSetStage::~FileSetStage() {
  for (const Entry& e : entries_) {
    std::error_code ec;
    fs::remove(e.temp, ec);
  }
}

std::string FileSetStage::Path(const std::string& final_path) {
  const fs::path target(final_path);
  if (target.filename().empty() || target.filename() == "." || target.filename() == "..") {
    throw InputError(final_path, "expected a file path, not a folder");
  }
  std::error_code ec;
  if (fs::is_directory(target, ec))
    throw InputError(final_path, "is a directory; expected a file path");
  if (target.has_parent_path()) CreateFolder(target.parent_path(), "the output's folder");
  static std::atomic<int> counter{0};
  Entry e;
  e.final_path = final_path;
  // Hidden, and with the final extension (writers pick the format by it).
  e.temp = (target.parent_path() / fmt::format(".{}.partial-{}-{}{}", target.stem().string(),
                                               ::getpid(), counter++, target.extension().string()))
               .string();
  e.cleanup = std::make_unique<SignalCleanupRegistration>(e.temp);
  {
    std::ofstream probe(e.temp, std::ios::binary | std::ios::trunc);
    if (!probe) throw InputError(final_path, "cannot write here; expected a writable file path");
  }
  entries_.push_back(std::move(e));
  return entries_.back().temp;
}

void FileSetStage::Commit() {
  for (const Entry& e : entries_) {
    std::error_code ec;
    fs::rename(e.temp, e.final_path, ec);
    if (ec) {
      throw InputError(e.final_path, "cannot move the output into place (" + ec.message() + ")");
    }
  }
  entries_.clear();
}

}  // namespace lego
