#include "bin/tool.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/io.h"
#include "core/progress.h"
#include "core/yaml_reader.h"

namespace imaginav {
namespace {

// CLI11 config reader for YAML files: top-level keys are option names (without dashes),
// scalars or lists of scalars.
// The long names of an app's options (without dashes), --help and --config aside.
std::vector<std::string> OptionNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* opt : app.get_options())
    for (const auto& n : opt->get_lnames())
      if (n != "help" && n != "config") names.push_back(n);
  return names;
}

// The options that name files or folders: in a --config file their relative values are
// relative to that file, as paths inside map and experiment files are.
bool IsPathOption(const std::string& name) {
  static const std::vector<std::string> kPaths = {
      "map", "maps",       "model",      "models", "data",     "out",    "init",
      "tol", "experiment", "placements", "paths",  "scenario", "catalog"};
  return std::find(kPaths.begin(), kPaths.end(), name) != kPaths.end();
}

// The file named by --config FILE or --config=FILE ("" for none).
std::string ConfigFile(int argc, char** argv) {
  std::string file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) file = argv[i + 1];
    if (a.rfind("--config=", 0) == 0) file = a.substr(9);
  }
  return file;
}

// The former spellings (DeprecateFlag): one warning line when a command line or a --config file
// uses one.
std::map<std::string, std::string>& Deprecated() {
  static std::map<std::string, std::string> flags;
  return flags;
}

void WarnIfDeprecated(const std::string& tool, const std::string& flag) {
  const auto it = Deprecated().find(flag);
  if (it != Deprecated().end())
    std::fprintf(stderr, "%s: warning: %s is deprecated and goes in the next release: use %s\n",
                 tool.c_str(), flag.c_str(), it->second.c_str());
}

class YamlConfig : public CLI::Config {
 public:
  YamlConfig(const CLI::App* app, std::string config_dir)
      : app_(app), config_dir_(std::move(config_dir)) {}

  std::string to_config(const CLI::App* app, bool, bool, std::string) const override {
    return RunMetadataYaml(*app);
  }

  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override {
    std::stringstream ss;
    ss << input.rdbuf();
    YAML::Node root;
    try {  // the project's strict reader: duplicate keys and alias bombs are errors
      root = ParseYamlText(ss.str(), "--config");
    } catch (const InputError& e) {
      throw CLI::ConfigError((e.field().empty() ? "" : e.field() + ": ") + e.reason());
    }
    std::vector<CLI::ConfigItem> items;
    if (root.IsNull()) return items;
    const std::vector<std::string> names = OptionNames(*app_);
    if (!root.IsMap()) throw CLI::ConfigError("--config file: expected a mapping of options");
    // A run.yaml this tool wrote: its options again (flags given win). Unset options and values
    // that are the option's default (a default in words among them) are left to the defaults.
    const bool run_yaml = root["tool"] && root["options"] && root["tool"].IsScalar();
    if (run_yaml && root["tool"].Scalar() != app_->get_name())
      throw CLI::ConfigError("a run.yaml of " + root["tool"].Scalar() + ", not of " +
                             app_->get_name());
    if (run_yaml && !root["options"].IsMap())
      throw CLI::ConfigError("run.yaml: options: expected a mapping of options");
    const YAML::Node options = run_yaml ? root["options"] : root;
    for (const auto& kv : options) {
      CLI::ConfigItem item;
      if (!kv.first.IsScalar()) throw CLI::ConfigError("--config file: option names must be plain");
      item.name = kv.first.Scalar();
      // Strict like experiment files: an unknown key is an error naming it and the valid ones.
      if (std::find(names.begin(), names.end(), item.name) == names.end()) {
        std::string valid;
        for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
        throw CLI::ConfigError("unknown key '" + item.name + "'" + DidYouMean(item.name, names) +
                               "; the keys are the long flag names: " + valid);
      }
      WarnIfDeprecated(app_->get_name(), "--" + item.name);
      const YAML::Node& v = kv.second;
      if (run_yaml) {
        const CLI::Option* given = app_->get_option_no_throw("--" + item.name);
        if (v.IsNull() || (given && v.IsScalar() && v.Scalar() == given->get_default_str()))
          continue;
      }
      item.inputs = Inputs(item.name, v);
      const CLI::Option* opt = app_->get_option_no_throw("--" + item.name);
      if (opt && opt->get_type_name() == "PATH" && !config_dir_.empty())
        for (auto& in : item.inputs)
          if (!in.empty() && std::filesystem::path(in).is_relative())
            in = (std::filesystem::path(config_dir_) / in).lexically_normal().string();
      items.push_back(std::move(item));
    }
    return items;
  }

