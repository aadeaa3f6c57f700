// Shared by the experiment tests: episodes.csv without its wall-clock columns, the part of a
// run that must be the same every time.
#pragma once

#include <string>

#include "core/io.h"

namespace imaginav::testing {

inline std::string WithoutWallClock(const std::string& episodes_csv) {
  const CsvTable t = ParseCsv(episodes_csv, "episodes.csv");
  std::string out;
  for (const auto& row : t.rows) {
    for (size_t j = 0; j < row.size(); ++j)
      if (t.header[j].rfind("cycle_ms", 0) != 0) out += row[j] + ",";
    out += "\n";
  }
  return out;
}

}  // namespace imaginav::testing
