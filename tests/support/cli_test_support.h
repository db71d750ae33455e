#pragma once
// What the command-line tests share: running the CLI and looking at files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace lego::test {

namespace fs = std::filesystem;

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

inline CommandResult RunCli(const std::string& args) {
  const fs::path log =
      fs::temp_directory_path() / ("lego_e2e_" + std::to_string(::getpid()) + ".log");
  const std::string cmd = std::string(LEGO_CLI_PATH) + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  r.output = ss.str();
  fs::remove(log);
  return r;
}

inline nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

inline std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline fs::path FreshDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("lego_e2e_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline size_t CountFiles(const fs::path& dir) {
  if (!fs::exists(dir)) return 0;
  size_t n = 0;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->is_regular_file()) ++n;
  }
  return n;
}

// A test suite whose tests all look at one command's result: the command runs
// once, before the first test, in a fresh folder that is removed after the
// last. Fixture names the folder (kDirName) and builds the command line from
// it (Command).
template <typename Fixture>
class CliRunOnce : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(FreshDir(Fixture::kDirName));
    result_ = new CommandResult(RunCli(Fixture::Command(dir_->string())));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete result_;
  }
  static inline fs::path* dir_ = nullptr;
  static inline CommandResult* result_ = nullptr;
};

}  // namespace lego::test
