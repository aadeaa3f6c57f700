#include "experiment/schedule.h"

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "core/io.h"
#include "core/progress.h"
#include "imagination/agent.h"
#include "sim/episode.h"

namespace imaginav::experiment {

namespace fs = std::filesystem;

const char* const kHashColumn = "config_hash";

bool EpisodeDone(const ScheduledEpisode& e) {
  if (!fs::exists(e.row_file) || !fs::exists(e.trajectory_file)) return false;
  try {
    const CsvTable t = ParseCsv(ReadFile(e.row_file), e.row_file);
    const int h = t.Column(kHashColumn);
    return h >= 0 && t.rows.size() == 1 && t.rows[0][static_cast<size_t>(h)] == e.hash &&
           t.header.size() == sim::EpisodeColumns().size() + 1;
  } catch (const InputError&) {
    return false;
  }
}

Schedule MakeSchedule(const ExperimentConfig& config, const std::string& out_dir) {
  Schedule s;
  s.episodes_dir = (fs::path(out_dir) / "episodes").string();
  std::error_code ec;
  fs::create_directories(s.episodes_dir, ec);
  if (ec) throw IoError(s.episodes_dir, "", "", "cannot create folder: " + ec.message());
  RemoveStaleTemporaries(out_dir);
  RemoveStaleTemporaries(s.episodes_dir);
  for (const EpisodeSpec& spec : config.Episodes()) {
    ScheduledEpisode e;
    e.spec = spec;
    e.key = spec.Key(config.maps);
    e.hash = config.EpisodeHash(spec);
    const std::string base = (fs::path(s.episodes_dir) / e.key).string();
    e.row_file = base + ".csv";
    e.trajectory_file = base + ".trajectory.csv";
    if (!EpisodeDone(e)) s.pending.push_back(s.episodes.size());
    s.episodes.push_back(std::move(e));
  }
  return s;
}

namespace {

// Runs one episode with `agent` and writes its two files.
void RunAndWrite(const ExperimentConfig& config, const ScheduledEpisode& e,
                 const imagination::Agent& agent) {
  sim::EpisodeOptions o = config.episode;
  o.seed = e.spec.seed;
  const world::Map& map = config.maps[e.spec.map];
  const sim::EpisodeResult r = sim::RunEpisode(map, *map.FindPath(e.spec.path), agent, o);
  std::vector<std::string> header = sim::EpisodeColumns();
  header.emplace_back(kHashColumn);
  CsvWriter row(header);
  sim::AddEpisodeCells(row, map.name(), e.spec.path, e.spec.agent, e.spec.seed, r);
  row.Col(e.hash).EndRow();
  WriteFileAtomic(e.trajectory_file, sim::TrajectoryCsv(r.trajectory));
  WriteFileAtomic(e.row_file, row.str());
}

}  // namespace

size_t RunPending(const ExperimentConfig& config, const Schedule& schedule,
                  const RunPendingOptions& options) {
  const size_t to_run = std::min(options.count, schedule.pending.size());
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mu;
  Progress progress("imaginav-experiment " + config.name, static_cast<long long>(to_run));
  size_t done = 0;
  auto worker = [&](int id) {
    std::map<std::string, std::unique_ptr<imagination::Agent>> agents;  // this thread's own
    try {
      if (id == 0 && options.beside) options.beside();
      for (;;) {
        const size_t k = next.fetch_add(1);
        if (k >= to_run || failed) return;
        const ScheduledEpisode& e = schedule.episodes[schedule.pending[k]];
        auto& agent = agents[e.spec.agent];
        if (!agent)
          agent = imagination::MakeAgent(e.spec.agent, config.episode.agent, config.models,
                                         config.file, "agents");
        RunAndWrite(config, e, *agent);
        std::lock_guard<std::mutex> lock(mu);
        ++done;
        if (options.progress) progress.Update(static_cast<long long>(done));
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  const int n_threads =
      std::max(1, std::min<int>(options.jobs, static_cast<int>(to_run) + (options.beside ? 1 : 0)));
  std::vector<std::thread> threads;
  threads.reserve(static_cast<size_t>(n_threads));
  for (int t = 0; t < n_threads; ++t) threads.emplace_back(worker, t);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  if (options.progress && to_run > 0) progress.Finish();
  return done;
}

}  // namespace imaginav::experiment
