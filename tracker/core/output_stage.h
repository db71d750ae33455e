#pragma once

#include <string>
#include <vector>

namespace lego {

// Collects a job's output files under a hidden staging folder inside the
// output directory and moves them into place only on Commit(). If the job
// fails (an exception unwinds past the stage), the staging folder is removed,
// so a failed run never leaves files that look like a finished result.
class OutputStage {
 public:
  explicit OutputStage(const std::string& out_dir);
  ~OutputStage();
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;

  // Path to write `name` (a file name relative to out_dir) to while staging.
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
};

}  // namespace lego