 private:
  // A key's value: a scalar or a list of scalars.
  static std::vector<std::string> Inputs(const std::string& name, const YAML::Node& v) {
    if (v.IsScalar()) return {v.Scalar()};
    if (!v.IsSequence())
      throw CLI::ConfigError("--config file: option '" + name + "' must be a scalar or list");
    std::vector<std::string> inputs;
    for (const auto& e : v) {
      if (!e.IsScalar())
        throw CLI::ConfigError("--config file: option '" + name + "' must be scalars");
      inputs.push_back(e.Scalar());
    }
    return inputs;
  }

  const CLI::App* app_;
  std::string config_dir_;  // the --config file's folder
};

}  // namespace

constexpr std::uintmax_t kMaxConfigBytes = 1 << 20;

// A seed: a non-negative integer that fits a signed 64-bit integer, like an experiment's seeds.
const CLI::Validator kSeed(
    [](std::string& text) -> std::string {
      if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
        return "a seed is a non-negative integer, got '" + text + "'";
      if (text.size() > 19 || (text.size() == 19 && text > "9223372036854775807"))
        return "a seed is at most 9223372036854775807, got " + text;
      return "";
    },
    "SEED");

// A number, an integer or a bool is never empty: CLI11 would read '' as 0 (or false).
const CLI::Validator kNotEmpty(
    [](std::string& text) -> std::string {
      return text.find_first_not_of(" \t") == std::string::npos
                 ? "an empty value; give one (a flag with nothing after it, or a YAML key without "
                   "a value)"
                 : "";
    },
    "");
// A bool is `true` or `false`, nothing else ("2", "yes", "on" and "1" are refused).
const CLI::Validator kTrueFalse(
    [](std::string& text) -> std::string {
      return text == "true" || text == "false" ? "" : "expected true or false, got '" + text + "'";
    },
    "");

void DeprecateFlag(const std::string& old, const std::string& current) {
  Deprecated()[old] = current;
}

namespace {

// Help shows each option's default, except where the tool named it in words ("model's") and for
// required options, whose initial value is no default. Seeds are checked as experiment files
// check them, before CLI11 converts (and would saturate) them.
void PrepareOptions(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    const auto& long_names = opt->get_lnames();
    if (std::find(long_names.begin(), long_names.end(), "seed") != long_names.end())
      opt->check(kSeed);
    if (std::any_of(long_names.begin(), long_names.end(), IsPathOption) &&
        opt->get_type_name() == "TEXT")
      opt->type_name("PATH");
    const std::string type = opt->get_type_name();
    if (opt->get_expected_min() > 0 &&
        (type == "FLOAT" || type == "INT" || type == "UINT" || type == "BOOLEAN"))
      opt->check(kNotEmpty);
    if (opt->get_expected_min() > 0 && type == "BOOLEAN") opt->check(kTrueFalse);
    if (opt->get_required())
      opt->default_str("");
    else if (opt->get_default_str().empty())
      opt->capture_default_str();
    // A bool's default in the words it is given in (CLI11 writes 1 and 0).
    if (opt->get_type_name() == "BOOLEAN" && opt->get_default_str() == "1")
      opt->default_str("true");
    if (opt->get_type_name() == "BOOLEAN" && opt->get_default_str() == "0")
      opt->default_str("false");
  }
}

// CLI11 reads the --config file itself: what it must not read (a FIFO blocks, a device never
// ends) and what is too large to be options are refused before it opens the file. Returns why,
// or nullptr.
const char* RefusedConfigFile(const std::string& config_file) {
  std::error_code ec;
  if (std::filesystem::exists(config_file, ec) &&
      !std::filesystem::is_regular_file(config_file, ec))
    return "not a regular file";
  if (std::filesystem::is_regular_file(config_file, ec) &&
      std::filesystem::file_size(config_file, ec) > kMaxConfigBytes)
    return "larger than the 1 MiB limit of a --config file";
  return nullptr;
}

// "--flag" of a command-line argument "--flag=value" or "--flag"; "" for anything else.
std::string FlagName(const std::string& arg) {
  if (arg.rfind("--", 0) != 0 || arg.size() == 2) return "";
  return arg.substr(2, arg.find('=') == std::string::npos ? std::string::npos : arg.find('=') - 2);
}

std::vector<std::string> Dashed(const std::vector<std::string>& names) {
  std::vector<std::string> dashed;
  dashed.reserve(names.size());
  for (const auto& n : names) dashed.push_back("--" + n);
  return dashed;
}

// The first unknown flag of the command line, with the nearest known one ("" when every flag
// is known). Reported first, even when a required flag is missing too (CLI11 reports the
// missing one and never reaches the extras).
std::string UnknownFlag(const CLI::App& app, int argc, char** argv) {
  std::vector<std::string> known = {"help", "config"};
  std::vector<const CLI::App*> apps = {&app};
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    apps.push_back(sub);
  for (const CLI::App* a : apps)
    for (const auto& n : OptionNames(*a)) known.push_back(n);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    const std::string flag = FlagName(arg);
    if (flag.empty() || std::find(known.begin(), known.end(), flag) != known.end()) continue;
    return "unknown flag --" + flag + DidYouMean("--" + flag, Dashed(known));
  }
  return "";
}

