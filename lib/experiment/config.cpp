#include "experiment/config.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>

#include "core/io.h"
#include "core/paper.h"
#include "core/version.h"
#include "core/yaml_reader.h"
#include "imagination/agent.h"
#include "sim/episode.h"
#include "sim/episode_config.h"

namespace imaginav::experiment {

namespace fs = std::filesystem;

std::string EpisodeSpec::Key(const std::vector<world::Map>& maps) const {
  return maps[map].name() + "__" + path + "__" + agent + "__" + std::to_string(seed);
}

namespace {

// Names become the episode files' keys <map>__<path>__<agent>__<seed>: agents follow the rule
// the map loader applies to maps and paths (world::IsSafeName).
std::vector<std::string> MapFilesOf(const std::string& entry, const YamlReader& where);
void AddMap(const std::string& p, const YamlReader& where, ExperimentConfig& c);

// The map entries {file: MAP, paths: [...]}: each map's index with its own selection.
using OwnPaths = std::vector<std::pair<size_t, YamlReader>>;

OwnPaths LoadMaps(const YamlReader& maps,
                  const std::function<std::string(const std::string&)>& resolve,
                  ExperimentConfig& c) {
  OwnPaths own;
  maps.RequireSequence();
  if (maps.size() == 0) maps.Fail("no maps listed");
  for (size_t i = 0; i < maps.size(); ++i) {
    // A map file or folder, or {file: MAP, paths: [...]}: the map with its own selection (the
    // form of a run.yaml's resolved configuration).
    const bool with_paths = maps[i].node().IsMap();
    if (with_paths) maps[i].RequireKnownKeys({"file", "paths"});
    const YamlReader name = with_paths ? maps[i]["file"] : maps[i];
    const std::string entry = resolve(name.AsString());
    if (!fs::exists(entry))
      name.FailValue("'" + name.AsString() + "'", "map file not found (resolved to " + entry + ")");
    if (with_paths && fs::is_directory(entry))
      name.Fail("{file: ..., paths: [...]} names one map file, not a folder");
    for (const std::string& p : MapFilesOf(entry, name)) AddMap(p, name, c);
    if (with_paths) own.emplace_back(c.maps.size() - 1, maps[i]["paths"]);
  }
  return own;
}

// A map entry: a map file, or a folder of maps (those its manifest.csv lists, else every
// *.yaml but run.yaml, in name order).
std::vector<std::string> MapFilesOf(const std::string& entry, const YamlReader& where) {
  if (!fs::is_directory(entry)) return {entry};
  std::vector<std::string> files;
  const fs::path manifest = fs::path(entry) / "manifest.csv";
  if (fs::exists(manifest)) {
    const CsvTable t = ParseCsv(ReadFile(manifest.string()), manifest.string());
    const int col = t.Column("file");
    if (col < 0) where.Fail("its manifest.csv has no 'file' column");
    for (const auto& r : t.rows) files.push_back((fs::path(entry) / r[col]).string());
  } else {
    for (const auto& e : fs::directory_iterator(entry))
      if (e.path().extension() == ".yaml" && e.path().filename() != "run.yaml")
        files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
  }
  if (files.empty()) where.Fail("the folder holds no map files");
  for (const auto& f : files)
    if (!fs::is_regular_file(f)) where.FailValue("'" + f + "'", "map file not found");
  return files;
}

void AddMap(const std::string& p, const YamlReader& maps, ExperimentConfig& c) {
  c.map_files.push_back(p);
  c.maps.push_back(world::Map::Load(p));
  // What an episode reads of the map: the map file and the catalog it names.
  c.map_hashes.push_back(
      HashHex(ReadFile(p) + "\ncatalog:\n" + ReadFile(c.maps.back().catalog_file())));
  for (size_t j = 0; j + 1 < c.maps.size(); ++j)
    if (c.maps[j].name() == c.maps.back().name())
      maps.Fail("map '" + c.maps.back().name() + "' listed twice");
}

// One map's selection: `paths: {MAP: [...]}`, or its own {file: MAP, paths: [...]}.
void LoadOwnPaths(size_t m, const YamlReader& list, ExperimentConfig& c) {
  list.RequireSequence();
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string p = list[i].AsString();
    if (!c.maps[m].FindPath(p)) list[i].Fail("no such path in map " + c.maps[m].name());
    if (std::find(c.paths[m].begin(), c.paths[m].end(), p) != c.paths[m].end())
      list[i].Fail("path listed twice: its episodes would run and count twice");
    c.paths[m].push_back(p);
  }
}

void LoadPaths(const YamlReader& root, const OwnPaths& own, ExperimentConfig& c) {
  c.paths.resize(c.maps.size());
  if (!own.empty()) {
    if (own.size() != c.maps.size())
      root["maps"].Fail("either every map entry is {file: ..., paths: [...]} or none is");
    if (root.Has("paths"))
      root["paths"].Fail("the maps name their paths ({file: ..., paths: [...]}): no 'paths' here");
    for (const auto& [m, list] : own) LoadOwnPaths(m, list, c);
    size_t selected = 0;
    for (const auto& p : c.paths) selected += p.size();
    if (selected == 0) root["maps"].Fail("the selection holds no path");
    return;
  }
  const YamlReader paths = root["paths"];
  if (paths.node().IsScalar()) {
    if (paths.AsString() != "all") paths.Fail("expected 'all' or a mapping {map: [paths]}");
    for (size_t m = 0; m < c.maps.size(); ++m)
      for (const auto& p : c.maps[m].paths()) c.paths[m].push_back(p.name);
  } else {
    std::vector<std::string> names;
    for (const auto& m : c.maps) names.push_back(m.name());
    paths.RequireKnownKeys(names);
    for (size_t m = 0; m < c.maps.size(); ++m) {
      if (!paths.Has(c.maps[m].name())) continue;
      LoadOwnPaths(m, paths[c.maps[m].name()], c);
    }
  }
  size_t selected = 0;
  for (const auto& p : c.paths) selected += p.size();
  if (selected == 0) paths.Fail("the selection holds no path");
}

// The model file of agent `a` (a built-in agent: ""), checked.
std::string ModelOf(std::string& a, const YamlReader& where, const std::string& file,
                    const ExperimentConfig& c) {
  if (fs::path(a).extension() == ".pt") {
    // A model file named by its path, relative to the experiment file: the agent is its stem.
    const fs::path pt = fs::path(a).is_absolute()
                            ? fs::path(a)
                            : (fs::path(file).parent_path() / a).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(pt, ec)) where.Fail("no such model file " + pt.string());
    fs::path meta = pt;
    meta.replace_extension(".yaml");
    if (!fs::is_regular_file(meta, ec))
      where.Fail("model " + pt.string() + " has no metadata file " + meta.string());
    a = pt.stem().string();
    if (imagination::IsBuiltinAgent(a))
      where.Fail("model file " + pt.string() + " is named like the built-in agent '" + a +
                 "': its column would read as that agent; rename the file");
    return pt.string();
  }
  try {
    imagination::RefuseBuiltinCase(a, file, "agents");
  } catch (const InputError& e) {
    where.Fail(e.reason());
  }
  if (imagination::IsBuiltinAgent(a)) return "";
  try {
    return imagination::ModelAgentFile(a, c.models, file, "agents");
  } catch (const InputError& e) {
    where.Fail(e.reason() + " (see 'models')");
  }
}

