// Flags shared by several tools.
#pragma once

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "bin/tool.h"
#include "core/options.h"
#include "core/robot.h"
#include "sensing/semantic_laser.h"
#include "world/map.h"

namespace imaginav::tools {

inline void AddLaserFlags(CLI::App& app, sensing::LaserOptions& o) {
  app.add_option("--beams", o.beams, "number of beams");
  app.add_option("--angle-min", o.angle_min, "first beam relative to the heading [rad]");
  app.add_option("--fov", o.fov, "angular range [rad]");
  app.add_option("--range-min", o.range_min, "minimum range [m]");
  app.add_option("--range-max", o.range_max, "maximum range [m]");
  app.add_option("--noise", o.noise_sigma, "Gaussian range noise sigma [m]");
}

// More workers than cores only add memory (each loads its own models): capped, with a warning.
inline int CapJobs(int jobs, const char* flag) {
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (jobs <= cores) return jobs;
  std::fprintf(stderr, "warning: %s %d capped at the %d cores of this machine\n", flag, jobs,
               cores);
  return cores;
}

// The folder where a tool finds model agents: `given` when set; else models/ in the current
// folder when there is one; else the repository's models/ (the shipped models, from anywhere).
inline std::string ModelsDir(const std::string& given) {
  if (!given.empty()) return given;
  std::error_code ec;
  if (std::filesystem::is_directory("models", ec)) return "models";
  return std::string(IMAGINAV_SOURCE_DIR) + "/models";
}

// The object catalog a tool uses: `given` when set; else maps/objects.yaml in the current folder
// when there is one; else the repository's (so generate and import work from anywhere).
inline std::string CatalogPath(const std::string& given) {
  if (!given.empty()) return given;
  std::error_code ec;
  if (std::filesystem::is_regular_file("maps/objects.yaml", ec)) return "maps/objects.yaml";
  return std::string(IMAGINAV_SOURCE_DIR) + "/maps/objects.yaml";
}

// Loads a map and prints its warnings (e.g. reversed clockwise polygons) to stderr.
inline world::Map LoadMap(const std::string& path) {
  world::Map m = world::Map::Load(path);
  for (const auto& w : m.warnings()) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return m;
}

}  // namespace imaginav::tools
