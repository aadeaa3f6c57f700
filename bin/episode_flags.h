// The episode options' flags, one per declared field (sim::EpisodeFields): "band.w_path" is
// --band-w-path, the same option as the experiment file's `episode: {band: {w_path: ...}}`; the
// help gives the declared unit and range.
#pragma once

#include <cmath>

#include "bin/tool.h"
#include "sim/episode_config.h"

namespace imaginav::tools {

inline void AddEpisodeFlags(CLI::App& app, sim::EpisodeOptions& o) {
  for (auto& f : sim::EpisodeFields(o)) {
    const std::string flag = sim::FlagName(f);
    std::string help = f.help + (f.unit.empty() ? "" : " [" + f.unit + "]");
    if (f.real || f.integer) help += "; " + f.range.Text();
    if (f.real) {
      CLI::Option* opt = app.add_option(flag, *f.real, help)->group("Episode options");
      if (std::isnan(*f.real)) opt->default_str("unset");  // NaN: not overridden
    }
    if (f.integer) app.add_option(flag, *f.integer, help)->group("Episode options");
    if (f.text) app.add_option(flag, *f.text, help)->group("Episode options");
    if (f.boolean)
      app.add_option(flag, *f.boolean, help + " (true or false)")->group("Episode options");
  }
}

}  // namespace imaginav::tools