// The model file of entry `ae`'s agent ("" for a built-in one). An agent preset's episode
// options are applied over ae.episode (the experiment's) here, before the entry's own.
std::string PresetOrModelOf(AgentEntry& ae, const YamlReader& where, const std::string& file,
                            const ExperimentConfig& c) {
  std::optional<imagination::AgentPreset> preset;
  try {
    preset = sim::ApplyAgentPreset(ae.agent, c.models, ae.episode, nullptr, file, "agents");
  } catch (const InputError& e) {
    where.Fail(std::string(e.what()));
  }
  if (!preset) return ModelOf(ae.agent, where, file, c);
  ae.agent = preset->name;
  ae.preset_runs = preset->agent;
  std::string runs = preset->agent;
  return ModelOf(runs, where, file, c);
}

// agents: each entry a name (a built-in agent, a model of `models`, or a model file), or
// {name: COLUMN, agent: NAME, episode: {...}}: agent NAME under the column COLUMN, with its own
// episode options over the experiment's.
void LoadAgents(const YamlReader& agents, const std::string& file, ExperimentConfig& c) {
  agents.RequireSequence();
  if (agents.size() == 0) agents.Fail("no agents listed");
  for (size_t i = 0; i < agents.size(); ++i) {
    const YamlReader entry = agents[i];
    AgentEntry ae;
    ae.episode = c.episode;
    std::string column;
    if (entry.node().IsMap()) {
      entry.RequireKnownKeys({"name", "agent", "episode"});
      column = entry["name"].AsString();
      ae.agent = entry["agent"].AsString();
      ae.model = PresetOrModelOf(ae, entry["agent"], file, c);
      if (!world::IsSafeName(column))
        entry["name"].Fail(std::string("agent name ") + world::kSafeNameRule);
      // A column never carries the name of another agent: it would be read as that agent.
      if (column != ae.agent &&
          (imagination::IsBuiltinAgent(column) ||
           fs::is_regular_file(fs::path(c.models) / (column + ".pt")) ||
           fs::is_regular_file(fs::path(imagination::AgentsDir(c.models)) / (column + ".yaml"))))
        entry["name"].Fail("names another agent (built in, a model in " + c.models +
                           " or a preset in " + imagination::AgentsDir(c.models) +
                           "); choose a column name of its own");
      if (entry.Has("episode")) {
        sim::ApplyEpisodeYaml(entry["episode"], ae.episode);
        try {
          ae.episode.Validate();
        } catch (const InputError& e) {
          throw ValidationError(file, "agents[" + std::to_string(i) + "].episode." + e.field(),
                                e.value(), e.reason());
        }
      }
    } else {
      ae.agent = entry.AsString();
      ae.model = PresetOrModelOf(ae, entry, file, c);
      column = ae.agent;
      if (!world::IsSafeName(column)) entry.Fail(std::string("agent name ") + world::kSafeNameRule);
    }
    ae.overrides = sim::EpisodeOptionsDiff(c.episode, ae.episode);
    for (const auto& prev : c.agents)
      if (prev == column) entry.Fail("agent listed twice");
    c.agents.push_back(column);
    if (!ae.model.empty()) {
      // Read once: the hash is of the bytes every worker's agent is built from.
      auto files =
          std::make_shared<const imagination::ModelFiles>(imagination::ModelFiles::Read(ae.model));
      const imagination::Imaginer check(*files);  // metadata against weights, now, not later
      c.agent_costs[column] = check.info().size > 60 ? 2.4 : 1.6;
      c.model_hashes[column] = files->Hash();
      c.model_files[column] = std::move(files);
    }
    c.entries[column] = std::move(ae);
  }
}

