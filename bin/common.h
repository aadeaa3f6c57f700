// Flags shared by several tools.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "bin/tool.h"
#include "core/options.h"
#include "core/robot.h"
#include "sensing/semantic_laser.h"
#include "sim/episode_config.h"
#include "world/map.h"

namespace imaginav::tools {

// A flag per declared field (core/options.h), named by OptionFlag ("laser.noise_sigma" ->
// --laser-noise-sigma, as in every tool and in docs/options.md), its help with the unit and the
// range, in the help group `group`. `former` maps a field's name to a former spelling of its
// flag: an alias that warns (DeprecateFlag).
inline void AddFieldFlags(CLI::App& app, const std::vector<OptionField>& fields,
                          const std::string& group,
                          const std::map<std::string, std::string>& former = {}) {
  for (const auto& f : fields) {
    std::string flag = OptionFlag(f.name);
    const std::string current = flag;
    if (const auto it = former.find(f.name); it != former.end()) {
      flag += "," + it->second;
      DeprecateFlag(it->second, current);
    }
    std::string help = f.help + (f.unit.empty() ? "" : " [" + f.unit + "]");
    if (f.real || f.integer) help += "; " + f.range.Text();
    if (f.real) {
      CLI::Option* opt = app.add_option(flag, *f.real, help)->group(group);
      if (std::isnan(*f.real)) opt->default_str("unset");  // NaN: not overridden
    }
    if (f.integer) app.add_option(flag, *f.integer, help)->group(group);
    if (f.text) app.add_option(flag, *f.text, help)->group(group);
    if (f.choice_index)  // a typed enum: its name, checked as it is parsed
      app.add_option_function<std::string>(
             flag,
             [f, current](const std::string& name) {
               if (!f.SetName(name))
                 throw ValidationError("command line", current, name,
                                       ExpectedOneOf(name, f.choices));
             },
             help)
          ->default_str(f.Value())
          ->group(group);
    if (f.boolean) app.add_option(flag, *f.boolean, help + " (true or false)")->group(group);
  }
}

// The declared fields of `part` under `prefix` ("laser" -> laser.beams, ...), derived ones left
// out unless `derived_too`.
template <class Part>
std::vector<OptionField> FieldsOf(Part& part, const std::string& prefix, bool derived_too = false) {
  OptionTable t;
  t.Group(prefix, part);
  std::vector<OptionField> out;
  for (auto& f : t.fields())
    if (derived_too || f.derived_from.empty()) out.push_back(std::move(f));
  return out;
}

// --options-table: prints `fields` as the Markdown table of docs/options.md (key, flag, type,
// unit, range, default, meaning) and exits.
inline void AddOptionsTableFlag(CLI::App& app,
                                const std::function<std::vector<OptionField>()>& fields,
                                const std::string& what) {
  app.add_flag_callback(
      "--options-table",
      [fields] {
        std::cout << OptionsMarkdown(fields(), "field");
        throw CLI::Success();
      },
      "print " + what +
          " (key, flag, type, unit, range, default, meaning) as the Markdown table "
          "of docs/options.md, and exit");
}

// The laser's options, named as the episode's (--laser-beams, ..., --laser-noise-sigma); the
// former short spellings warn for one release.
inline const std::map<std::string, std::string>& LaserFormerFlags() {
  static const std::map<std::string, std::string> former = {{"laser.beams", "--beams"},
                                                            {"laser.angle_min", "--angle-min"},
                                                            {"laser.fov", "--fov"},
                                                            {"laser.range_min", "--range-min"},
                                                            {"laser.range_max", "--range-max"},
                                                            {"laser.noise_sigma", "--noise"}};
  return former;
}
inline void AddLaserFlags(CLI::App& app, sensing::LaserOptions& o) {
  AddFieldFlags(app, FieldsOf(o, "laser"), "Laser", LaserFormerFlags());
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
// imagination options applied over `options` except where `given(field)` says the user set them).
// `label` is the name its results carry.
struct NamedModel {
  std::string file, label;
};
inline NamedModel ResolveModel(const std::string& name, const std::string& models_dir,
                               imagination::AgentOptions& options,
                               const std::function<bool(const std::string&)>& given,
                               const std::string& field) {
  if (std::filesystem::path(name).extension() == ".pt") {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(name, ec))
      throw ValidationError("command line", field, name, "no such model file");
    return {name, std::filesystem::path(name).stem().string()};
  }
  const auto preset =
      sim::ApplyAgentPresetToImagination(name, models_dir, options, given, "command line", field);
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
