// The episode options' flags, one per declared field (sim::EpisodeFields): "band.w_path" is
// --band-w-path, the same option as the experiment file's `episode: {band: {w_path: ...}}`; the
// help gives the declared unit and range.
#pragma once

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "bin/common.h"
#include "bin/tool.h"
#include "sim/episode_config.h"

namespace imaginav::tools {

inline void AddEpisodeFlags(CLI::App& app, sim::EpisodeOptions& o) {
  AddFieldFlags(app, sim::EpisodeFields(o), "Episode options");
}

// Whether the user gave an episode option's flag (on the command line or in the --config file).
inline std::function<bool(const std::string&)> GivenEpisodeFlag(const CLI::App& app) {
  return [&app](const std::string& field) { return app.count(OptionFlag(field)) > 0; };
}

// The resolved value of each episode option as its flag's text (without dashes), for run.yaml:
// what ran, presets applied, so that the run.yaml reruns as written. An unset NaN is left out.
inline std::map<std::string, std::string> ResolvedEpisodeFlags(sim::EpisodeOptions o) {
  std::map<std::string, std::string> out;
  for (const auto& f : sim::EpisodeFields(o)) {
    if (f.real && std::isnan(*f.real)) continue;
    out[sim::FlagName(f).substr(2)] = sim::FieldText(f);
  }
  return out;
}

}  // namespace imaginav::tools
