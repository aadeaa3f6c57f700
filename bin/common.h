// Flags shared by several tools.
#pragma once

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include "bin/tool.h"
#include "core/options.h"
#include "core/robot.h"
#include "sensing/semantic_laser.h"
#include "sim/episode_config.h"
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

// A model as a tool that runs the network alone (imagine, eval) names it: a model file
// path/NAME.pt, a model NAME of `models_dir`, or an agent preset that runs a model (its
// imagination options applied over `options`, `postprocess` and `precision` except where
// `given(field)` says the user set them). `label` is the name its results carry.
struct NamedModel {
  std::string file, label;
};
inline NamedModel ResolveModel(const std::string& name, const std::string& models_dir,
                               imagination::AgentOptions& options, std::string& postprocess,
                               std::string& precision,
                               const std::function<bool(const std::string&)>& given,
                               const std::string& field) {
  if (std::filesystem::path(name).extension() == ".pt") {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(name, ec))
      throw ValidationError("command line", field, name, "no such model file");
    return {name, std::filesystem::path(name).stem().string()};
  }
  const auto preset = sim::ApplyAgentPresetToImagination(name, models_dir, options, postprocess,
                                                         precision, given, "command line", field);
  const std::string runs = preset ? preset->agent : name;
  if (imagination::IsBuiltinAgent(runs))
    throw ValidationError(
        "command line", field, name,
        (preset ? "runs the built-in agent " + runs : std::string("is built in")) +
            ", not a model: this tool runs a network");
  return {imagination::ModelAgentFile(runs, models_dir, "command line", field),
          preset ? preset->name : name};
}

// Loads a map and prints its warnings (e.g. reversed clockwise polygons) to stderr.
inline world::Map LoadMap(const std::string& path) {
  world::Map m = world::Map::Load(path);
  for (const auto& w : m.warnings()) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return m;
}

}  // namespace imaginav::tools
