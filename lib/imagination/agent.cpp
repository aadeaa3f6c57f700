#include "imagination/agent.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/options.h"
#include "core/yaml_reader.h"
#include "imagination/metrics.h"
#include "sensing/egocentric.h"
#include "world/map.h"

namespace imaginav::imagination {

std::vector<signed char> ImaginationOccupancy(const ImaginationWindow& w) {
  std::vector<signed char> v(w.occupied.size());
  for (size_t i = 0; i < v.size(); ++i)
    v[i] = w.occupied.data()[i] ? 100 : w.mask.data()[i] > 0.f ? 0 : -1;
  return v;
}

namespace fs = std::filesystem;

void AgentOptions::Declare(OptionTable& t) {
  t.Number("dilate_radius", dilate_radius, "m", Range::NonNegative(), "radius of the dilate agent")
      .Group("imaginer", imaginer);
}

void AgentOptions::Validate() const {
  ValidateDeclared(*this, "agent options");
  imaginer.Validate();
}

namespace {

class NoneAgent : public Agent {
 public:
  NoneAgent() : Agent("none") {}
  bool imagines() const override { return false; }
  ImaginationWindow Imagine(const AgentInput& in) const override {
    return {Grid8(in.observation->width(), in.observation->height(), in.observation->resolution(),
                  in.observation->origin(), 0),
            GridF(in.observation->width(), in.observation->height(), in.observation->resolution(),
                  in.observation->origin(), 0.f)};
  }
};

class OracleAgent : public Agent {
 public:
  OracleAgent() : Agent("oracle") {}
  ImaginationWindow Imagine(const AgentInput& in) const override {
    const Grid8& obs = *in.observation;
    return {sensing::GroundTruth(*in.map, in.pose.position(), obs.width(), false),
            GridF(obs.width(), obs.height(), obs.resolution(), obs.origin(), 1.f)};
  }
};

class DilateAgent : public Agent {
 public:
  explicit DilateAgent(double radius) : Agent("dilate"), radius_(radius) {}
  ImaginationWindow Imagine(const AgentInput& in) const override {
    const Grid8& obs = *in.observation;
    const int r = static_cast<int>(std::lround(radius_ / obs.resolution()));
    Grid8 occupied = obs;
    occupied.data() = DilatedHits(obs.data(), obs.width(), r);
    return {std::move(occupied), GaussianHitMask(sensing::ObjectHits(obs))};
  }

 private:
  double radius_;
};

class ModelAgent : public Agent {
 public:
  ModelAgent(const std::string& name, const ModelFiles& files, const ImaginerOptions& options)
      : Agent(name), model_(files, options) {}
  ImaginationWindow Imagine(const AgentInput& in) const override {
    Imagination im = model_.Run(*in.observation);
    return {std::move(im.occupied), std::move(im.mask)};
  }
  const Imaginer* model() const override { return &model_; }
  sensing::ObservationSpec observation() const override { return model_.info().observation; }

 private:
  Imaginer model_;
};

std::string Available(const std::string& models_dir) {
  std::string names;
  for (const auto& n : BuiltinAgents()) names += (names.empty() ? "" : ", ") + n;
  for (const auto& n : ModelAgents(models_dir)) names += ", " + n;
  for (const auto& n : AgentPresets(models_dir)) names += ", " + n;
  return names;
}

std::string Suggestion(const std::string& name, const std::string& models_dir) {
  std::vector<std::string> names = BuiltinAgents();
  for (const auto& n : ModelAgents(models_dir)) names.push_back(n);
  for (const auto& n : AgentPresets(models_dir)) names.push_back(n);
  return DidYouMean(name, names);
}

bool PlainStem(const std::string& name) {
  return !name.empty() && name != "." && name != ".." &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
         });
}

}  // namespace

