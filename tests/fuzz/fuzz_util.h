#pragma once

// Shared by the libFuzzer targets in tests/fuzz/: the readers take paths, so
// each input is also written to a per-process temporary file, and a reader
// may fail only with lego::InputError (what the CLI reports as a user error,
// exit code 2). Any other exception escaping a pure parse would be an
// "internal error" and aborts the target, so libFuzzer records the input.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <typeinfo>

#include "tracker/core/input_error.h"

namespace lego::fuzz {

// A folder of this process's own under $TMPDIR, else /dev/shm (memory: an
// input written to ext4 costs ~1 ms, more than most parses), else /tmp;
// removed at exit (not after a crash: libFuzzer has then saved the input).
inline const std::filesystem::path& ScratchDir() {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      std::error_code ec;
      std::filesystem::path base = "/dev/shm";
      if (std::getenv("TMPDIR") || !std::filesystem::is_directory(base, ec)) {
        base = std::filesystem::temp_directory_path();
      }
      path = base / ("lego_fuzz_" + std::to_string(::getpid()));
      std::filesystem::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

// Writes the input to `name` inside ScratchDir() (replacing it) and returns
// the path.
inline std::string WriteInput(const uint8_t* data, size_t size, const std::string& name) {
  const std::filesystem::path p = ScratchDir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", p.c_str());
    std::abort();
  }
  return p.string();
}

// The input as JSON, or nullopt when it is not JSON (without exceptions).
inline std::optional<nlohmann::json> ParseJson(const uint8_t* data, size_t size) {
  nlohmann::json doc = nlohmann::json::parse(data, data + size, nullptr, false);
  if (doc.is_discarded()) return std::nullopt;
  return doc;
}

// Runs `read`; InputError is the expected failure, anything else aborts.
template <class F>
void ExpectOnlyInputError(const char* what, F&& read) {
  try {
    read();
  } catch (const lego::InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: %s let a %s escape instead of lego::InputError: %s\n", what,
                 typeid(e).name(), e.what());
    std::abort();
  }
}

}  // namespace lego::fuzz
