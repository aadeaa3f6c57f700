// The schedule of an experiment: every episode with its key, hash and files under
// OUT/episodes/, which of them are still pending, and running them J at a time. Each episode is
// written atomically to <key>.csv (its row plus the hash of what determined it) after its
// trajectory <key>.trajectory.csv, so a killed run resumes losing and duplicating nothing.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "experiment/config.h"

namespace imaginav::experiment {

extern const char* const kHashColumn;  // the episode file's last column

struct ScheduledEpisode {
  EpisodeSpec spec;
  std::string key, hash;
  std::string row_file, trajectory_file;
};

struct Schedule {
  std::string episodes_dir;
  std::vector<ScheduledEpisode> episodes;  // in the order of ExperimentConfig::Episodes()
  std::vector<size_t> pending;             // indices of the episodes not done yet
  size_t done() const { return episodes.size() - pending.size(); }
};

// Creates OUT/episodes/, removes the stale temporaries of killed runs there and in OUT (only
// those: see RemoveStaleTemporaries), and finds the pending episodes.
Schedule MakeSchedule(const ExperimentConfig& config, const std::string& out_dir);

// An episode is done when its row file parses, holds the expected hash and the episode columns,
// and its trajectory file exists (it is written first).
bool EpisodeDone(const ScheduledEpisode& e);

struct RunPendingOptions {
  size_t count = 0;  // how many of the pending episodes to run, in order
  int jobs = 1;      // worker threads, each with its own agents
  bool progress = true;
  std::function<void()> beside;  // runs on the first worker before its episodes
};
// Runs the first `count` pending episodes and writes their files; returns how many ran. The
// first error of any worker is rethrown once all have stopped.
size_t RunPending(const ExperimentConfig& config, const Schedule& schedule,
                  const RunPendingOptions& options);

}  // namespace imaginav::experiment