// The experiment document of a run.yaml (imaginav-experiment's): its resolved block, with each
// column of agent_options as {name, agent, episode: {its options}}.
YAML::Node ExperimentOfRunYaml(const YAML::Node& run, const std::string& file) {
  const YamlReader top(file, run);
  if (top["tool"].AsString() != "imaginav-experiment")
    top["tool"].Fail("a run.yaml reruns as an experiment only when imaginav-experiment wrote it");
  const YAML::Node resolved = ParseYamlText(top["resolved"].AsString(), file);
  const YamlReader r(file, resolved, "resolved");
  r.RequireKnownKeys(
      {"name", "maps", "agents", "agent_options", "models", "seeds", "evaluation", "episode"});
  YAML::Node out(YAML::NodeType::Map);
  for (const char* key : {"name", "maps", "models", "seeds", "evaluation"})
    if (resolved[key]) out[key] = resolved[key];
  // An option written as nan is one not set (its default): left out.
  auto set = [](const YAML::Node& v) { return !(v.IsScalar() && v.Scalar() == "nan"); };
  if (r.Has("episode")) {
    YAML::Node episode(YAML::NodeType::Map);
    const YamlReader e = r["episode"].RequireMap();
    for (const std::string& key : e.Keys())
      if (set(e[key].node())) episode[key] = e[key].node();
    out["episode"] = episode;
  }
  YAML::Node agents(YAML::NodeType::Sequence);
  const YamlReader list = r["agents"].RequireSequence();
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string column = list[i].AsString();
    if (!r.Has("agent_options") || !r["agent_options"].Has(column)) {
      agents.push_back(column);
      continue;
    }
    const YamlReader own = r["agent_options"][column].RequireMap();
    YAML::Node entry(YAML::NodeType::Map), episode(YAML::NodeType::Map);
    entry["name"] = column;
    entry["agent"] = own["agent"].AsString();
    for (const std::string& key : own.Keys())
      if (key != "agent" && key != "runs" && set(own[key].node())) episode[key] = own[key].node();
    if (episode.size() > 0) entry["episode"] = episode;
    agents.push_back(entry);
  }
  out["agents"] = agents;
  return out;
}

}  // namespace

