#include "experiment/runner.h"

#include <sys/utsname.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "core/cli.h"
#include "core/io.h"
#include "sim/figure.h"
#include "world/render.h"

namespace imaginav::experiment {

namespace fs = std::filesystem;

const PaperNavigation* PaperValues(const std::string& agent) {
  static const std::map<std::string, PaperNavigation> kPaper = {
      {"unet60", {36.15, 245.33, 0.15}},
      {"unet60ext", {29.29, 113.76, 0.26}},
      {"unet100", {32.64, 245.4, 0.13}},
      {"unet100ext", {27.97, 181.55, 0.15}},
      {"none", {21.5, 84.38, 0.25}}};
  const auto it = kPaper.find(agent);
  return it == kPaper.end() ? nullptr : &it->second;
}

namespace {

const char* kHashColumn = "config_hash";

double Seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// An episode is done when its row file exists, parses and holds the expected hash, and its
// trajectory file exists (it is written first).
bool EpisodeDone(const std::string& row_file, const std::string& traj_file,
                 const std::string& hash) {
  if (!fs::exists(row_file) || !fs::exists(traj_file)) return false;
  try {
    const CsvTable t = ParseCsv(ReadFile(row_file), row_file);
    const int h = t.Column(kHashColumn);
    return h >= 0 && t.rows.size() == 1 && t.rows[0][static_cast<size_t>(h)] == hash &&
           t.header.size() == sim::EpisodeColumns().size() + 1;
  } catch (const InputError&) {
    return false;
  }
}

double Num(const std::string& s) { return s.empty() ? NAN : std::stod(s); }

struct Row {
  std::vector<std::string> cells;  // the episode.csv columns
  double Get(const std::string& column) const {
    const auto& c = sim::EpisodeColumns();
    const size_t i = static_cast<size_t>(std::find(c.begin(), c.end(), column) - c.begin());
    return Num(cells.at(i));
  }
};

std::string Machine() {
  utsname u{};
  uname(&u);
  return std::string(u.sysname) + " " + u.release + " " + u.machine + ", " +
         std::to_string(std::thread::hardware_concurrency()) + " cores";
}

std::string Fmt(double v, int digits) {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

RunReport RunExperiment(const ExperimentConfig& config, const std::string& out_dir,
                        const RunOptions& options) {
  const double t_start = Seconds();
  RunReport report;
  CheckOutputDir(out_dir);
  const std::string ep_dir = (fs::path(out_dir) / "episodes").string();
  std::error_code ec;
  fs::create_directories(ep_dir, ec);
  if (ec) throw IoError(ep_dir, "", "", "cannot create folder: " + ec.message());

  // Temporaries of a killed run (hidden ".<name>.tmp<pid>.<hex>" files) are garbage now.
  for (const std::string& d : {out_dir, ep_dir})
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const std::string n = e.path().filename().string();
      if (n.size() > 1 && n[0] == '.' && n.find(".tmp") != std::string::npos)
        fs::remove(e.path(), ec);
    }

  const std::vector<EpisodeSpec> specs = config.Episodes();
  report.total = specs.size();
  std::vector<std::string> keys, hashes;
  std::vector<size_t> pending;
  for (size_t i = 0; i < specs.size(); ++i) {
    keys.push_back(specs[i].Key(config.maps));
    hashes.push_back(config.EpisodeHash(specs[i]));
    const std::string base = (fs::path(ep_dir) / keys[i]).string();
    if (EpisodeDone(base + ".csv", base + ".trajectory.csv", hashes[i]))
      ++report.skipped;
    else
      pending.push_back(i);
  }
  size_t to_run = pending.size();
  if (options.max_episodes >= 0)
    to_run = std::min(to_run, static_cast<size_t>(options.max_episodes));

  // The imagination table runs beside the episodes when any agent uses a model.
  std::vector<std::string> model_agents;
  for (const auto& a : config.agents)
    if (sim::IsModelAgent(a)) model_agents.push_back(a);
  const bool all_done_after = to_run == pending.size();
  const bool evaluate = all_done_after && !model_agents.empty();
  imagination::Evaluation evaluation;

  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::max(1, options.jobs > 0 ? options.jobs : cores);
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mu;
  Progress progress("imaginav-experiment " + config.name, static_cast<long long>(to_run));
  size_t done = 0;
  if (options.progress && report.skipped > 0)
    std::fprintf(stderr, "imaginav-experiment: %zu of %zu episodes already done, skipped\n",
                 report.skipped, report.total);

  auto worker = [&](int id) {
    std::map<std::string, sim::LoadedAgent> agents;  // one model instance per thread
    try {
      if (id == 0 && evaluate) {
        std::vector<std::unique_ptr<imagination::Imaginer>> models;
        std::vector<const imagination::Imaginer*> ptrs;
        for (const auto& a : model_agents) {
          models.push_back(std::make_unique<imagination::Imaginer>(
              (fs::path(config.models) / (a + ".pt")).string()));
          ptrs.push_back(models.back().get());
        }
        std::vector<const world::Map*> maps;
        for (const auto& m : config.maps) maps.push_back(&m);
        evaluation = imagination::Evaluate(maps, ptrs, config.evaluation);
      }
      for (;;) {
        const size_t k = next.fetch_add(1);
        if (k >= to_run || failed) return;
        const size_t i = pending[k];
        const EpisodeSpec& e = specs[i];
        auto it = agents.find(e.agent);
        if (it == agents.end())
          it =
              agents.emplace(e.agent, sim::LoadAgent(e.agent, config.models, config.file, "agents"))
                  .first;
        sim::EpisodeOptions o = config.episode;
        o.seed = e.seed;
        const world::Map& map = config.maps[e.map];
        const sim::EpisodeResult r =
            sim::RunEpisode(map, *map.FindPath(e.path), it->second.agent, o);
        // One row: the episode columns, then the hash.
        std::vector<std::string> header = sim::EpisodeColumns();
        header.emplace_back(kHashColumn);
        CsvWriter row(header);
        sim::AddEpisodeCells(row, map.name(), e.path, e.agent, e.seed, r);
        row.Col(hashes[i]).EndRow();
        const std::string base = (fs::path(ep_dir) / keys[i]).string();
        WriteFileAtomic(base + ".trajectory.csv", sim::TrajectoryCsv(r));
        WriteFileAtomic(base + ".csv", row.str());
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
      std::max(1, std::min<int>(jobs, static_cast<int>(to_run) + (evaluate ? 1 : 0)));
  std::vector<std::thread> threads;
  threads.reserve(static_cast<size_t>(n_threads));
  for (int t = 0; t < n_threads; ++t) threads.emplace_back(worker, t);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  if (options.progress && to_run > 0) progress.Finish();
  report.ran = done;
  if (!all_done_after) {
    report.wall_s = Seconds() - t_start;
    return report;
  }

  // Results, from the episode files (the same whether episodes ran now or earlier).
  std::vector<std::pair<std::string, Row>> rows;
  std::map<std::string, std::vector<std::pair<std::string, std::vector<sim::TrajectorySample>>>>
      trajectories;  // map -> (agent, trajectory)
  for (size_t i = 0; i < specs.size(); ++i) {
    const std::string base = (fs::path(ep_dir) / keys[i]).string();
    const CsvTable t = ParseCsv(ReadFile(base + ".csv"), base + ".csv");
    Row r;
    r.cells.assign(t.rows[0].begin(), t.rows[0].end() - 1);
    rows.emplace_back(keys[i], r);
    const CsvTable tr = ParseCsv(ReadFile(base + ".trajectory.csv"), base + ".trajectory.csv");
    std::vector<sim::TrajectorySample> traj;
    for (const auto& c : tr.rows) {
      sim::TrajectorySample s;
      s.t = Num(c[0]);
      s.pose = {Num(c[1]), Num(c[2]), Num(c[3])};
      s.under_object = c[6] == "1";
      traj.push_back(s);
    }
    trajectories[config.maps[specs[i].map].name()].emplace_back(specs[i].agent, std::move(traj));
  }
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return a.second.cells < b.second.cells;  // map, path, agent, seed come first
  });
  CsvWriter episodes(sim::EpisodeColumns());
  for (const auto& [key, r] : rows) {
    for (const auto& c : r.cells) episodes.Col(c);
    episodes.EndRow();
  }

  // Table III and more: means over the episodes of each agent.
  struct Agg {
    double length = 0, duration = 0, velocity = 0, success = 0, collisions = 0, under = 0;
    double clearance = HUGE_VAL, p95 = 0;
    double ratio_len = 0, ratio_vel = 0, max_len = 0, min_vel = HUGE_VAL;
    int n = 0, n_ratio = 0;
  };
  std::map<std::string, Agg> agg;
  std::map<std::string, const Row*> none_of;  // map/path/seed -> the none row
  for (const auto& [key, r] : rows)
    if (r.cells[2] == "none") none_of[r.cells[0] + "/" + r.cells[1] + "/" + r.cells[3]] = &r;
  for (const auto& [key, r] : rows) {
    Agg& a = agg[r.cells[2]];
    ++a.n;
    a.length += r.Get("path_length_m");
    a.duration += r.Get("duration_s");
    a.velocity += r.Get("avg_velocity_mps");
    a.success += r.Get("success");
    a.collisions += r.Get("collisions");
    a.under += r.Get("under_object_share");
    a.clearance = std::min(a.clearance, r.Get("min_clearance_m"));
    a.p95 += r.Get("cycle_ms_p95");
    const auto it = none_of.find(r.cells[0] + "/" + r.cells[1] + "/" + r.cells[3]);
    if (it != none_of.end() && it->second->Get("path_length_m") > 0 &&
        it->second->Get("avg_velocity_mps") > 0) {
      const double rl = r.Get("path_length_m") / it->second->Get("path_length_m");
      const double rv = r.Get("avg_velocity_mps") / it->second->Get("avg_velocity_mps");
      a.ratio_len += rl;
      a.ratio_vel += rv;
      a.max_len = std::max(a.max_len, rl);
      a.min_vel = std::min(a.min_vel, rv);
      ++a.n_ratio;
    }
  }
  std::vector<std::string> header = {"metric"};
  for (const auto& a : config.agents) header.push_back(a);
  std::vector<std::string> paper_agents;
  for (const auto& a : config.agents)
    if (PaperValues(a)) {
      header.push_back("paper:" + a);
      paper_agents.push_back(a);
    }
  CsvWriter table(header);
  struct Metric {
    std::string name;
    std::function<double(const Agg&)> ours;
    std::function<double(const PaperNavigation&)> paper;
  };
  const std::vector<Metric> metrics = {
      {"trajectory_length_m", [](const Agg& a) { return a.length / a.n; },
       [](const PaperNavigation& p) { return p.length; }},
      {"duration_s", [](const Agg& a) { return a.duration / a.n; },
       [](const PaperNavigation& p) { return p.duration; }},
      {"avg_velocity_mps", [](const Agg& a) { return a.velocity / a.n; },
       [](const PaperNavigation& p) { return p.velocity; }},
      {"success_rate", [](const Agg& a) { return a.success / a.n; }, nullptr},
      {"collisions", [](const Agg& a) { return a.collisions; }, nullptr},
      {"under_object_share", [](const Agg& a) { return a.under / a.n; }, nullptr},
      {"min_clearance_m", [](const Agg& a) { return a.clearance; }, nullptr},
      {"length_vs_none_mean",
       [](const Agg& a) { return a.n_ratio ? a.ratio_len / a.n_ratio : NAN; }, nullptr},
      {"length_vs_none_max", [](const Agg& a) { return a.n_ratio ? a.max_len : NAN; }, nullptr},
      {"velocity_vs_none_mean",
       [](const Agg& a) { return a.n_ratio ? a.ratio_vel / a.n_ratio : NAN; }, nullptr},
      {"velocity_vs_none_min", [](const Agg& a) { return a.n_ratio ? a.min_vel : NAN; }, nullptr},
      {"episodes", [](const Agg& a) { return static_cast<double>(a.n); }, nullptr},
      {"cycle_ms_p95", [](const Agg& a) { return a.p95 / a.n; }, nullptr},
  };
  for (const auto& m : metrics) {
    table.Col(m.name);
    for (const auto& a : config.agents) {
      const double v = m.ours(agg[a]);
      if (std::isnan(v))
        table.Col("");
      else
        table.Col(v);
    }
    for (const auto& a : paper_agents) {
      if (m.paper)
        table.Col(m.paper(*PaperValues(a)));
      else
        table.Col("");
    }
    table.EndRow();
  }

  OutputSet out(out_dir);
  out.Add("episodes.csv", episodes.str());
  out.Add("table_navigation.csv", table.str());
  if (evaluate) out.Add("table_imagination.csv", evaluation.table_csv);

  // Figures.
  for (const auto& m : config.maps) {
    const world::View view{m.extent(), 40.0};
    cv::Mat img = world::RenderMap(m, view, false);
    std::vector<std::pair<std::string, cv::Scalar>> legend;
    for (const auto& a : config.agents) legend.emplace_back(a, sim::AgentColor(a));
    legend.emplace_back("under an object", cv::Scalar(0, 0, 230));
    for (const auto& [agent, traj] : trajectories[m.name()])
      sim::DrawTrajectory(img, view, traj, sim::AgentColor(agent));
    for (const auto& p : m.paths())
      for (const auto& g : p.goals) cv::circle(img, view.ToPixel(g), 5, world::kPathColor, -1);
    sim::DrawLegend(img, legend);
    out.Add("trajectories_" + m.name() + ".png", EncodePng(img));
  }
  if (evaluate)
    for (size_t i = 0; i < config.maps.size() && i < evaluation.per_map.size(); ++i)
      if (!evaluation.per_map[i].empty())
        out.Add("imagination_" + config.maps[i].name() + ".png", EncodePng(evaluation.per_map[i]));

  // summary.md
  report.wall_s = Seconds() - t_start;
  std::string md = "# Experiment " + config.name + "\n\n";
  md += "Navigation (the paper's Table III and more; means over " +
        std::to_string(rows.size() / std::max<size_t>(1, config.agents.size())) +
        " episodes per agent; `paper:` columns are the paper's values):\n\n|metric|";
  for (size_t i = 1; i < header.size(); ++i) md += header[i] + "|";
  md += "\n|---|";
  for (size_t i = 1; i < header.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& m : metrics) {
    md += "|" + m.name + "|";
    for (const auto& a : config.agents) md += Fmt(m.ours(agg[a]), 3) + "|";
    for (const auto& a : paper_agents)
      md += (m.paper ? Fmt(m.paper(*PaperValues(a)), 2) : "") + "|";
    md += "\n";
  }
  md += "\n";
  {
    const Agg* none = agg.count("none") ? &agg.at("none") : nullptr;
    std::string p;
    for (const auto& a : config.agents) {
      const Agg& g = agg[a];
      p += "`" + a + "` completed " + Fmt(100.0 * g.success / g.n, 0) + " % of its paths, " +
           "spent " + Fmt(100.0 * g.under / g.n, 1) + " % of its time under objects";
      if (none && a != "none" && g.n_ratio)
        p += ", drove " + Fmt(g.ratio_len / g.n_ratio, 2) + "x the distance of `none` (at most " +
             Fmt(g.max_len, 2) + "x) at " + Fmt(g.ratio_vel / g.n_ratio, 2) +
             "x its average velocity (at least " + Fmt(g.min_vel, 2) + "x)";
      p += ". ";
    }
    md += "What the numbers show: " + p +
          "The paper's robot stopped while its network ran, so its durations and velocities are "
          "not comparable with these, which use simulated time only.\n\n";
  }
  if (evaluate) {
    const CsvTable t = ParseCsv(evaluation.table_csv, "table_imagination.csv");
    md +=
        "Imagination (the paper's Table II and more; `_paper` columns are the paper's pixel "
        "counts over its three scenarios, ours are over " +
        std::to_string(config.evaluation.samples) + " seeded poses per map):\n\n|";
    for (const auto& h : t.header) md += h + "|";
    md += "\n|";
    for (size_t i = 0; i < t.header.size(); ++i) md += "---|";
    md += "\n";
    for (const auto& r : t.rows) {
      md += "|" + r[0] + "|";
      for (size_t i = 1; i < r.size(); ++i) md += (r[i].empty() ? "" : Fmt(Num(r[i]), 3)) + "|";
      md += "\n";
    }
    md +=
        "\nWhat the numbers show: `in_object_share` is the share of imagined pixels that lie "
        "inside an object (the paper's in-object / imagination pixels); `iou_own` compares "
        "each model with the truth it was trained on; the `dilate` columns are the baseline "
        "at its best radius and `none` is the laser's hits alone.\n\n";
  }
  md += "Configuration (resolved):\n\n```yaml\n" + config.ResolvedText() + "```\n\n";
  md += "Git revision: " + std::string(GitRevision()) + "  \nMachine: " + Machine() +
        "  \nEpisodes: " + std::to_string(report.total) + " (" + std::to_string(report.ran) +
        " run now, " + std::to_string(report.skipped) + " from an earlier run), " +
        std::to_string(jobs) + " at a time  \nWall time of this run: " + Fmt(report.wall_s, 1) +
        " s\n";
  out.Add("summary.md", md);
  out.Commit();
  report.complete = true;
  return report;
}

}  // namespace imaginav::experiment
