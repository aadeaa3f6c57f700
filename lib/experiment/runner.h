// The experiment runner: every episode of an ExperimentConfig, J at a time (each episode on one
// thread), each written atomically to DIR/episodes/<key>.csv (the episode row plus the hash of
// what determined it) after its trajectory DIR/episodes/<key>.trajectory.csv. A rerun skips the
// episodes whose file holds the same hash, so a killed run resumes losing and duplicating
// nothing. When every episode is done, the run writes the results:
//   episodes.csv           every episode row, sorted by map, path, agent, seed
//   table_navigation.csv   the paper's Table III and more, one column per agent, paper:<agent>
//   table_imagination.csv  the paper's Table II and more, on the evaluation set of these maps
//   trajectories_<map>.png every agent's trajectories (the paper's Fig. 8)
//   imagination_<map>.png  one window per model, imagination over the truth (Fig. 6)
//   summary.md, run.yaml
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

// The paper's Table III values per agent: trajectory length [m], duration [s], velocity [m/s].
struct PaperNavigation {
  double length, duration, velocity;
};
const PaperNavigation* PaperValues(const std::string& agent);

}  // namespace imaginav::experiment