ExperimentConfig ExperimentConfig::Load(const std::string& file) {
  ExperimentConfig c;
  c.file = file;
  YAML::Node doc = LoadYamlFile(file);
  // An experiment's run.yaml reruns as written: its resolved configuration, whose paths are
  // relative to the folder the experiment ran from.
  const bool run_yaml = doc.IsMap() && doc["tool"] && doc["resolved"];
  if (run_yaml) doc = ExperimentOfRunYaml(doc, file);
  const YamlReader root(file, doc);
  root.RequireKnownKeys(
      {"name", "maps", "paths", "agents", "models", "seeds", "episode", "evaluation"});
  const fs::path dir = run_yaml ? fs::path() : fs::path(file).parent_path();
  auto resolve = [&](const std::string& p) { return (dir / p).lexically_normal().string(); };
  c.name = root.Has("name") ? root["name"].AsString() : fs::path(file).stem().string();
  const OwnPaths own = LoadMaps(root["maps"], resolve, c);
  LoadPaths(root, own, c);
  c.models = root.Has("models") ? resolve(root["models"].AsString()) : resolve("../models");
  if (root.Has("episode")) {
    // `bag` and `record` record each episode; they change no result, so they are not episode
    // options.
    const YamlReader episode = root["episode"].RequireMap();
    YAML::Node options = episode.node();  // the document's own node: errors keep their lines
    if (episode.Has("bag")) {
      c.bag = episode["bag"].AsBool();
      options.remove("bag");
    }
    if (episode.Has("record")) {  // likewise
      c.record = episode["record"].AsBool();
      options.remove("record");
    }
    sim::ApplyEpisodeYaml(YamlReader(file, options, "episode"), c.episode);
  }
  try {
    c.episode.Validate();
  } catch (const InputError& e) {
    throw ValidationError(file, "episode." + e.field(), e.value(), e.reason());
  }
  LoadAgents(root["agents"], file, c);
  if (root.Has("seeds")) {
    const YamlReader seeds = root["seeds"].RequireSequence();
    if (seeds.size() == 0) seeds.Fail("no seeds listed");
    for (size_t i = 0; i < seeds.size(); ++i) {
      const long long s = seeds[i].AsInt();
      if (s < 0) seeds[i].Fail("seeds are non-negative integers");
      if (std::find(c.seeds.begin(), c.seeds.end(), static_cast<unsigned long long>(s)) !=
          c.seeds.end())
        seeds[i].Fail("seed listed twice: its episodes would run and count twice");
      c.seeds.push_back(static_cast<unsigned long long>(s));
    }
  } else {
    c.seeds = {1};
  }

  for (size_t m = 0; m < c.maps.size(); ++m)  // every start for every agent's robot, first
    for (const auto& p : c.paths[m])
      for (const auto& a : c.agents)
        sim::CheckEpisodeStart(c.maps[m], *c.maps[m].FindPath(p), c.entries.at(a).episode);
  if (root.Has("evaluation")) {
    const YamlReader ev = root["evaluation"];
    ev.RequireKnownKeys({"samples", "seed", "examples"});
    if (ev.Has("samples")) c.evaluation.samples = ev["samples"].AsInt32();
    if (ev.Has("seed")) c.evaluation.seed = static_cast<unsigned long long>(ev["seed"].AsInt());
    if (ev.Has("examples")) c.evaluation.examples = ev["examples"].AsInt32();
    try {
      c.evaluation.Validate();
    } catch (const InputError& e) {
      throw ValidationError(file, "evaluation." + e.field(), e.value(), e.what());
    }
  }
  return c;
}

std::vector<EpisodeSpec> ExperimentConfig::Episodes() const {
  std::vector<EpisodeSpec> out;
  for (size_t m = 0; m < maps.size(); ++m)
    for (const auto& p : paths[m])
      for (const auto& a : agents)
        for (unsigned long long s : seeds) out.push_back({m, p, a, s});
  return out;
}

bool ExperimentConfig::OnPaperMaps() const {
  if (!std::all_of(maps.begin(), maps.end(),
                   [](const world::Map& m) { return paper::IsPaperTestMap(m.name(), m.role()); }))
    return false;
  // And every path of those maps: a subset is not what the paper's tables summarise.
  for (size_t m = 0; m < maps.size(); ++m)
    if (m >= paths.size() || paths[m].size() != maps[m].paths().size()) return false;
  return true;
}

