// Agents: what fills the imagination slice of the fused map. An agent turns what the robot
// sees at one imagination step (the scan and its 60 x 60 observation grid) into a
// post-processed window of imagined occupancy with the mask that weighs its free cells.
//
//   none     imagines nothing (the laser alone)
//   dilate   the object returns dilated by a disk of `dilate_radius`, under the Gaussian hit mask
//   oracle   the exact footprints of the true map in the 60 x 60 window, mask 1 everywhere
//   NAME     any trained model: models_dir/NAME.pt with its metadata NAME.yaml (imaginav-train
//            writes both), run and post-processed by an Imaginer
//   PRESET   an agent preset: agents/PRESET.yaml in the folder beside models_dir, naming one of
//            the agents above and the episode options it runs with (docs/agents.md); the agent
//            is labelled PRESET
//
// MakeAgent builds one by name; nothing else in the project lists the model names, so a model
// a user trains is an agent as soon as its files are in the models folder.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/grid2d.h"
#include "imagination/imaginer.h"
#include "sensing/memory.h"
#include "sensing/semantic_laser.h"
#include "world/map.h"

namespace imaginav::imagination {

// What an agent sees at one imagination step.
struct AgentInput {
  const world::Map* map = nullptr;  // the true world: only the oracle reads it
  Pose2 pose;                       // the robot
  const sensing::Scan* scan = nullptr;
  // The labels of the observation the agent declares (observation()): the current scan's
  // window, or the semantic memory rendered at the pose.
  const Grid8* observation = nullptr;
};

// One post-processed imagination window: occupied (0/1) and the mask (peak 1) weighing its
// free cells, on one geometry.
struct ImaginationWindow {
  Grid8 occupied;
  GridF mask;
};

// A window as ROS occupancy (nav_msgs/OccupancyGrid, row 0 at the bottom): 100 imagined, 0 free
// under the mask, -1 where the mask is 0 (unknown).
std::vector<signed char> ImaginationOccupancy(const ImaginationWindow& window);

struct AgentOptions {
  // `dilate`: radius around object returns [m], >= 0; 0.35 m = 7 px, the radius chosen on the
  // dev maps for the 60 x 60 window and the normal truth (imagination/evaluation.h).
  double dilate_radius = 0.35;
  ImaginerOptions imaginer;  // model agents: threads, threshold and mask overrides
  void Declare(OptionTable& t);
  void Validate() const;
};

class Agent {
 public:
  virtual ~Agent() = default;
  // The agent's label: its columns, rows and figures (a preset's name for a preset).
  const std::string& name() const { return name_; }
  // What it runs: the built-in agent's or the model's name, also under a preset.
  const std::string& runs() const { return runs_; }
  // Labels the agent as the preset `preset` that runs it.
  void LabelAs(std::string preset) { name_ = std::move(preset); }
  // False for `none`: the episode then skips imagination altogether.
  virtual bool imagines() const { return true; }
  virtual ImaginationWindow Imagine(const AgentInput& input) const = 0;
  // The observation it needs: the built-in agents and the paper's models take the current
  // scan's 60 x 60 window; a model declares its own (model metadata `observation:`).
  virtual sensing::ObservationSpec observation() const { return {}; }
  // The model behind a model agent; null for the built-in agents.
  virtual const Imaginer* model() const { return nullptr; }

 protected:
  explicit Agent(std::string name) : name_(name), runs_(std::move(name)) {}

 private:
  std::string name_, runs_;
};

// The built-in agents' registry: each by name, with what it is and how it is built. The names
// below, MakeAgent and every check of a reserved name read it; a new built-in agent is its class
// and one line there (agent.cpp).
struct BuiltinAgentEntry {
  const char* name;
  const char* what;
  std::unique_ptr<Agent> (*make)(const AgentOptions& options);
};
const std::vector<BuiltinAgentEntry>& BuiltinAgentRegistry();
// none, dilate, oracle.
const std::vector<std::string>& BuiltinAgents();
// True for a built-in agent's name in any case ("Oracle", "NONE"): such a name is reserved
// everywhere (model files, columns, imports) and accepted only as written above.
bool IsBuiltinAgent(const std::string& name);
// Throws ValidationError naming `source`, `field` and the name when it is a built-in agent's
// name in another case, with the spelling to use.
void RefuseBuiltinCase(const std::string& name, const std::string& source,
                       const std::string& field);
// The rule for a model file that a tool writes (import, train): NAME.pt where NAME follows the
// name rule of maps and paths (world::IsSafeName), is not a built-in agent's name in any case and
// does not itself end in .pt. Throws ValidationError naming `source`, `field` and the path.
void CheckModelFileName(const std::string& path, const std::string& source,
                        const std::string& field);
// The model agents found in `models_dir`: every NAME.pt with a NAME.yaml beside it, sorted.
std::vector<std::string> ModelAgents(const std::string& models_dir);
// The model file of a model agent: `models_dir`/NAME.pt, checked together with its NAME.yaml.
// Throws ValidationError naming `source` and `field` for a name that is neither built in nor a
// model there (listing the names found), and for a name that is not a plain file stem.
std::string ModelAgentFile(const std::string& name, const std::string& models_dir,
                           const std::string& source, const std::string& field);

// An agent preset: a YAML file `agents/NAME.yaml` (AgentsDir) with the keys
//   agent: wide60ext               # a built-in agent or a model of the models folder
//   description: one line           # what it is, for lists and docs
//   episode: {imaginer: {erode: 2}} # episode options over the defaults (sim::ApplyAgentPreset)
// The name is the file's stem and follows the name rule of maps and paths; it may not be a
// built-in agent's or a model's of the models folder, and a preset does not name another preset.
struct AgentPreset {
  std::string name, agent, description;
  std::string file;  // the preset file, read again for its `episode:` options
};
// The presets' folder of `models_dir`: agents/ beside it (models -> agents, x/models -> x/agents).
std::string AgentsDir(const std::string& models_dir);
// The presets of `models_dir`'s presets folder, sorted.
std::vector<std::string> AgentPresets(const std::string& models_dir);
// The preset `name` names, or nullopt when it names none: AgentsDir/NAME.yaml, or a preset
// file's path ending in .yaml. Throws ValidationError naming `source` and `field` for a preset
// that is malformed, names an unknown agent or another preset, or is named like an agent.
std::optional<AgentPreset> FindAgentPreset(const std::string& name, const std::string& models_dir,
                                           const std::string& source = "agent",
                                           const std::string& field = "name");

// Builds agent `name`, loading its model when it is one: a built-in name, a model NAME in
// `models_dir`, a model file's path ending in .pt (the agent is then named by its stem), or a
// preset (its agent, labelled by the preset; its episode options are the caller's to apply,
// sim::ApplyAgentPreset).
// Errors as ModelAgentFile's, and the model loader's for a corrupted or mismatching model.
std::unique_ptr<Agent> MakeAgent(const std::string& name, const AgentOptions& options,
                                 const std::string& models_dir, const std::string& source = "agent",
                                 const std::string& field = "name");
// Builds model agent `name` from its files, already read (an experiment reads each model once).
std::unique_ptr<Agent> MakeAgent(const std::string& name, const AgentOptions& options,
                                 const ModelFiles& files);

}  // namespace imaginav::imagination
