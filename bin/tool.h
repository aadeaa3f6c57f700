// The shared frame of every imaginav command-line tool: CLI11 flags, options from a YAML file
// (--config; flags override it), one-line errors with exit status 2 for bad input, and the
// resolved options written next to every result. Only bin/ sees CLI11: the libraries describe
// their options as tables (e.g. sim::EpisodeFields) and the tools turn them into flags.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>

#include "core/progress.h"
#include "core/version.h"

namespace imaginav {

// Parses argv and runs body. Returns the process exit status: 0 on success (and for --help),
// 2 for bad input (flags, files, options), 1 for an internal error.
int RunTool(CLI::App& app, int argc, char** argv, const std::function<void()>& body);
// The same for a body that returns its own exit status (e.g. 3: incomplete results).
int RunToolWithStatus(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

// Former spellings of options, kept one release: `old` (e.g. "--noise") is an alias of
// `current` ("--laser-noise-sigma"); RunTool prints one warning line naming both when a command
// line or --config file uses it.
void DeprecateFlag(const std::string& old, const std::string& current);

// YAML text describing the run: the tool, the git revision and every resolved option; an option
// named in `resolved` (its long name without dashes) is written with that value instead of the
// one given (e.g. the episode options after an agent preset). With `absolute_paths`, the files
// and folders given are written by their absolute paths, so that the run.yaml reruns as --config
// from any folder (a --config file's relative paths are relative to that file).
std::string RunMetadataYaml(const CLI::App& app,
                            const std::map<std::string, std::string>& resolved = {},
                            bool absolute_paths = false);

}  // namespace imaginav
