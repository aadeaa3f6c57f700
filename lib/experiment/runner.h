// The experiment runner: the schedule (experiment/schedule.h) runs every pending episode of an
// ExperimentConfig, J at a time, the imagination evaluation beside them when an agent uses a
// model; once every episode is done the report (experiment/report.h) writes the results.
//
// Sharded (--shard K/N): the run does only shard K's pending episodes and writes no report;
// several shards, on one host or on several sharing the folder, may run at once. A report-only
// run (--report-only) then runs the evaluation and writes the results from the finished
// episode files, listing the episodes still missing.
#pragma once

#include <string>
#include <vector>

#include "experiment/config.h"
#include "experiment/schedule.h"

namespace imaginav::experiment {

struct RunOptions {
  int jobs = 0;                 // parallel episodes; 0: the number of cores
  long long max_episodes = -1;  // stop after running this many (tests: a run cut short)
  bool progress = true;
  Shard shard;                  // this run's share of the episodes
  bool report_only = false;     // run nothing; write the results of the finished episodes
  bool force = false;           // clear another experiment's results from the folder first
  std::string run_yaml;         // the tool's run.yaml, written with the results as one set
  bool self_contained = false;  // report.html with its images inlined (one file to send)
};

struct RunReport {
  size_t total = 0, skipped = 0, ran = 0;
  bool complete = false;  // every episode done and the results written
  bool reported = false;  // the results were written (a report-only run also with missing ones)
  std::vector<std::string> missing;  // report-only: keys of the episodes not finished
  size_t rerun = 0;       // pending episodes whose files held another configuration's hash
  std::string rerun_why;  // what changed (the lines of the configuration), when known
  double wall_s = 0.0;
};

// The folder is locked for the run (experiment/folder.h): another experiment's results or a
// running experiment of another configuration there is a ValidationError.
RunReport RunExperiment(const ExperimentConfig& config, const std::string& out_dir,
                        const RunOptions& options);

}  // namespace imaginav::experiment
