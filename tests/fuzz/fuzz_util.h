// Shared by the libFuzzer targets: each input is written to a file beside the shipped maps (so
// that relative catalog and map paths resolve), handed to a loader, and every InputError is an
// expected outcome; anything else (another exception, a crash, a sanitizer report) is a finding.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"

namespace imaginav::fuzz {

// A scratch tree: <root>/maps -> the source maps, <root>/models -> the shipped models,
// <root>/objects.yaml -> the catalog (so `catalog: ../objects.yaml` resolves from <root>/sub/),
// and <root>/experiments/, <root>/sub/, <root>/data/ for the inputs.
inline const std::string& Root() {
  static const std::string root = [] {
    namespace fs = std::filesystem;
    const fs::path r = fs::temp_directory_path() / ("imaginav_fuzz_" + std::to_string(getpid()));
    fs::create_directories(r / "experiments");
    fs::create_directories(r / "data");
    fs::create_directories(r / "sub");
    std::error_code ec;
    fs::create_directory_symlink(IMAGINAV_SOURCE_DIR "/maps", r / "maps", ec);
    fs::create_directory_symlink(IMAGINAV_SOURCE_DIR "/models", r / "models", ec);
    fs::create_symlink(IMAGINAV_SOURCE_DIR "/maps/objects.yaml", r / "objects.yaml", ec);
    return r.string();
  }();
  return root;
}

inline std::string WriteInput(const std::string& rel, const uint8_t* data, size_t size) {
  const std::string path = Root() + "/" + rel;
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

template <typename F>
void Expect(F&& load) {
  try {
    load();
  } catch (const InputError&) {
    // The contract: bad input is a typed error naming the file.
  }
}

}  // namespace imaginav::fuzz
