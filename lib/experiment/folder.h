// One experiment per output folder. OUT/experiment.lock holds the identity of the experiment
// whose results the folder holds (its resolved configuration, the code identity and the content
// hashes of its maps and models) and is flock()ed for as long as a run uses the folder:
//   - a run alone in the folder takes it exclusively, checks that the folder holds no other
//     experiment's results (or clears them with --force), writes its identity and keeps a
//     shared lock;
//   - a run that finds the folder in use joins only when its identity is the same (shards of
//     one experiment, on one host or several sharing the folder over NFS, which maps flock to
//     POSIX locks); any other is refused with a ValidationError (exit 2).
#pragma once

#include <string>

#include "experiment/config.h"

namespace imaginav::experiment {

class FolderLock {
 public:
  // Throws ValidationError naming the folder when another experiment holds or uses it, or
  // IoError when the lock file cannot be made. `force` clears another experiment's results
  // (only what an experiment writes) when the folder is not in use.
  FolderLock(const ExperimentConfig& config, const std::string& out_dir, bool force);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  // The identity the folder held before this run ("" when it held none).
  const std::string& previous() const { return previous_; }
  bool joined() const { return joined_; }  // a run of the same experiment was already in it

 private:
  int fd_ = -1;
  std::string previous_;
  bool joined_ = false;
};

// What an experiment writes into its folder (the files --force removes).
bool IsExperimentOutput(const std::string& name);

// Why episodes will run again: the lines of `now` that `before` lacks, paired with the lines
// they replace ("episode.timeout: 600 -> 100"), at most `max` of them, "; "-separated.
std::string ChangedLines(const std::string& before, const std::string& now, size_t max = 3);

}  // namespace imaginav::experiment
