#include "experiment/runner.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <thread>

#include "core/io.h"
#include "experiment/report.h"
#include "experiment/schedule.h"
#include "imagination/agent.h"

namespace imaginav::experiment {

namespace {

// The imagination table of the experiment's maps, for every model agent.
imagination::Evaluation EvaluateModels(const ExperimentConfig& config) {
  std::vector<std::unique_ptr<imagination::Agent>> agents;
  std::vector<const imagination::Imaginer*> models;
  for (const auto& a : config.agents) {
    if (imagination::IsBuiltinAgent(a)) continue;
    agents.push_back(
        imagination::MakeAgent(a, config.episode.agent, config.models, config.file, "agents"));
    models.push_back(agents.back()->model());
  }
  std::vector<const world::Map*> maps;
  for (const auto& m : config.maps) maps.push_back(&m);
  return imagination::Evaluate(maps, models, config.evaluation);
}

}  // namespace

RunReport RunExperiment(const ExperimentConfig& config, const std::string& out_dir,
                        const RunOptions& options) {
  const double start = SteadySeconds();
  RunReport report;
  CheckOutputDir(out_dir);
  const Schedule schedule = MakeSchedule(config, out_dir);
  report.total = schedule.episodes.size();
  report.skipped = schedule.done();
  RunPendingOptions run;
  run.count = schedule.pending.size();
  if (options.max_episodes >= 0)
    run.count = std::min(run.count, static_cast<size_t>(options.max_episodes));
  const bool finishes = run.count == schedule.pending.size();
  const bool evaluate =
      finishes && std::any_of(config.agents.begin(), config.agents.end(),
                              [](const std::string& a) { return !imagination::IsBuiltinAgent(a); });
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run.jobs = std::max(1, options.jobs > 0 ? options.jobs : cores);
  run.progress = options.progress;
  imagination::Evaluation evaluation;
  if (evaluate) run.beside = [&] { evaluation = EvaluateModels(config); };
  if (options.progress && report.skipped > 0)
    std::fprintf(stderr, "imaginav-experiment: %zu of %zu episodes already done, skipped\n",
                 report.skipped, report.total);
  report.ran = RunPending(config, schedule, run);
  if (finishes) {
    WriteReport(config, schedule, out_dir, evaluate ? &evaluation : nullptr,
                {report.total, report.ran, report.skipped, run.jobs, start});
    report.complete = true;
  }
  report.wall_s = SteadySeconds() - start;
  return report;
}

}  // namespace imaginav::experiment
