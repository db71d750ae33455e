#include "tracker/core/signal_cleanup.h"

#include <pthread.h>
#include <signal.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

namespace lego {
namespace {

std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}

std::map<long, std::string>& Registry() {
  static std::map<long, std::string> r;
  return r;
}

sigset_t StoppingSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

void WaitAndClean() {
  const sigset_t set = StoppingSignals();
  int sig = 0;
  if (sigwait(&set, &sig) != 0) return;
  {
    // Held to the end: no stage commits or registers while we remove.
    std::lock_guard<std::mutex> lock(RegistryMutex());
    for (const auto& [id, path] : Registry()) {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
    // Die of the signal, as the default action would have.
    signal(sig, SIG_DFL);
    pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
    raise(sig);
  }
}

}  // namespace

void InstallSignalCleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    const sigset_t set = StoppingSignals();
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread(WaitAndClean).detach();
  });
}

SignalCleanupRegistration::SignalCleanupRegistration(const std::string& path) {
  static long next_id = 0;
  std::lock_guard<std::mutex> lock(RegistryMutex());
  id_ = next_id++;
  Registry()[id_] = path;
}

SignalCleanupRegistration::~SignalCleanupRegistration() {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  Registry().erase(id_);
}

}  // namespace lego
