// The shared frame of every imaginav command-line tool: CLI11 flags, options from a YAML file
// (--config; flags override it), one-line errors with exit status 2 for bad input, and the
// resolved options written next to every result. Only bin/ sees CLI11: the libraries describe
// their options as tables (e.g. sim::EpisodeFields) and the tools turn them into flags.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "core/progress.h"
#include "core/version.h"

namespace imaginav {

// Parses argv and runs body. Returns the process exit status: 0 on success (and for --help),
// 2 for bad input (flags, files, options), 1 for an internal error.
int RunTool(CLI::App& app, int argc, char** argv, const std::function<void()>& body);
// The same for a body that returns its own exit status (e.g. 3: incomplete results).
int RunToolWithStatus(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

// YAML text describing the run: the tool, the git revision and every resolved option.
std::string RunMetadataYaml(const CLI::App& app);

}  // namespace imaginav
