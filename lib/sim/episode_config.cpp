#include "sim/episode_config.h"

#include <algorithm>
#include <map>

#include "core/io.h"

namespace imaginav::sim {

namespace {

// The episode's declared fields that are derived (or, with `derived` false, those that are not).
std::vector<EpisodeField> DeclaredFields(EpisodeOptions& o, bool derived) {
  OptionTable t;
  o.Declare(t);
  std::vector<EpisodeField> fields;
  for (OptionField& f : t.fields())
    if (f.derived_from.empty() != derived) fields.push_back(std::move(f));
  return fields;
}

}  // namespace

std::vector<EpisodeField> EpisodeFields(EpisodeOptions& o) { return DeclaredFields(o, false); }

std::vector<EpisodeField> DerivedEpisodeFields(EpisodeOptions& o) {
  return DeclaredFields(o, true);
}

namespace {

// `seen`: each option set so far and where, so that one given twice (nested and dotted,
// `robot: {v_max: ..}` beside `robot.v_max: ..`) is an error naming both places.
void Apply(const YamlReader& node, const std::string& prefix, std::vector<EpisodeField>& fields,
           std::map<std::string, std::string>& seen) {
  std::vector<std::string> allowed;
  std::map<std::string, bool> groups;
  for (const auto& f : fields) {
    if (f.name.rfind(prefix, 0) != 0) continue;
    const std::string rest = f.name.substr(prefix.size());
    const size_t dot = rest.find('.');
    const std::string key = dot == std::string::npos ? rest : rest.substr(0, dot);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) allowed.push_back(key);
    groups[key] = dot != std::string::npos;
    if (dot != std::string::npos) allowed.push_back(rest);  // a dotted key: "band.w_path"
  }
  node.RequireKnownKeys(allowed);
  for (const std::string& key : node.Keys()) {
    const YamlReader v = node[key];
    if (key.find('.') == std::string::npos && groups[key]) {
      Apply(v.RequireMap(), prefix + key + ".", fields, seen);
      continue;
    }
    for (auto& f : fields)
      if (f.name == prefix + key) {
        const std::string spelled =
            "'" + key + "'" +
            (prefix.empty() ? "" : " under '" + prefix.substr(0, prefix.size() - 1) + "'");
        const auto [at, fresh] = seen.emplace(f.name, spelled);
        if (!fresh)
          v.Fail("the option " + f.name + " is given twice: as " + spelled + " and as " +
                 at->second);
        if (f.real) *f.real = v.AsDouble();
        if (f.Named()) {
          const std::string name = v.AsString();
          if (!f.SetName(name)) v.FailValue(name, ExpectedOneOf(name, f.choices));
        }
        if (f.boolean) *f.boolean = v.AsBool();
        if (f.integer) {
          const long long x = v.AsInt();
          if (x < -1000000000LL || x > 1000000000LL) v.Fail("integer out of range");
          *f.integer = static_cast<int>(x);
        }
      }
  }
}

}  // namespace

void ApplyEpisodeYaml(const YamlReader& node, EpisodeOptions& o) {
  std::vector<EpisodeField> fields = EpisodeFields(o);
  std::map<std::string, std::string> seen;
  Apply(node.RequireMap(), "", fields, seen);
}

std::optional<imagination::AgentPreset> ApplyAgentPreset(
    const std::string& agent, const std::string& models_dir, EpisodeOptions& o,
    const std::function<bool(const std::string& field)>& user_set, const std::string& source,
    const std::string& field) {
  auto preset = imagination::FindAgentPreset(agent, models_dir, source, field);
  if (!preset) return preset;
  const YamlReader root(preset->file, LoadYamlFile(preset->file));
  if (!root.Has("episode")) return preset;
  EpisodeOptions applied = o;
  ApplyEpisodeYaml(root["episode"], applied);
  if (user_set) {
    std::vector<EpisodeField> given = EpisodeFields(o), out = EpisodeFields(applied);
    for (size_t i = 0; i < out.size(); ++i) {
      if (!user_set(out[i].name)) continue;
      if (out[i].real) *out[i].real = *given[i].real;
      if (out[i].integer) *out[i].integer = *given[i].integer;
      if (out[i].boolean) *out[i].boolean = *given[i].boolean;
      if (out[i].Named()) out[i].SetName(given[i].Value());
    }
  }
  try {
    applied.Validate();
  } catch (const InputError& e) {
    throw ValidationError(preset->file, "episode." + e.field(), e.value(), e.what());
  }
  o = applied;
  return preset;
}

std::optional<imagination::AgentPreset> ApplyAgentPresetToImagination(
    const std::string& agent, const std::string& models_dir, imagination::AgentOptions& options,
    const std::function<bool(const std::string& field)>& user_set, const std::string& source,
    const std::string& field) {
  EpisodeOptions eo;
  eo.agent = options;
  eo.postprocess = options.imaginer.postprocess;
  eo.precision = options.imaginer.precision;
  auto preset = ApplyAgentPreset(agent, models_dir, eo, user_set, source, field);
  options = eo.agent;
  options.imaginer.postprocess = eo.postprocess;
  options.imaginer.precision = eo.precision;
  return preset;
}

std::string EpisodeOptionsText(const EpisodeOptions& o) {
  EpisodeOptions copy = o;
  copy.precision = imagination::Resolved(copy.precision);  // as on this machine, like Resolve()
  std::vector<EpisodeField> fields = EpisodeFields(copy);
  std::sort(fields.begin(), fields.end(),
            [](const EpisodeField& a, const EpisodeField& b) { return a.name < b.name; });
  std::string text;
  for (const auto& f : fields) text += f.name + ": " + FieldText(f) + "\n";
  return text;
}

std::string EpisodeOptionsTable() {
  EpisodeOptions o;
  auto cell = [](const std::string& text) {
    std::string out;
    for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::string table = OptionsMarkdown(EpisodeFields(o), "experiment key (`episode:`)");
  table += "\nSet from other options, so not options of their own (validated all the same):\n\n";
  table += "| field | set from | meaning |\n|---|---|---|\n";
  for (const auto& f : DerivedEpisodeFields(o))
    table += "| `" + f.name + "` | `" + f.derived_from + "` | " + cell(f.help) + " |\n";
  return table;
}

std::string FlagName(const EpisodeField& f) { return OptionFlag(f.name); }

std::string FieldText(const EpisodeField& f) { return f.Value(); }

std::vector<std::string> EpisodeOptionsDiff(const EpisodeOptions& base, const EpisodeOptions& o) {
  auto lines = [](const std::string& text) {
    std::vector<std::string> out;
    size_t start = 0;
    while (start < text.size()) {
      const size_t end = text.find('\n', start);
      out.push_back(text.substr(start, end - start));
      start = end + 1;
    }
    return out;
  };
  const std::vector<std::string> a = lines(EpisodeOptionsText(base)),
                                 b = lines(EpisodeOptionsText(o));
  std::vector<std::string> diff;
  for (size_t i = 0; i < b.size(); ++i)
    if (i >= a.size() || a[i] != b[i]) diff.push_back(b[i]);
  return diff;
}

}  // namespace imaginav::sim
