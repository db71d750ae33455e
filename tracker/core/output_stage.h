#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tracker/core/signal_cleanup.h"

namespace lego {

// `name` resolved inside `out_dir`: it must be a relative path of ordinary
// components (no "", ".", ".." or root), so the result lies inside out_dir
// whatever the name says. Throws InputError naming `name` otherwise. Every
// file a job writes into an output directory is named through this.
std::filesystem::path PathInside(const std::string& out_dir, const std::string& name);

// Collects a job's output files under a hidden staging folder inside the
// output directory and moves them into place only on Commit(). If the job
// fails (an exception unwinds past the stage), the staging folder is removed,
// so a failed run never leaves files that look like a finished result; a
// stopping signal removes it too (tracker/core/signal_cleanup.h), and the
// staging folders of processes that died (kill -9) are removed by the next
// stage opened on the same output directory.
class OutputStage {
 public:
  explicit OutputStage(const std::string& out_dir);
  ~OutputStage();
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;

  // Path to write `name` (a file name relative to out_dir, PathInside) to
  // while staging; its folder exists.
  std::string Path(const std::string& name);
  // Final path of `name` after Commit().
  std::string FinalPath(const std::string& name) const;
  // Moves every staged file to out_dir (replacing older ones) and removes the
  // staging folder.
  void Commit();

 private:
  std::string out_dir_;
  std::string stage_dir_;
  std::vector<std::string> names_;
  bool committed_ = false;
  std::unique_ptr<SignalCleanupRegistration> cleanup_;
};

// Files written to several places (e.g. a track file and overlay videos)
// that must appear together or not at all: each is written under a temporary
// name beside its final one, and Commit() renames them all. Uncommitted
// temporaries are removed when the stage is destroyed or a stopping signal
// arrives.
class FileSetStage {
 public:
  FileSetStage() = default;
  ~FileSetStage();
  FileSetStage(const FileSetStage&) = delete;
  FileSetStage& operator=(const FileSetStage&) = delete;

  // The temporary path to write `final_path` to. Creates its folder and
  // checks it is writable now, so a bad output path fails before any long
  // work (InputError naming the path).
  std::string Path(const std::string& final_path);
  void Commit();

 private:
  struct Entry {
    std::string temp, final_path;
    std::unique_ptr<SignalCleanupRegistration> cleanup;
  };
  std::vector<Entry> entries_;
};

}  // namespace lego
