#pragma once

#include <string>

namespace lego {

// Removes registered temporary paths (staging folders, half-written files)
// when the process is stopped by SIGINT, SIGTERM or SIGHUP, then dies of that
// signal as it would have. InstallSignalCleanup() blocks those signals in the
// calling thread and starts one thread that waits for them; call it in main()
// before any other thread starts, so every later thread inherits the mask.
// Without it, registrations are kept but nothing is installed (tests,
// library users). A SIGKILL cannot be caught: OutputStage removes what a dead
// process left on the next run into the same folder.
void InstallSignalCleanup();

// Registers `path` for removal on a stopping signal while this object lives.
class SignalCleanupRegistration {
 public:
  explicit SignalCleanupRegistration(const std::string& path);
  ~SignalCleanupRegistration();
  SignalCleanupRegistration(const SignalCleanupRegistration&) = delete;
  SignalCleanupRegistration& operator=(const SignalCleanupRegistration&) = delete;

 private:
  long id_;
};

}  // namespace lego
