// imaginav-experiment: runs an experiment file (experiments/*.yaml): every (map, path, agent,
// seed) episode, J at a time, resumable; then the tables, figures and summary.md.
#include <thread>

#include "bin/tool.h"
#include "core/io.h"
#include "core/options.h"
#include "experiment/runner.h"

using namespace imaginav;

int main(int argc, char** argv) {
  CLI::App app(
      "Runs an experiment: every episode of the file's maps, paths, agents and seeds, J at a\n"
      "time, each written to OUT/episodes/ as it finishes (a rerun skips finished episodes of\n"
      "the same configuration), then episodes.csv, table_navigation.csv,\n"
      "table_imagination.csv, trajectories_<map>.png, imagination_<map>.png and summary.md.",
      "imaginav-experiment");
  std::string config_file, out_dir;
  experiment::RunOptions ro;
  app.add_option("--experiment,-e", config_file, "experiment file (experiments/NAME.yaml)")
      ->required();
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--jobs,-j", ro.jobs, "parallel episodes (0: number of cores)");
  app.add_option("--max-episodes", ro.max_episodes,
                 "stop after running this many episodes (resume later)");

  return RunTool(app, argc, argv, [&] {
    RequireIntRange("command line", "--jobs", ro.jobs, 0, 1024);
    const experiment::ExperimentConfig config = experiment::ExperimentConfig::Load(config_file);
    CheckOutputDir(out_dir);
    const experiment::RunReport r = experiment::RunExperiment(config, out_dir, ro);
    if (r.complete) {
      OutputSet meta(out_dir);
      meta.Add(
          "run.yaml", RunMetadataYaml(app) + "resolved: |\n" + [&] {
            std::string t, line;
            for (char c : config.ResolvedText()) {
              line += c;
              if (c == '\n') {
                t += "  " + line;
                line.clear();
              }
            }
            return t;
          }());
      meta.Commit();
      std::fprintf(stderr,
                   "imaginav-experiment: %zu episodes (%zu run, %zu reused) in %.1f s -> %s\n",
                   r.total, r.ran, r.skipped, r.wall_s, out_dir.c_str());
    } else {
      std::fprintf(stderr, "imaginav-experiment: stopped after %zu episodes; %zu of %zu done\n",
                   r.ran, r.ran + r.skipped, r.total);
    }
  });
}
