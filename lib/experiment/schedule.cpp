#include "experiment/schedule.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <thread>

#include "core/io.h"
#include "core/progress.h"
#include "imagination/agent.h"
#include "sim/bag_recorder.h"
#include "sim/episode.h"
#include "sim/record.h"

namespace imaginav::experiment {

namespace fs = std::filesystem;

const char* const kHashColumn = "config_hash";

bool EpisodeDone(const ScheduledEpisode& e, std::vector<std::string>* row) {
  if (!fs::exists(e.row_file) || !fs::exists(e.trajectory_file)) return false;
  if (!e.bag_file.empty() && !fs::exists(e.bag_file)) return false;
  if (!e.record_dir.empty() && !fs::exists(fs::path(e.record_dir) / "record.yaml")) return false;
  try {
    const CsvTable t = ParseCsv(ReadFile(e.row_file), e.row_file);
    const int h = t.Column(kHashColumn);
    const bool done = h >= 0 && t.rows.size() == 1 && t.rows[0][static_cast<size_t>(h)] == e.hash &&
                      t.header.size() == sim::EpisodeColumns().size() + 1;
    if (done && row) row->assign(t.rows[0].begin(), t.rows[0].end() - 1);
    return done;
  } catch (const InputError&) {
    return false;
  }
}

void RequireNotForeign(const ScheduledEpisode& e) {
  if (fs::exists(e.row_file) && !EpisodeDone(e))
    throw ValidationError(e.row_file, kHashColumn, "",
                          "not written by this experiment's configuration (expected hash " +
                              e.hash +
                              "); run the experiment without --report-only to run it "
                              "again");
}

Shard ParseShard(const std::string& text, const std::string& field) {
  const size_t slash = text.find('/');
  auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 5 ||
        !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
      throw ValidationError("command line", field, text, "expected K/N, shard K of N, 0 <= K < N");
    return std::stoi(s);
  };
  if (slash == std::string::npos)
    throw ValidationError("command line", field, text, "expected K/N, shard K of N, 0 <= K < N");
  const Shard s{number(text.substr(0, slash)), number(text.substr(slash + 1))};
  if (s.count < 1 || s.count > 10000)
    throw ValidationError("command line", field, text, "the shard count N must be in [1, 10000]");
  if (s.index >= s.count)
    throw ValidationError("command line", field, text,
                          "the shard index K must be in [0, N) (0-based, like Slurm array ids)");
  return s;
}

double EpisodeCost(const ExperimentConfig& config, const EpisodeSpec& e) {
  const world::MapPath& p = *config.maps[e.map].FindPath(e.path);
  double length = 0.0;
  Point2 at = p.start.position();
  for (const Point2& g : p.goals) {
    length += (g - at).norm();
    at = g;
  }
  const auto it = config.agent_costs.find(e.agent);
  return std::max(length, 0.1) * (it == config.agent_costs.end() ? 1.0 : it->second);
}

std::vector<int> AssignShards(const std::vector<double>& costs, int count) {
  std::vector<size_t> order(costs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return costs[a] > costs[b]; });
  std::vector<double> load(static_cast<size_t>(std::max(1, count)), 0.0);
  std::vector<int> shard(costs.size(), 0);
  for (size_t i : order) {
    const size_t k = static_cast<size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    shard[i] = static_cast<int>(k);
    load[k] += costs[i];
  }
  return shard;
}

Schedule MakeSchedule(const ExperimentConfig& config, const std::string& out_dir,
                      const Shard& shard) {
  Schedule s;
  s.episodes_dir = (fs::path(out_dir) / "episodes").string();
  std::error_code ec;
  fs::create_directories(s.episodes_dir, ec);
  if (ec) throw IoError(s.episodes_dir, "", "", "cannot create folder: " + ec.message());
  RemoveStaleTemporaries(out_dir);
  RemoveStaleTemporaries(s.episodes_dir);
  RemoveStaleTemporaries((std::filesystem::path(out_dir) / "figures").string());
  std::vector<double> costs;
  for (const EpisodeSpec& spec : config.Episodes()) {
    ScheduledEpisode e;
    e.spec = spec;
    e.key = spec.Key(config.maps);
    e.hash = config.EpisodeHash(spec);
    e.cost = EpisodeCost(config, spec);
    const std::string base = (fs::path(s.episodes_dir) / e.key).string();
    e.row_file = base + ".csv";
    e.trajectory_file = base + ".trajectory.csv";
    if (config.bag) e.bag_file = base + ".bag";
    if (config.record) e.record_dir = base + ".record";
    costs.push_back(e.cost);
    s.episodes.push_back(std::move(e));
  }
  const std::vector<int> shards = AssignShards(costs, shard.count);
  for (size_t i = 0; i < s.episodes.size(); ++i) {
    s.episodes[i].shard = shards[i];
    if (shards[i] != shard.index) continue;
    ++s.share;
    if (!EpisodeDone(s.episodes[i])) s.pending.push_back(i);
  }
  return s;
}

