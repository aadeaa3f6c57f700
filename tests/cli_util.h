// Running the command-line tools as subprocesses in tests, and the bad-input contract: exit
// status 2, exactly one error line naming the file and field, nothing written.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/io.h"
#include "test_util.h"

namespace imaginav::testing {

struct ToolRun {
  int status;
  std::string err;
};

// Runs build/bin/imaginav-<tool> <args> from the source folder; stderr is captured.
inline ToolRun RunTool(const std::string& tool, const std::string& args, const TempDir& tmp) {
  const std::string err_file = tmp.File("stderr.txt");
  const std::string cmd = "cd " + std::string(IMAGINAV_SOURCE_DIR) + " && " +
                          std::string(IMAGINAV_BIN_DIR) + "/imaginav-" + tool + " " + args +
                          " > /dev/null 2> " + err_file;
  const int raw = std::system(cmd.c_str());
  ToolRun r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ReadFile(err_file)};
  std::filesystem::remove(err_file);
  return r;
}

inline int Lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

inline void ExpectBadInput(const std::string& tool, const std::string& args, const TempDir& tmp,
                           const std::string& out, const std::vector<std::string>& fragments) {
  const ToolRun r = RunTool(tool, args, tmp);
  EXPECT_EQ(r.status, 2) << tool << " " << args << "\n" << r.err;
  EXPECT_EQ(Lines(r.err), 1) << tool << " " << args << "\n" << r.err;
  for (const auto& f : fragments)
    EXPECT_NE(r.err.find(f), std::string::npos) << tool << " " << args << "\n" << r.err;
  namespace fs = std::filesystem;
  EXPECT_FALSE(fs::exists(out) && fs::is_directory(out) && !fs::is_empty(out))
      << "output written for: " << tool << " " << args;
}

}  // namespace imaginav::testing
