// The schedule of an experiment: every episode with its key, hash and files under
// OUT/episodes/, which of them are still pending, and running them J at a time. Each episode is
// written atomically to <key>.csv (its row plus the hash of what determined it) after its
// trajectory <key>.trajectory.csv, so a killed run resumes losing and duplicating nothing.
#pragma once

#include <exception>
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
  std::string bag_file;    // with `episode: {bag: true}`; "" otherwise
  std::string record_dir;  // with `episode: {record: true}`; "" otherwise
  double cost = 1.0;       // estimated (EpisodeCost)
  int shard = 0;           // the shard that runs it
};

// A share of an experiment's episodes: shard `index` of `count`, index in [0, count).
struct Shard {
  int index = 0, count = 1;
};
// "K/N" with 0 <= K < N <= 10000; throws ValidationError naming `field` otherwise.
Shard ParseShard(const std::string& text, const std::string& field);

// The estimated cost of an episode: the length of its path (start through the goals) times the
// agent's factor (1 for the built-in agents, 1.6 for a 60 x 60 model, 2.4 for a 100 x 100 one,
// from the measured cycle times).
double EpisodeCost(const ExperimentConfig& config, const EpisodeSpec& e);
// The shard of every episode: largest cost first (ties by index) to the least loaded shard
// (ties by the lower shard). Deterministic; depends only on the costs and the count.
std::vector<int> AssignShards(const std::vector<double>& costs, int count);

struct Schedule {
  std::string episodes_dir;
  std::vector<ScheduledEpisode> episodes;  // in the order of ExperimentConfig::Episodes()
  size_t share = 0;                        // episodes of this run's shard
  std::vector<size_t> pending;             // indices of the shard's episodes not done yet
  size_t done() const { return share - pending.size(); }  // of the shard's
};

// Creates OUT/episodes/, removes the stale temporaries of killed runs there and in OUT (only
// those: see RemoveStaleTemporaries), assigns every episode its shard, and lists as pending the
// episodes of `shard` that are not done. The split covers all episodes, done or not, so shards
// started at different times agree on it.
Schedule MakeSchedule(const ExperimentConfig& config, const std::string& out_dir,
                      const Shard& shard = {});

// An episode is done when its row file parses, holds the expected hash and the episode columns,
// and its trajectory file exists (it is written first). When done and `row` is given, the row's
// episode cells (without the hash) are stored there.
bool EpisodeDone(const ScheduledEpisode& e, std::vector<std::string>* row = nullptr);

// Throws ValidationError naming the episode's row file when one exists that this experiment did
// not write (another configuration's hash): the results are gathered only from its own files.
void RequireNotForeign(const ScheduledEpisode& e);

// SIGINT or SIGTERM stopped a run: the episodes in flight were dropped (nothing of them is
// written), the finished ones stay; a rerun resumes. A second signal exits at once.
struct Interrupted : std::exception {
  Interrupted(int sig, size_t finished, size_t total) : signal(sig), done(finished), of(total) {}
  const char* what() const noexcept override { return "interrupted"; }
  int signal;
  size_t done, of;
};

struct RunPendingOptions {
  size_t count = 0;  // how many of the pending episodes to run, in order
  int jobs = 1;      // worker threads, each with its own agents
  bool progress = true;
  std::function<void()> beside;  // runs on the first worker before its episodes
};
// Runs the first `count` pending episodes and writes their files; returns how many ran. The
// first error of any worker is rethrown once all have stopped. SIGINT/SIGTERM while it runs:
// every worker stops within a control cycle and Interrupted is thrown.
size_t RunPending(const ExperimentConfig& config, const Schedule& schedule,
                  const RunPendingOptions& options);

}  // namespace imaginav::experiment
