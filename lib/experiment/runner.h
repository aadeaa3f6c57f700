// The experiment runner: the schedule (experiment/schedule.h) runs every pending episode of an
// ExperimentConfig, J at a time, the imagination evaluation beside them when an agent uses a
// model; once every episode is done the report (experiment/report.h) writes the results.
#pragma once

#include <string>

#include "experiment/config.h"

namespace imaginav::experiment {

struct RunOptions {
  int jobs = 0;                 // parallel episodes; 0: the number of cores
  long long max_episodes = -1;  // stop after running this many (tests: a run cut short)
  bool progress = true;
};

struct RunReport {
  size_t total = 0, skipped = 0, ran = 0;
  bool complete = false;  // every episode done and the results written
  double wall_s = 0.0;
};

RunReport RunExperiment(const ExperimentConfig& config, const std::string& out_dir,
                        const RunOptions& options);

}  // namespace imaginav::experiment
