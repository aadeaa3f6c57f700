// The episode options as named fields, shared by the tools' flags and the experiment files'
// `episode:` overrides: one table, so a flag and a YAML key always mean the same option.
// Names are the option's C++ name, nested groups joined by a dot ("band.w_path"); the flag is the
// name with '.' and '_' turned into '-' ("--band-w-path", bin/episode_flags.h).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/yaml_reader.h"
#include "imagination/agent.h"
#include "sim/episode_options.h"

namespace imaginav::sim {

// A settable episode option: a declared field (core/options.h) of the episode or one of its parts.
using EpisodeField = OptionField;

// The episode's options, in declaration order: every declared field but the derived ones.
std::vector<EpisodeField> EpisodeFields(EpisodeOptions& o);
// The fields set from other options (EpisodeOptions::Resolve), for the documentation.
std::vector<EpisodeField> DerivedEpisodeFields(EpisodeOptions& o);

// The Markdown tables of docs/options.md: every option (experiment key, flag, kind, unit, range
// or choices, default and meaning, in declaration order), then the derived fields.
std::string EpisodeOptionsTable();

// A field's flag: "--" and its name with '.' and '_' as '-' ("band.w_path" -> --band-w-path).
std::string FlagName(const EpisodeField& f);

// A field's value as text: FormatDouble for numbers, true/false for booleans.
std::string FieldText(const EpisodeField& f);

// Applies a YAML mapping of overrides (nested maps or dotted keys); unknown keys fail naming
// them. Validate() afterwards.
void ApplyEpisodeYaml(const YamlReader& node, EpisodeOptions& o);

// When `agent` names an agent preset (imagination::FindAgentPreset), applies its `episode:`
// options over `o` and returns the preset; else returns nullopt and leaves `o` as it is. A field
// for which `user_set(name)` is true keeps its value: what a user gave explicitly (a flag, a
// --config key, an experiment column's own `episode:`) wins over the preset. Errors name the
// preset file and the option.
std::optional<imagination::AgentPreset> ApplyAgentPreset(
    const std::string& agent, const std::string& models_dir, EpisodeOptions& o,
    const std::function<bool(const std::string& field)>& user_set = nullptr,
    const std::string& source = "agent", const std::string& field = "name");

// The same for a tool that builds only the imagination (imagine, eval, the ROS imagination node):
// the preset's agent options (dilate_radius, imaginer.*, and postprocess and precision into
// options.imaginer) over `options`; its other episode options do not concern such a tool.
std::optional<imagination::AgentPreset> ApplyAgentPresetToImagination(
    const std::string& agent, const std::string& models_dir, imagination::AgentOptions& options,
    const std::function<bool(const std::string& field)>& user_set = nullptr,
    const std::string& source = "agent", const std::string& field = "name");

// Every field as "name: value" lines, sorted by name (resolved configuration, hashing); the
// precision as resolved on this machine (auto -> fp32 or bf16).
std::string EpisodeOptionsText(const EpisodeOptions& o);

// The "name: value" lines of EpisodeOptionsText(o) that differ from `base`'s, in name order.
std::vector<std::string> EpisodeOptionsDiff(const EpisodeOptions& base, const EpisodeOptions& o);

}  // namespace imaginav::sim
