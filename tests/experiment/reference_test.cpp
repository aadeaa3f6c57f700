// The committed references against their experiment files: every folder under results/reference
// that an experiment wrote has experiments/NAME.yaml, and the configuration its run.yaml resolved
// is the one that file resolves to today, option by option. An option the code gained after a
// reference was made is absent from its run.yaml; it is listed, and it must sit at the value the
// code had before it existed (its default, or the file pins it so).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "core/io.h"
#include "core/yaml_reader.h"
#include "experiment/config.h"
#include "sim/episode_config.h"
#include "test_util.h"

namespace imaginav::testing {
namespace {

namespace fs = std::filesystem;

// "name: value" lines as a map.
std::map<std::string, std::string> Options(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const size_t colon = line.find(": ");
    if (colon != std::string::npos) out[line.substr(0, colon)] = line.substr(colon + 2);
  }
  return out;
}

std::string Text(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// Options that did not exist when a reference ran, and the value the code had before them.
const std::map<std::string, std::string>& BeforeTheyExisted() {
  static const std::map<std::string, std::string> before = {
      {"episode.band.turn_in_place", "false"},
      {"episode.band.candidates", "1"},
      {"episode.band.switch_ratio", "0.8"},
      {"episode.band.w_graded", "0"},
      {"episode.imagination_cost", "lethal"},
      {"episode.recovery_behaviours", "spin"},
      {"episode.max_recoveries", "0"},
      {"episode.max_episode_recoveries", "0"},
      {"episode.backup_distance", "0.1"},
      {"episode.wait_time", "1"},
      {"episode.imagination_layer.lethal_probability", "0.9"},
      {"episode.imagination_layer.cost_max", "200"},
      {"episode.imagination_layer.inflation_radius", "0.3"},
      {"episode.imagination_layer.cost_scaling", "8"},
      {"episode.imagination_layer.erode_margin", "true"},
  };
  return before;
}

TEST(References, EveryReferenceResolvesAsItsExperimentFileDoesToday) {
  const std::string root = SourcePath("");
  const std::string cwd = fs::current_path().string();
  ASSERT_EQ(::chdir(root.c_str()), 0);  // the references ran from the repository's root
  int checked = 0;
  std::set<std::string> gained;
  for (const auto& entry : fs::directory_iterator("results/reference")) {
    const fs::path run = entry.path() / "run.yaml";
    if (!fs::is_regular_file(run)) continue;
    const YAML::Node doc = LoadYamlFile(run.string());
    if (!doc["tool"] || doc["tool"].as<std::string>() != "imaginav-experiment") continue;
    const std::string name = entry.path().filename().string();
    const std::string file = "experiments/" + name + ".yaml";
    SCOPED_TRACE(name);
    ASSERT_TRUE(fs::is_regular_file(file)) << run << " has no experiment file " << file;
    const YAML::Node then = YAML::Load(doc["resolved"].as<std::string>());
    const experiment::ExperimentConfig now = experiment::ExperimentConfig::Load(file);
    // What the run covered: maps and paths, agents, seeds, models, the evaluation.
    const YAML::Node today = YAML::Load(now.ResolvedText());
    for (const char* key : {"name", "maps", "agents", "models", "seeds", "evaluation"})
      EXPECT_EQ(Text(then[key]), Text(today[key])) << key;
    // Each column's agent and every option it ran with.
    std::map<std::string, std::string> base;
    for (const auto& kv : then["episode"])
      base[kv.first.as<std::string>()] = kv.second.as<std::string>();
    bool complete = true;  // the run.yaml records every option of today
    for (const auto& column : then["agents"]) {
      const std::string col = column.as<std::string>();
      std::map<std::string, std::string> ran = base;
      std::string agent = col;
      if (then["agent_options"] && then["agent_options"][col]) {
        for (const auto& kv : then["agent_options"][col]) {
          const std::string key = kv.first.as<std::string>();
          if (key == "agent") agent = kv.second.as<std::string>();
          if (key != "agent" && key != "runs") ran[key] = kv.second.as<std::string>();
        }
      }
      ASSERT_TRUE(now.entries.count(col)) << col;
      EXPECT_EQ(now.entries.at(col).agent, agent) << col;
      for (const auto& [key, value] : Options(sim::EpisodeOptionsText(now.EpisodeFor(col)))) {
        const auto it = ran.find(key);
        if (it != ran.end()) {
          EXPECT_EQ(value, it->second) << col << ": " << key;
          ran.erase(it);
          continue;
        }
        complete = false;
        const auto before = BeforeTheyExisted().find("episode." + key);
        if (before == BeforeTheyExisted().end()) {
          ADD_FAILURE() << col << ": " << key << " = " << value << ": not in the reference";
          continue;
        }
        EXPECT_EQ(value, before->second)
            << col << ": " << key << ": the reference ran before it existed";
        gained.insert(key);
      }
      for (const auto& [key, value] : ran)
        ADD_FAILURE() << col << ": " << key << ": no option today";
    }
    // And a run.yaml that records every option reruns as written: it loads to the same
    // configuration (one older than an option would run it at today's default).
    if (complete) {
      const experiment::ExperimentConfig again = experiment::ExperimentConfig::Load(run.string());
      EXPECT_EQ(again.agents, now.agents);
      for (const auto& col : now.agents) {
        EXPECT_EQ(sim::EpisodeOptionsText(again.EpisodeFor(col)),
                  sim::EpisodeOptionsText(now.EpisodeFor(col)))
            << col;
        EXPECT_EQ(again.entries.at(col).agent, now.entries.at(col).agent) << col;
      }
    }
    ++checked;
  }
  ASSERT_EQ(::chdir(cwd.c_str()), 0);
  EXPECT_GE(checked, 30);
  std::string list;
  for (const auto& g : gained) list += " " + g;
  std::printf("%d references checked; options newer than some of them:%s\n", checked, list.c_str());
}

}  // namespace
}  // namespace imaginav::testing
