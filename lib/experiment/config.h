// An experiment file (experiments/*.yaml): which maps, paths, agents and seeds to run, where the
// models are, and overrides of the episode options. Relative paths are relative to the file.
//
//     name: paper
//     maps: [../maps/test/scenario6.yaml, ...]
//     paths: all                 # or {scenario6: [p1, p3], ...}
//     agents: [none, unet60, unet60ext, unet100, unet100ext, dilate, oracle]
//                                # an entry may also be a column of its own:
//                                #   {name: unet60-paper, agent: unet60,
//                                #    episode: {postprocess: paper}}
//                                # its episode options are the experiment's with these over them
//     models: ../models          # NAME.pt / NAME.yaml of the unet* agents
//     seeds: [1]                 # one episode per (map, path, agent, seed)
//     episode: {}                # overrides, e.g. {timeout: 300, band: {v_max: 0.2}}
//     evaluation: {samples: 200, seed: 7}   # imagination table (optional)
//
// Unknown keys, missing maps or models, unknown agents or paths and an empty selection are
// ValidationErrors naming the file and the entry.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "imagination/agent.h"
#include "imagination/evaluation.h"
#include "sim/episode_options.h"
#include "world/map.h"

namespace imaginav::experiment {

struct EpisodeSpec {
  size_t map = 0;  // index into ExperimentConfig::maps
  std::string path, agent;
  unsigned long long seed = 1;
  // <map>__<path>__<agent>__<seed>, the stem of the episode's files.
  std::string Key(const std::vector<world::Map>& maps) const;
};

// One column of the experiment: the agent it runs and its episode options.
struct AgentEntry {
  std::string agent;                   // built-in name, model stem or agent preset
  std::string preset_runs;             // a preset's: the built-in or model it runs ("": none)
  std::string model;                   // the model file ("" for a built-in agent)
  sim::EpisodeOptions episode;         // the experiment's, with the entry's overrides
  std::vector<std::string> overrides;  // "name: value" of the options that differ
};

struct ExperimentConfig {
  std::string file, name;
  std::vector<std::string> map_files;  // resolved
  std::vector<world::Map> maps;
  std::vector<std::vector<std::string>> paths;  // per map, the selected path names
  std::vector<std::string> agents;              // the columns, in order
  std::map<std::string, AgentEntry> entries;    // per column
  std::string models;                           // resolved folder
  std::vector<unsigned long long> seeds;
  sim::EpisodeOptions episode;
  // `episode: {bag: true}`: each episode also writes a ROS 1 bag beside its trajectory
  // (episodes/KEY.bag, sim/bag_recorder.h). Results do not depend on it.
  bool bag = false;
  // `episode: {record: true}`: each episode also writes its record (episodes/KEY.record/,
  // sim/record.h) for imaginav-replay. Results do not depend on it.
  bool record = false;
  imagination::EvaluationOptions evaluation;
  // Content hashes, read once at load: per map file, and per model agent (.pt and .yaml).
  std::vector<std::string> map_hashes;
  std::map<std::string, std::string> model_hashes;
  // Per model agent, its files as read at load (hashed above; every agent is built from them).
  std::map<std::string, std::shared_ptr<const imagination::ModelFiles>> model_files;
  // Estimated cost of an episode per unit of path length, per model agent (see EpisodeCost).
  std::map<std::string, double> agent_costs;

  static ExperimentConfig Load(const std::string& file);
  // Every (map, path, agent, seed), in the order maps, paths, agents, seeds.
  std::vector<EpisodeSpec> Episodes() const;
  // A canonical text of everything that determines the results (for summary.md and run.yaml).
  // Whether every map is one of the paper's evaluation scenarios and every path of those maps
  // runs: only then do the tables show the paper's columns beside ours.
  bool OnPaperMaps() const;
  std::string ResolvedText() const;
  // ResolvedText with the maps and models named by their content hashes instead of their paths,
  // and the code identity: equal for two runs exactly when their results are interchangeable,
  // wherever the files lie (the folder lock compares it).
  std::string IdentityText() const;
  // The hash of what determines one episode: the code's git revision, the map file's and its
  // catalog's bytes, the path, the agent (with its model's bytes), the seed and the resolved
  // episode options.
  std::string EpisodeHash(const EpisodeSpec& e) const;
  // The episode options of a column (the experiment's for a column without its own).
  const sim::EpisodeOptions& EpisodeFor(const std::string& column) const;
  // Builds the agent of a column with its episode options; a model agent from model_files,
  // never from disk.
  std::unique_ptr<imagination::Agent> MakeAgent(const std::string& column) const;

 private:
  std::string Text(bool by_content) const;
};

}  // namespace imaginav::experiment
