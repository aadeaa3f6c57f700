#include "experiment/runner.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "core/error.h"
#include "core/io.h"
#include "core/options.h"
#include "core/paper.h"
#include "experiment/folder.h"
#include "experiment/report.h"
#include "experiment/schedule.h"
#include "imagination/agent.h"

namespace imaginav::experiment {

namespace {

// The imagination table of the experiment's maps, for every model agent: with the episodes'
// post-processing (column NAME, or NAME+postprocess_paper / NAME+postprocess_none), and beside it
// the other of calibrated and paper, so that Table II always shows both.
imagination::Evaluation EvaluateModels(const ExperimentConfig& config) {
  using imagination::PostProcessing;
  std::vector<std::unique_ptr<imagination::Agent>> agents;
  std::vector<std::unique_ptr<imagination::Imaginer>> others;
  std::vector<const imagination::Imaginer*> models;
  std::vector<std::string> names;  // per model, its columns' name ("": the model's)
  std::vector<std::string> seen;   // model hash and options of each column evaluated
  // What decides a model's imagination: the post-processing, the precision and every declared
  // field of the imaginer.
  auto imagination_key = [](imagination::ImaginerOptions io) {
    std::string key = std::string(imagination::PostProcessingName(io.postprocess)) + " " +
                      imagination::PrecisionName(io.precision);
    OptionTable declared;
    io.Declare(declared);
    for (const OptionField& f : declared.fields()) key += " " + f.name + "=" + f.Value();
    return key;
  };
  const std::string plain = imagination_key(config.episode.Resolve().agent.imaginer);
  for (const auto& a : config.agents) {
    const auto files = config.model_files.find(a);
    if (files == config.model_files.end()) continue;
    const imagination::ImaginerOptions io = config.EpisodeFor(a).Resolve().agent.imaginer;
    const std::string options = imagination_key(io);
    // Two columns of one model with the same imagination options are one column here.
    const std::string key = config.model_hashes.at(a) + " " + options;
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
    seen.push_back(key);
    // A column imagining with options of its own is named by the column, not by its model.
    const std::string name = options != plain ? a : "";
    agents.push_back(config.MakeAgent(a));
    const imagination::Imaginer* used = agents.back()->model();
    models.push_back(used);
    names.push_back(name);
    for (const PostProcessing pp : {PostProcessing::kCalibrated, PostProcessing::kPaper}) {
      if (pp == io.postprocess) continue;
      imagination::ImaginerOptions other = io;
      other.postprocess = pp;
      others.push_back(std::make_unique<imagination::Imaginer>(*files->second, other));
      models.push_back(others.back().get());
      names.push_back(name);
    }
  }
  std::vector<const world::Map*> maps;
  for (const auto& m : config.maps) maps.push_back(&m);
  imagination::EvaluationOptions eo = config.evaluation;
  std::vector<std::pair<std::string, std::string>> set;  // Table II sums the three test maps
  set.reserve(config.maps.size());
  for (const auto& m : config.maps) set.emplace_back(m.name(), m.role());
  eo.paper_columns = config.OnPaperMaps() && paper::IsPaperTestSet(set);
  eo.names = names;
  return imagination::Evaluate(maps, models, eo);
}

bool UsesModels(const ExperimentConfig& config) { return !config.model_files.empty(); }

// Writes the results from whatever episodes are finished; lists the missing ones.
RunReport ReportOnly(const ExperimentConfig& config, const std::string& out_dir, double start,
                     const RunOptions& options) {
  RunReport report;
  const Schedule schedule = MakeSchedule(config, out_dir);
  report.total = schedule.episodes.size();
  report.skipped = schedule.done();
  for (size_t i : schedule.pending) RequireNotForeign(schedule.episodes[i]);
  if (report.skipped == 0)
    throw ValidationError(out_dir, "--report-only", "",
                          "no finished episode of this experiment in the folder");
  for (size_t i : schedule.pending) report.missing.push_back(schedule.episodes[i].key);
  imagination::Evaluation evaluation;
  if (UsesModels(config)) evaluation = EvaluateModels(config);
  WriteReport(
      config, schedule, out_dir, UsesModels(config) ? &evaluation : nullptr,
      {report.total, 0, report.skipped, 1, start, options.run_yaml, options.self_contained});
  report.reported = true;
  report.complete = report.missing.empty();
  report.wall_s = SteadySeconds() - start;
  return report;
}

}  // namespace

RunReport RunExperiment(const ExperimentConfig& config, const std::string& out_dir,
                        const RunOptions& options) {
  const double start = SteadySeconds();
  CheckOutputDir(out_dir);
  if (options.report_only && options.force)
    throw ValidationError("command line", "--force", "", "--report-only never clears a folder");
  if (options.report_only &&
      !std::filesystem::is_directory(std::filesystem::path(out_dir) / "episodes"))
    throw ValidationError(out_dir, "--report-only", "",
                          "no episodes/ folder here: nothing to report");
  const FolderLock lock(config, out_dir, options.force);  // one experiment per folder
  if (options.report_only) return ReportOnly(config, out_dir, start, options);
  RunReport report;
  const Schedule schedule = MakeSchedule(config, out_dir, options.shard);
  report.total = schedule.share;
  report.skipped = schedule.done();
  for (size_t i : schedule.pending)
    report.rerun += std::filesystem::exists(schedule.episodes[i].row_file) ? 1 : 0;
  if (report.rerun > 0 && !lock.joined())
    report.rerun_why = lock.previous().empty()
                           ? "their files hold another configuration's hash"
                           : "the configuration changed since the last run here: " +
                                 ChangedLines(lock.previous(), config.IdentityText());
  if (options.progress && report.rerun > 0 && !lock.joined())
    std::fprintf(stderr, "imaginav-experiment: %zu of %zu episodes will run again: %s\n",
                 report.rerun, report.total, report.rerun_why.c_str());
  RunPendingOptions run;
  run.count = schedule.pending.size();
  if (options.max_episodes >= 0)
    run.count = std::min(run.count, static_cast<size_t>(options.max_episodes));
  // A shard never reports: the report-only run does, once every shard has finished.
  const bool finishes = run.count == schedule.pending.size() && options.shard.count == 1;
  const bool evaluate = finishes && UsesModels(config);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run.jobs = std::max(1, options.jobs > 0 ? options.jobs : cores);
  run.progress = options.progress;
  imagination::Evaluation evaluation;
  if (evaluate) run.beside = [&] { evaluation = EvaluateModels(config); };
  if (options.progress && report.skipped > 0)
    std::fprintf(stderr, "imaginav-experiment: %zu of %zu episodes already done, skipped\n",
                 report.skipped, report.total);
  if (options.progress && options.shard.count > 1)
    std::fprintf(stderr, "imaginav-experiment: shard %d/%d: %zu episodes to run\n",
                 options.shard.index, options.shard.count, schedule.pending.size());
  report.ran = RunPending(config, schedule, run);
  if (finishes) {
    WriteReport(config, schedule, out_dir, evaluate ? &evaluation : nullptr,
                {report.total, report.ran, report.skipped, run.jobs, start, options.run_yaml,
                 options.self_contained});
    report.complete = report.reported = true;
  }
  report.wall_s = SteadySeconds() - start;
  return report;
}

}  // namespace imaginav::experiment
