// imaginav-experiment: runs an experiment file (experiments/*.yaml): every (map, path, agent,
// seed) episode, J at a time, resumable; then the tables, figures and summary.md. With
// --shard K/N only shard K's episodes (no results), with --report-only only the results.
#include <thread>

#include "bin/common.h"
#include "bin/tool.h"
#include "core/io.h"
#include "core/options.h"
#include "experiment/runner.h"

using namespace imaginav;

namespace {

std::string Indented(const std::string& text) {
  std::string t, line;
  for (char c : text) {
    line += c;
    if (c == '\n') {
      t += "  " + line;
      line.clear();
    }
  }
  return t;
}

// The run's last line, and its exit status: 3 when --report-only found episodes missing.
int Report(const experiment::RunReport& r, const experiment::RunOptions& ro,
           const std::string& shard_text, const std::string& out_dir) {
  if (!r.missing.empty()) {
    std::string keys;
    for (size_t i = 0; i < r.missing.size() && i < 10; ++i) keys += " " + r.missing[i];
    std::fprintf(stderr,
                 "imaginav-experiment: %zu of %zu episodes missing (results cover the %zu "
                 "finished):%s%s\n",
                 r.missing.size(), r.total, r.skipped, keys.c_str(),
                 r.missing.size() > 10 ? " ..." : "");
    return 3;
  }
  if (r.complete)
    std::fprintf(stderr,
                 "imaginav-experiment: %zu episodes (%zu run, %zu reused) in %.1f s -> %s\n",
                 r.total, r.ran, r.skipped, r.wall_s, out_dir.c_str());
  else
    std::fprintf(stderr, "imaginav-experiment: %s%zu of %zu episodes done (%zu run now)\n",
                 ro.shard.count > 1 ? ("shard " + shard_text + ": ").c_str() : "stopped; ",
                 r.ran + r.skipped, r.total, r.ran);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Runs an experiment: every episode of the file's maps, paths, agents and seeds, J at a\n"
      "time, each written to OUT/episodes/ as it finishes (a rerun skips finished episodes of\n"
      "the same configuration), then episodes.csv, table_navigation.csv, stats.csv,\n"
      "table_imagination.csv, figures/ (gnuplot: box plots, paths, imagination panels, each with\n"
      "its script and data) and summary.md; docs/metrics.md defines every column.\n"
      "On a cluster: one run per shard (--shard K/N, K = 0..N-1, also at the same time and on\n"
      "several hosts sharing OUT), then one --report-only run. Exit status 3: --report-only\n"
      "found episodes missing (it lists them and writes the results of the others).\n"
      "One experiment per folder: OUT/experiment.lock names it; a folder holding another\n"
      "experiment's results is refused (exit 2) unless --force, and so is a folder in use by a\n"
      "running experiment of another configuration (shards of the same one may share it).\n\n"
      "Example: imaginav-experiment -e experiments/quick.yaml --out results/quick --jobs 2",
      "imaginav-experiment");
  std::string config_file, out_dir, shard_text = "0/1";
  experiment::RunOptions ro;
  app.add_option("--experiment,-e", config_file, "experiment file (experiments/NAME.yaml)")
      ->required();
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--jobs,-j", ro.jobs, "parallel episodes (0: number of cores)");
  app.add_option("--max-episodes", ro.max_episodes,
                 "stop after running this many episodes (resume later)");
  app.add_option("--shard", shard_text,
                 "run only shard K of N (K/N, 0 <= K < N; Slurm: $SLURM_ARRAY_TASK_ID/N); "
                 "writes no results");
  app.add_flag("--self-contained", ro.self_contained,
               "report.html with every image inlined (data: URIs, no links to PDFs or scripts): "
               "one file to send");
  app.add_flag("--report-only", ro.report_only,
               "run no episode: write the results from the finished episode files");
  app.add_flag("--force", ro.force,
               "the folder holds another experiment's results: remove them (episodes/, the "
               "tables, figures, summary.md, run.yaml; nothing else) and start clean");

  return RunToolWithStatus(app, argc, argv, [&] {
    RequireIntRange("command line", "--jobs", ro.jobs, 0, 1024);
    if (ro.max_episodes < -1)
      throw ValidationError("command line", "--max-episodes", std::to_string(ro.max_episodes),
                            "expected a count of episodes (-1, the default: no limit)");
    ro.shard = experiment::ParseShard(shard_text, "--shard");
    if (ro.report_only && ro.shard.count > 1)
      throw ValidationError("command line", "--report-only", "",
                            "reports cover every shard: drop --shard");
    const experiment::ExperimentConfig config = experiment::ExperimentConfig::Load(config_file);
    ro.jobs = tools::CapJobs(ro.jobs, "--jobs");
    CheckOutputDir(out_dir);
    ro.run_yaml = RunMetadataYaml(app) + "resolved: |\n" + Indented(config.ResolvedText());
    try {
      return Report(experiment::RunExperiment(config, out_dir, ro), ro, shard_text, out_dir);
    } catch (const experiment::Interrupted& i) {
      std::fprintf(stderr,
                   "imaginav-experiment: interrupted after %zu of %zu episodes; run the same "
                   "command to resume\n",
                   i.done, i.of);
      return 128 + i.signal;
    }
  });
}