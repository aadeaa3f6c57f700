// Shared by the experiment tests: episodes.csv without its wall-clock columns, the part of a
// run that must be the same every time, and starting a quick run in a child process.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <set>
#include <string>

#include "core/io.h"
#include "sim/metrics.h"
#include "test_util.h"

namespace imaginav::testing {

inline std::string WithoutWallClock(const std::string& episodes_csv) {
  const CsvTable t = ParseCsv(episodes_csv, "episodes.csv");
  std::set<std::string> wall;
  for (const auto& m : sim::EpisodeMetrics())
    if (m.wall_clock) wall.insert(m.column);
  std::string out;
  for (const auto& row : t.rows) {
    for (size_t j = 0; j < row.size(); ++j)
      if (!wall.count(t.header[j])) out += row[j] + ",";
    out += "\n";
  }
  return out;
}

// Starts imaginav-experiment on experiments/quick.yaml into `out` in a child process (stderr to
// `err`, discarded by default); returns its pid.
inline pid_t StartQuick(const std::string& out, const char* jobs,
                        const std::string& err = "/dev/null") {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string bin = std::string(IMAGINAV_BIN_DIR) + "/imaginav-experiment";
    const std::string exp = SourcePath("experiments/quick.yaml");
    if (!std::freopen(err.c_str(), "w", stderr)) _exit(126);
    execl(bin.c_str(), "imaginav-experiment", "-e", exp.c_str(), "--out", out.c_str(), "--jobs",
          jobs, static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

}  // namespace imaginav::testing