namespace {

// The signal that interrupted the run (SIGINT or SIGTERM), 0 while none has.
std::atomic<int> g_signal{0};

extern "C" void OnSignal(int sig) {
  if (g_signal.exchange(sig) != 0) _exit(128 + sig);  // a second one: stop at once
}

// Installs OnSignal for SIGINT and SIGTERM while it lives; restores what was there.
class SignalGuard {
 public:
  SignalGuard() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = OnSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// Runs one episode with `agent` and writes its two files; false (nothing written) when a signal
// stopped it.
bool RunAndWrite(const ExperimentConfig& config, const ScheduledEpisode& e,
                 const imagination::Agent& agent) {
  sim::EpisodeOptions o = config.EpisodeFor(e.spec.agent);
  o.seed = e.spec.seed;
  const world::Map& map = config.maps[e.spec.map];
  sim::Episode episode(map, *map.FindPath(e.spec.path), agent, o);
  std::unique_ptr<sim::BagRecorder> bag;
  if (config.bag) {
    bag = std::make_unique<sim::BagRecorder>(e.bag_file);
    episode.AddObserver(bag.get());
  }
  std::unique_ptr<sim::EpisodeRecorder> record;
  if (config.record) {
    record = std::make_unique<sim::EpisodeRecorder>(
        sim::RecordHeader::Of(episode, map.file(), e.spec.path, e.spec.agent));
    episode.AddObserver(record.get());
  }
  while (episode.Step())
    if (g_signal != 0) return false;  // the recorder removes its partial bag
  const sim::EpisodeResult r = episode.Finish();
  if (bag) bag->Finish();
  if (record) record->WriteFolder(e.record_dir);
  std::vector<std::string> header = sim::EpisodeColumns();
  header.emplace_back(kHashColumn);
  CsvWriter row(header);
  sim::AddEpisodeCells(row, map.name(), e.spec.path, e.spec.agent, e.spec.seed, r);
  row.Col(e.hash).EndRow();
  WriteFileAtomic(e.trajectory_file, sim::TrajectoryCsv(r.trajectory));
  WriteFileAtomic(e.row_file, row.str());
  return true;
}

}  // namespace

size_t RunPending(const ExperimentConfig& config, const Schedule& schedule,
                  const RunPendingOptions& options) {
  const size_t to_run = std::min(options.count, schedule.pending.size());
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mu;
  // Counts on from the episodes finished before (a resumed run says k of the shard's N).
  const auto before = static_cast<long long>(schedule.done());
  Progress progress("imaginav-experiment " + config.name, before + static_cast<long long>(to_run),
                    before);
  const SignalGuard signals;
  size_t done = 0;
  auto worker = [&](int id) {
    std::map<std::string, std::unique_ptr<imagination::Agent>> agents;  // this thread's own
    try {
      if (id == 0 && options.beside) options.beside();
      for (;;) {
        const size_t k = next.fetch_add(1);
        if (k >= to_run || failed || g_signal != 0) return;
        const ScheduledEpisode& e = schedule.episodes[schedule.pending[k]];
        auto& agent = agents[e.spec.agent];
        if (!agent) agent = config.MakeAgent(e.spec.agent);
        if (!RunAndWrite(config, e, *agent)) return;
        std::lock_guard<std::mutex> lock(mu);
        ++done;
        if (options.progress) progress.Update(before + static_cast<long long>(done));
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
  if (g_signal != 0) {
    Progress::ClearLine();
    throw Interrupted(g_signal, schedule.done() + done, schedule.share);
  }
  if (options.progress && to_run > 0) progress.Finish();
  return done;
}

}  // namespace imaginav::experiment