std::string ExperimentConfig::ResolvedText() const { return Text(false); }

std::string ExperimentConfig::IdentityText() const {
  return Text(true) + "code: " + GitRevision() + "\n";
}

std::string ExperimentConfig::Text(bool by_content) const {
  std::string t = "name: " + name + "\nmaps:\n";
  for (size_t m = 0; m < maps.size(); ++m) {
    t += by_content ? "  - map: " + maps[m].name() + " " + map_hashes[m] + " (with its catalog)"
                    : "  - file: " + map_files[m];
    t += "\n    paths: [";
    for (size_t i = 0; i < paths[m].size(); ++i) t += (i ? ", " : "") + paths[m][i];
    t += "]\n";
  }
  t += "agents: [";
  for (size_t i = 0; i < agents.size(); ++i) t += (i ? ", " : "") + agents[i];
  std::string own;  // the columns that run another agent or their own episode options
  for (const auto& a : agents) {
    const AgentEntry& e = entries.at(a);
    if (e.agent == a && e.overrides.empty() && e.preset_runs.empty()) continue;
    own += "  " + a + ": {agent: " + e.agent;
    if (!e.preset_runs.empty()) own += ", runs: " + e.preset_runs;
    for (const auto& o : e.overrides) own += ", " + o;
    own += "}\n";
  }
  t += "]\n";
  if (!own.empty()) t += "agent_options:\n" + own;
  if (by_content) {
    t += "models:\n";
    for (const auto& [agent, hash] : model_hashes) t += "  " + agent + ": " + hash + "\n";
    t += "seeds: [";
  } else {
    t += "models: " + models + "\nseeds: [";
  }
  for (size_t i = 0; i < seeds.size(); ++i) t += (i ? ", " : "") + std::to_string(seeds[i]);
  t += "]\nevaluation: {samples: " + std::to_string(evaluation.samples) +
       ", seed: " + std::to_string(evaluation.seed) + "}\nepisode:\n";
  const std::string opts = sim::EpisodeOptionsText(episode);
  size_t start = 0;
  while (start < opts.size()) {
    const size_t end = opts.find('\n', start);
    t += "  " + opts.substr(start, end - start + 1);
    start = end + 1;
  }
  return t;
}

const sim::EpisodeOptions& ExperimentConfig::EpisodeFor(const std::string& column) const {
  const auto it = entries.find(column);
  return it == entries.end() ? episode : it->second.episode;
}

std::unique_ptr<imagination::Agent> ExperimentConfig::MakeAgent(const std::string& column) const {
  const auto it = entries.find(column);
  const std::string& agent = it == entries.end() ? column : it->second.agent;
  const imagination::AgentOptions options = EpisodeFor(column).Resolve().agent;
  const auto files = model_files.find(column);
  if (files != model_files.end()) return imagination::MakeAgent(agent, options, *files->second);
  // A preset of a built-in agent: what it runs was resolved at load, so no episode reads the
  // preset file again.
  if (it != entries.end() && !it->second.preset_runs.empty()) {
    auto built = imagination::MakeAgent(it->second.preset_runs, options, models, file, "agents");
    built->LabelAs(agent);
    return built;
  }
  return imagination::MakeAgent(agent, options, models, file, "agents");
}

std::string ExperimentConfig::EpisodeHash(const EpisodeSpec& e) const {
  // The code's revision too: results from other code are never reused.
  const auto model = model_hashes.find(e.agent);
  const auto entry = entries.find(e.agent);
  // A column that runs another agent names it too (a plain column hashes as before).
  std::string runs =
      entry == entries.end() || entry->second.agent == e.agent ? "" : " as " + entry->second.agent;
  if (entry != entries.end() && !entry->second.preset_runs.empty())
    runs += " (a preset of " + entry->second.preset_runs + ")";
  return HashHex(
      std::string(GitRevision()) + "\nmap: " + map_hashes[e.map] + "\npath: " + e.path +
      "\nagent: " + e.agent + runs + " " + (model == model_hashes.end() ? "" : model->second) +
      "\nseed: " + std::to_string(e.seed) + "\n" + sim::EpisodeOptionsText(EpisodeFor(e.agent)));
}

}  // namespace imaginav::experiment