const std::vector<BuiltinAgentEntry>& BuiltinAgentRegistry() {
  static const std::vector<BuiltinAgentEntry> entries = {
      {"none", "imagines nothing (the laser alone)",
       [](const AgentOptions&) -> std::unique_ptr<Agent> { return std::make_unique<NoneAgent>(); }},
      {"dilate", "the object returns dilated by a disk of dilate_radius",
       [](const AgentOptions& o) -> std::unique_ptr<Agent> {
         return std::make_unique<DilateAgent>(o.dilate_radius);
       }},
      {"oracle", "the exact footprints of the true map",
       [](const AgentOptions&) -> std::unique_ptr<Agent> {
         return std::make_unique<OracleAgent>();
       }},
  };
  return entries;
}

const std::vector<std::string>& BuiltinAgents() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    n.reserve(BuiltinAgentRegistry().size());
    for (const auto& e : BuiltinAgentRegistry()) n.emplace_back(e.name);
    return n;
  }();
  return names;
}

namespace {
std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

bool IsBuiltinAgent(const std::string& name) {
  const auto& b = BuiltinAgents();
  return std::find(b.begin(), b.end(), Lower(name)) != b.end();
}

void RefuseBuiltinCase(const std::string& name, const std::string& source,
                       const std::string& field) {
  const auto& b = BuiltinAgents();
  if (IsBuiltinAgent(name) && std::find(b.begin(), b.end(), name) == b.end())
    throw ValidationError(source, field, name,
                          "is the built-in agent '" + Lower(name) +
                              "' in another case; built-in names are reserved in any case: "
                              "write '" +
                              Lower(name) + "'");
}

void CheckModelFileName(const std::string& path, const std::string& source,
                        const std::string& field) {
  const fs::path p(path);
  if (p.extension() != ".pt") throw ValidationError(source, field, path, "must end in .pt");
  const std::string stem = p.stem().string();
  if (!world::IsSafeName(stem) || fs::path(stem).extension() == ".pt")
    throw ValidationError(source, field, path,
                          std::string("the model's name (the file's stem) ") +
                              world::kSafeNameRule + ", and does not end in .pt itself");
  if (IsBuiltinAgent(stem))
    throw ValidationError(source, field, path,
                          "is named like the built-in agent '" + stem +
                              "' (in any case): the name would mean the built-in; choose another");
}

std::vector<std::string> ModelAgents(const std::string& models_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(models_dir, ec)) {
    const fs::path& p = e.path();
    if (p.extension() != ".pt") continue;
    fs::path meta = p;
    meta.replace_extension(".yaml");
    // A model named like a built-in agent is never listed: the name means the built-in.
    if (fs::is_regular_file(p, ec) && fs::is_regular_file(meta, ec) &&
        !IsBuiltinAgent(p.stem().string()))
      names.push_back(p.stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string ModelAgentFile(const std::string& name, const std::string& models_dir,
                           const std::string& source, const std::string& field) {
  if (!PlainStem(name))
    throw ValidationError(source, field, name,
                          "an agent name is a built-in agent or a model file's stem (letters, "
                          "digits, '_', '-', '.')");
  const fs::path pt = fs::path(models_dir) / (name + ".pt");
  const fs::path meta = fs::path(models_dir) / (name + ".yaml");
  std::error_code ec;
  if (!fs::is_regular_file(pt, ec))
    throw ValidationError(
        source, field, name,
        "unknown agent: neither built in nor a model " + pt.string() + " nor a preset " +
            (fs::path(AgentsDir(models_dir)) / (name + ".yaml")).string() +
            " (available: " + Available(models_dir) + ")" + Suggestion(name, models_dir));
  if (!fs::is_regular_file(meta, ec))
    throw ValidationError(source, field, name,
                          "model " + pt.string() + " has no metadata file " + meta.string());
  return pt.string();
}

std::string AgentsDir(const std::string& models_dir) {
  return (fs::path(models_dir.empty() ? "." : models_dir) / ".." / "agents")
      .lexically_normal()
      .string();
}

std::vector<std::string> AgentPresets(const std::string& models_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(AgentsDir(models_dir), ec)) {
    const fs::path& p = e.path();
    if (p.extension() == ".yaml" && fs::is_regular_file(p, ec) &&
        world::IsSafeName(p.stem().string()) && !IsBuiltinAgent(p.stem().string()))
      names.push_back(p.stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::optional<AgentPreset> FindAgentPreset(const std::string& name, const std::string& models_dir,
                                           const std::string& source, const std::string& field) {
  std::error_code ec;
  fs::path file;
  if (fs::path(name).extension() == ".yaml") {
    file = name;
    if (!fs::is_regular_file(file, ec))
      throw ValidationError(source, field, name, "no such agent preset file");
  } else {
    if (!PlainStem(name) || IsBuiltinAgent(name)) return std::nullopt;
    file = fs::path(AgentsDir(models_dir)) / (name + ".yaml");
    if (!fs::is_regular_file(file, ec)) return std::nullopt;
  }
  AgentPreset p;
  p.file = file.string();
  p.name = file.stem().string();
  if (!world::IsSafeName(p.name) || IsBuiltinAgent(p.name))
    throw ValidationError(source, field, name,
                          std::string("an agent preset's name (the file's stem) ") +
                              world::kSafeNameRule + " and is not a built-in agent's");
  if (fs::is_regular_file(fs::path(models_dir) / (p.name + ".pt"), ec))
    throw ValidationError(p.file, "", p.name,
                          "the preset is named like the model " +
                              (fs::path(models_dir) / (p.name + ".pt")).string() +
                              ": the name would mean two agents; rename the preset");
  const YamlReader root(p.file, LoadYamlFile(p.file));
  root.RequireMap();
  root.RequireKnownKeys({"agent", "description", "episode"});
  p.agent = root["agent"].AsString();
  if (root.Has("description")) p.description = root["description"].AsString();
  if (root.Has("episode")) root["episode"].RequireMap();
  try {
    RefuseBuiltinCase(p.agent, p.file, "agent");
    if (!IsBuiltinAgent(p.agent)) {
      if (!PlainStem(p.agent) || fs::path(p.agent).extension() == ".yaml" ||
          fs::path(p.agent).extension() == ".pt" ||
          fs::is_regular_file(fs::path(AgentsDir(models_dir)) / (p.agent + ".yaml"), ec))
        throw ValidationError(p.file, "agent", p.agent,
                              "a preset runs a built-in agent or a model of the models folder, "
                              "not a file or another preset");
      ModelAgentFile(p.agent, models_dir, p.file, "agent");
    }
  } catch (const InputError& e) {
    root["agent"].Fail(e.reason());
  }
  return p;
}

std::unique_ptr<Agent> MakeAgent(const std::string& name, const AgentOptions& options,
                                 const std::string& models_dir, const std::string& source,
                                 const std::string& field) {
  options.Validate();
  if (const auto preset = FindAgentPreset(name, models_dir, source, field)) {
    auto agent = MakeAgent(preset->agent, options, models_dir, preset->file, "agent");
    agent->LabelAs(preset->name);
    return agent;
  }
  RefuseBuiltinCase(name, source, field);
  for (const auto& e : BuiltinAgentRegistry())
    if (name == e.name) return e.make(options);
  const fs::path as_path(name);
  if (as_path.extension() == ".pt") {  // a model file named by its path: the agent is its stem
    std::error_code ec;
    if (!fs::is_regular_file(as_path, ec))
      throw ValidationError(source, field, name, "no such model file");
    if (IsBuiltinAgent(as_path.stem().string()))
      throw ValidationError(source, field, name,
                            "a model file named like a built-in agent would be labelled as it; "
                            "rename the file");
    return MakeAgent(as_path.stem().string(), options, ModelFiles::Read(name));
  }
  return MakeAgent(name, options,
                   ModelFiles::Read(ModelAgentFile(name, models_dir, source, field)));
}

std::unique_ptr<Agent> MakeAgent(const std::string& name, const AgentOptions& options,
                                 const ModelFiles& files) {
  options.Validate();
  return std::make_unique<ModelAgent>(name, files, options.imaginer);
}

}  // namespace imaginav::imagination