// Parses the command line; -1 when the body is to run, else the exit status (help, an option
// table printed, or a one-line error: 2).
int Parse(CLI::App& app, int argc, char** argv, const std::string& config_file) {
  const std::string name = app.get_name();
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {  // a flag that prints and exits (e.g. --options-table)
    return app.exit(e);
  } catch (const CLI::ConfigError& e) {
    // Name the --config file: the formatter only sees its text.
    std::fprintf(stderr, "%s: error: %s%s\n", name.c_str(),
                 config_file.empty() ? "" : (config_file + ": ").c_str(), e.what());
  } catch (const CLI::ExtrasError& e) {
    // Unknown flags: suggest the nearest one.
    std::string hint;
    const std::vector<std::string> names = OptionNames(app);
    for (int i = 1; i < argc && hint.empty(); ++i) {
      const std::string flag = FlagName(argv[i]);
      if (!flag.empty() && std::find(names.begin(), names.end(), flag) == names.end())
        hint = DidYouMean("--" + flag, Dashed(names));
    }
    std::fprintf(stderr, "%s: error: %s%s\n", name.c_str(), e.what(), hint.c_str());
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), e.what());
  } catch (const InputError& e) {  // raised while options were read (e.g. a --config file)
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error while reading the options: %s\n", name.c_str(),
                 e.what());
    return 1;
  }
  return 2;
}

}  // namespace

int RunToolWithStatus(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  GuardInputs();  // the writer rule: no output of this process replaces one of its inputs
  const std::string name = app.get_name();
  const std::string config_file = ConfigFile(argc, argv);
  app.config_formatter(std::make_shared<YamlConfig>(
      &app, config_file.empty() ? std::string()
                                : std::filesystem::path(config_file).parent_path().string()));
  app.set_config("--config", "", "read options from a YAML file (flags given too override it)");
  PrepareOptions(app);
  if (!config_file.empty()) {
    if (const char* why = RefusedConfigFile(config_file)) {
      std::fprintf(stderr, "%s: error: %s: %s\n", name.c_str(), config_file.c_str(), why);
      return 2;
    }
    NoteInput(config_file);  // an input: no output of the tool may replace it
  }
  if (const std::string unknown = UnknownFlag(app, argc, argv); !unknown.empty()) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), unknown.c_str());
    return 2;
  }
  // A former spelling on the command line: one warning line, then it works as the current one
  // (the --config file's keys are checked as they are read).
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    WarnIfDeprecated(name, arg.substr(0, arg.find('=')));
  }
  if (const int status = Parse(app, argc, argv, config_file); status >= 0) return status;
  try {
    return body();
  } catch (const InputError& e) {
    Progress::ClearLine();  // the error is the one line left
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    Progress::ClearLine();
    std::fprintf(stderr, "%s: internal error: %s\n", name.c_str(), e.what());
    return 1;
  }
}

int RunTool(CLI::App& app, int argc, char** argv, const std::function<void()>& body) {
  return RunToolWithStatus(app, argc, argv, [&] {
    body();
    return 0;
  });
}

std::string RunMetadataYaml(const CLI::App& app, const std::map<std::string, std::string>& resolved,
                            bool absolute_paths) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "tool" << YAML::Value << app.get_name();
  e << YAML::Key << "revision" << YAML::Value << GitRevision();
  e << YAML::Key << "options" << YAML::Value << YAML::BeginMap;
  for (const CLI::Option* opt : app.get_options()) {
    const std::string& lname = opt->get_lnames().empty() ? std::string() : opt->get_lnames()[0];
    if (lname.empty() || lname == "help" || lname == "config") continue;
    std::vector<std::string> vals = opt->count() ? opt->results() : std::vector<std::string>{};
    if (vals.empty() && !opt->get_default_str().empty()) vals = {opt->get_default_str()};
    if (const auto r = resolved.find(lname); r != resolved.end()) vals = {r->second};
    // A file or folder by its absolute path: the run.yaml reruns as --config from any folder
    // (a --config file's relative paths are relative to that file).
    if (absolute_paths && opt->get_type_name() == "PATH" && opt->count())
      for (auto& v : vals)
        if (!v.empty()) v = std::filesystem::absolute(v).lexically_normal().string();
    e << YAML::Key << lname << YAML::Value;
    if (opt->get_expected_max() > 1 || vals.size() > 1) {
      e << YAML::Flow << YAML::BeginSeq;
      for (auto& v : vals) e << v;
      e << YAML::EndSeq;
    } else if (vals.empty()) {
      e << YAML::Null;
    } else {
      e << vals[0];
    }
  }
  e << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace imaginav
