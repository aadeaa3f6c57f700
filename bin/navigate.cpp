// imaginav-navigate: one navigation episode of a map path with one agent. Writes episode.csv
// (one row), trajectory.csv, trajectory.png and the final global costmap (map_server PGM + YAML).
#include "bin/common.h"
#include "bin/episode_flags.h"
#include "core/io.h"
#include "sim/bag_recorder.h"
#include "sim/episode.h"
#include "sim/figure.h"
#include "sim/record.h"

using namespace imaginav;

namespace {

struct Args {
  std::string map_path, path_name, agent_name = "none", models, out_dir, bag;
  sim::EpisodeOptions o;
  bool record = false, profile = false;
  sim::RecordOptions record_options;
};

void AddFlags(CLI::App& app, Args& a) {
  app.add_option("--map", a.map_path, "map file (YAML)")->required();
  app.add_option("--path", a.path_name, "path name in the map (p1, ...)")->required();
  app.add_option("--agent", a.agent_name,
                 "none, dilate, oracle, the name of any model NAME.pt in --models, an agent "
                 "preset NAME (agents/NAME.yaml beside --models, its episode options under the "
                 "flags given), or a model file path/NAME.pt or preset file path/NAME.yaml");
  app.add_option("--models", a.models, "folder of NAME.pt / NAME.yaml for model agents")
      ->default_str("./models if it exists, else the repository's models/");
  app.add_option("--out", a.out_dir, "output folder")->required();
  app.add_option(
      "--seed", a.o.seed,
      "seed of the laser noise and the start jitter (--start-jitter-xy, --start-jitter-deg)");
  tools::AddEpisodeFlags(app, a.o);
  app.add_option("--bag", a.bag,
                 "also write the episode as a ROS 1 bag FILE in simulated time (scan, odom, tf, "
                 "map, fused_map, imagination, plans, cmd_vel, markers; docs/ros.md), with "
                 "Debian's python3-rosbag (`make ros` installs it)");
  app.add_flag("--record", a.record,
               "also write record/: the episode over time (every cycle's pose, command, band and "
               "stage times, every scan's returns, every imagination window, every global plan, "
               "the fused map every --record-period s, and the events); imaginav-replay turns it "
               "into an animation");
  app.add_option("--record-period", a.record_options.fused_period,
                 "simulated seconds between two fused-map images of the record");
  app.add_flag("--profile", a.profile,
               "write profile.csv: wall-clock ms per control cycle of each stage (sense, fuse, "
               "imagine, plan, costmap, local, safety, step)");
  app.add_flag_callback(
      "--options-table",
      [] {
        std::cout << sim::EpisodeOptionsTable();
        throw CLI::Success();
      },
      "print every episode option (key, flag, type, default, meaning) as the Markdown table of "
      "docs/options.md, and exit");
}

const world::MapPath& FindPath(const world::Map& map, const Args& a) {
  if (const world::MapPath* path = map.FindPath(a.path_name)) return *path;
  std::string names;
  for (const auto& p : map.paths()) names += (names.empty() ? "" : ", ") + p.name;
  throw ValidationError(a.map_path, "--path", a.path_name,
                        "no such path in the map (it has: " + names + ")");
}

std::string ProfileCsv(const sim::StageProfile& p) {
  CsvWriter csv({"stage", "ms_per_cycle"});
  for (int st = 0; st < sim::StageProfile::kStages; ++st)
    csv.Col(sim::StageProfile::Name(st)).Col(p.PerCycle(st)).EndRow();
  return csv.str();
}

// The episode to its end, with the bag and the record where asked for (both live as long as
// the episode that observes them).
struct Recorders {
  std::unique_ptr<sim::BagRecorder> bag;
  std::unique_ptr<sim::EpisodeRecorder> record;
};
sim::EpisodeResult Drive(const Args& a, const world::MapPath& path, const imagination::Agent& agent,
                         sim::Episode& run, Recorders& rec) {
  std::unique_ptr<sim::BagRecorder>& recorder = rec.bag;
  std::unique_ptr<sim::EpisodeRecorder>& recording = rec.record;
  if (!a.bag.empty()) {
    recorder = std::make_unique<sim::BagRecorder>(a.bag);
    run.AddObserver(recorder.get());
  }
  if (a.record) {
    recording = std::make_unique<sim::EpisodeRecorder>(
        sim::RecordHeader::Of(run, a.map_path, path.name, agent.name()), a.record_options);
    run.AddObserver(recording.get());
  }
  while (run.Step()) {
  }
  sim::EpisodeResult r = run.Finish();
  if (recorder) recorder->Finish();
  return r;
}

void Run(Args& a, const CLI::App& app) {
  const std::string models_dir = tools::ModelsDir(a.models);
  sim::ApplyAgentPreset(a.agent_name, models_dir, a.o, tools::GivenEpisodeFlag(app), "command line",
                        "--agent");
  a.o.Validate();
  a.record_options.Validate();
  CheckOutputDir(a.out_dir);
  CheckFolderOwner(a.out_dir, app.get_name());
  // Held from here: a second writer into the folder is refused. Its writer list says what this
  // tool wrote there before; of that, what this run does not write again goes (an earlier
  // record, profile.csv), and nothing else is touched.
  WriterLock lock(a.out_dir, "imaginav-navigate");
  const world::Map map = tools::LoadMap(a.map_path);
  const world::MapPath& path = FindPath(map, a);
  const auto agent = imagination::MakeAgent(a.agent_name, a.o.Resolve().agent, models_dir,
                                            "command line", "--agent");
  sim::Episode run(map, path, *agent, a.o);
  Recorders recorders;
  const sim::EpisodeResult r = Drive(a, path, *agent, run, recorders);
  CsvWriter episode(sim::EpisodeColumns());
  sim::AddEpisodeCells(episode, map.name(), path.name, agent->name(), a.o.seed, r);
  episode.EndRow();
  OutputSet out(a.out_dir);
  if (a.profile) out.Add("profile.csv", ProfileCsv(run.profile()));
  out.Add("episode.csv", episode.str());
  out.Add("trajectory.csv", sim::TrajectoryCsv(r.trajectory));
  out.Add("trajectory.png", EncodePng(sim::EpisodeFigure(map, path, r, agent->name())));
  AddMapServerCosts(out, "costmap", r.global_costmap);
  if (recorders.record) recorders.record->AddTo(out, "record");
  // What ran, presets applied and files by absolute path: it reruns as --config as written.
  std::map<std::string, std::string> resolved = tools::ResolvedEpisodeFlags(a.o);
  resolved["models"] = std::filesystem::absolute(models_dir).lexically_normal().string();
  out.Add("run.yaml", RunMetadataYaml(app, resolved, true));
  out.Commit();  // the summary after it: an error is then the only line
  lock.Replace(out);
  std::fprintf(stderr, "%s %s %s: %s after %.1f s, %.2f m, under objects %.1f%%\n",
               map.name().c_str(), path.name.c_str(), agent->name().c_str(),
               sim::EndReasonName(r.reason), r.duration, r.path_length,
               100.0 * r.share_under_objects);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Runs one navigation episode (scan, imagination, OctoMap fusion, A* or Dijkstra, the\n"
      "Ceres elastic band or DWA, diff-drive robot) and writes episode.csv, trajectory.csv, "
      "trajectory.png and\n"
      "costmap.pgm/.yaml (the final global costmap), with --record also record/. An episode that "
      "fails is a row with its\n"
      "reason (collision, timeout, no_path, stuck), not an error.",
      "imaginav-navigate");
  app.footer(
      "Example: imaginav-navigate --map maps/test/scenario8.yaml --path p4 --agent unet60ext --out "
      "/tmp/episode");
  Args a;
  AddFlags(app, a);
  return RunTool(app, argc, argv, [&] { Run(a, app); });
}
