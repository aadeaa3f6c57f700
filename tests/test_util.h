// Helpers shared by the test binaries: paths into the source tree and scratch folders.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace imaginav::testing {

inline std::string SourcePath(const std::string& rel) {
  return std::string(IMAGINAV_SOURCE_DIR) + "/" + rel;
}

// The contents of a file of the source tree ("" when it is missing).
inline std::string ReadSource(const std::string& rel) {
  std::ifstream in(SourcePath(rel));
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A fresh scratch folder per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("imaginav_" + std::string(info ? info->test_suite_name() : "t") + "_" +
             std::string(info ? info->name() : "x") + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string path() const { return path_.string(); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string p = File(name);
    std::filesystem::create_directories(std::filesystem::path(p).parent_path());
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

inline const char* kAllMaps[] = {"maps/train/scenario1.yaml", "maps/train/scenario2.yaml",
                                 "maps/train/scenario3.yaml", "maps/train/scenario4.yaml",
                                 "maps/train/scenario5.yaml", "maps/test/scenario6.yaml",
                                 "maps/test/scenario7.yaml",  "maps/test/scenario8.yaml"};

}  // namespace imaginav::testing
