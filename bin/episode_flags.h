// The episode options' flags, one per field of sim::EpisodeFields: "band.w_path" is
// --band-w-path, the same option as the experiment file's `episode: {band: {w_path: ...}}`.
#pragma once

#include "bin/tool.h"
#include "sim/episode_config.h"

namespace imaginav::tools {

inline void AddEpisodeFlags(CLI::App& app, sim::EpisodeOptions& o) {
  for (auto& f : sim::EpisodeFields(o)) {
    const std::string flag = sim::FlagName(f);
    if (f.real) app.add_option(flag, *f.real, f.help)->group("Episode options");
    if (f.integer) app.add_option(flag, *f.integer, f.help)->group("Episode options");
    if (f.text) app.add_option(flag, *f.text, f.help)->group("Episode options");
    if (f.boolean)
      app.add_option(flag, *f.boolean, f.help + " (true or false)")->group("Episode options");
  }
}

}  // namespace imaginav::tools
