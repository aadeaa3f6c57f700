// One experiment per output folder (experiment/folder.h): a second, different experiment is
// refused while one runs and afterwards (unless --force), shards of the same one share the
// folder, a changed configuration says what will run again, and a file another configuration
// wrote is an error when the results are gathered.
#include "experiment/folder.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "cli_util.h"
#include "core/io.h"
#include "episodes_util.h"
#include "experiment/compare.h"
#include "experiment/config.h"
#include "experiment/runner.h"
#include "test_util.h"

namespace imaginav::experiment {
namespace {

namespace fs = std::filesystem;
using testing::RunTool;
using testing::SourcePath;
using testing::TempDir;

// A small experiment of its own: `none` on scenario8 p2.
std::string Other(const TempDir& tmp, const std::string& episode = "{}") {
  return tmp.Write("other.yaml",
                   "name: other\nmaps: [" + SourcePath("maps/test/scenario8.yaml") +
                       "]\npaths: {scenario8: [p2]}\nagents: [none]\nepisode: " + episode + "\n");
}

TEST(FolderLock, ASecondExperimentIsRefusedWhileOneRunsAndShardsOfTheSameJoin) {
  TempDir tmp;
  const std::string out = tmp.File("out");
  const pid_t quick = testing::StartQuick(out, "1");
  ASSERT_GT(quick, 0);
  // Wait until the first run holds the folder (its lock file names it).
  for (int i = 0; i < 400; ++i) {
    if (fs::exists(out + "/experiment.lock") && fs::file_size(out + "/experiment.lock") > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  const testing::ToolRun other = RunTool("experiment", "-e " + Other(tmp) + " --out " + out, tmp);
  EXPECT_EQ(other.status, 2) << other.err;
  EXPECT_EQ(testing::Lines(other.err), 1) << other.err;
  EXPECT_NE(other.err.find("in use by a running experiment 'quick'"), std::string::npos)
      << other.err;
  // A shard of the same experiment joins it and runs its share beside it.
  const testing::ToolRun shard = RunTool(
      "experiment", "-e experiments/quick.yaml --out " + out + " --shard 1/2 --jobs 1", tmp);
  EXPECT_EQ(shard.status, 0) << shard.err;
  int status = 0;
  waitpid(quick, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  // Nothing of the other experiment got in: the results are the committed quick reference.
  EXPECT_EQ(
      testing::WithoutWallClock(ReadFile(out + "/episodes.csv")),
      testing::WithoutWallClock(ReadFile(SourcePath("results/reference/quick/episodes.csv"))));
  EXPECT_FALSE(fs::exists(out + "/episodes/scenario8__p2__none__1.csv.other"));

  // Afterwards the folder still holds quick's results: refused without --force.
  const testing::ToolRun later = RunTool("experiment", "-e " + Other(tmp) + " --out " + out, tmp);
  EXPECT_EQ(later.status, 2) << later.err;
  EXPECT_EQ(testing::Lines(later.err), 1) << later.err;
  EXPECT_NE(later.err.find("holds the results of another experiment, 'quick'"), std::string::npos)
      << later.err;
  EXPECT_NE(later.err.find("--force"), std::string::npos) << later.err;
  // --force removes quick's outputs, and only those.
  tmp.Write("out/notes.txt", "mine\n");
  const testing::ToolRun forced =
      RunTool("experiment", "-e " + Other(tmp) + " --out " + out + " --force", tmp);
  EXPECT_EQ(forced.status, 0) << forced.err;
  EXPECT_TRUE(fs::exists(out + "/notes.txt"));
  EXPECT_FALSE(fs::exists(out + "/table_imagination.csv"));
  EXPECT_FALSE(fs::exists(out + "/imagination_scenario8.png"));
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(out + "/episodes")) {
    EXPECT_NE(e.path().filename().string().find("__none__"), std::string::npos) << e.path();
    ++files;
  }
  EXPECT_EQ(files, 2u);  // the one episode's row and trajectory
  EXPECT_EQ(ParseCsv(ReadFile(out + "/episodes.csv"), "").rows.size(), 1u);
}

TEST(FolderLock, AChangedConfigurationSaysWhatRunsAgainAndWhy) {
  TempDir tmp;
  const std::string out = tmp.File("out");
  RunOptions ro;
  ro.progress = false;
  RunReport r = RunExperiment(ExperimentConfig::Load(Other(tmp)), out, ro);
  EXPECT_EQ(r.ran, 1u);
  EXPECT_EQ(r.rerun, 0u);
  r = RunExperiment(ExperimentConfig::Load(Other(tmp, "{timeout: 300}")), out, ro);
  EXPECT_EQ(r.ran, 1u);
  EXPECT_EQ(r.rerun, 1u);
  EXPECT_NE(r.rerun_why.find("timeout: 600 -> 300"), std::string::npos) << r.rerun_why;
  r = RunExperiment(ExperimentConfig::Load(Other(tmp, "{timeout: 300}")), out, ro);
  EXPECT_EQ(r.ran, 0u);
  EXPECT_EQ(r.rerun, 0u);
}

// A run killed after it created experiment.lock and before it wrote its identity leaves the
// lock empty beside its episodes: the next run takes the folder over and keeps those episodes.
TEST(FolderLock, AnEmptyLockOfAKilledRunIsResumed) {
  TempDir tmp;
  const std::string out = tmp.File("out");
  RunOptions ro;
  ro.progress = false;
  const ExperimentConfig c = ExperimentConfig::Load(Other(tmp));
  EXPECT_EQ(RunExperiment(c, out, ro).ran, 1u);
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename() != "episodes" && e.path().filename() != "experiment.lock")
      fs::remove_all(e.path());
  WriteFileAtomic(out + "/experiment.lock", "");
  RunReport r;
  ASSERT_NO_THROW(r = RunExperiment(c, out, ro));
  EXPECT_EQ(r.ran, 0u);
  EXPECT_EQ(r.skipped, 1u);
  EXPECT_EQ(ReadFile(out + "/experiment.lock"), c.IdentityText());
  EXPECT_TRUE(fs::exists(out + "/summary.md"));
}

TEST(FolderLock, AFileOfAnotherConfigurationIsAnErrorNamingIt) {
  TempDir tmp;
  const std::string out = tmp.File("out");
  RunOptions ro;
  ro.progress = false;
  const ExperimentConfig c = ExperimentConfig::Load(Other(tmp));
  RunExperiment(c, out, ro);
  // Another writer's row in this experiment's place (what a second, unlocked run did).
  const std::string row = out + "/episodes/scenario8__p2__none__1.csv";
  std::string text = ReadFile(row);
  const std::string hash = c.EpisodeHash(c.Episodes()[0]);
  text.replace(text.rfind(hash), hash.size(), "0123456789abcdef");
  WriteFileAtomic(row, text);
  ro.report_only = true;
  try {
    RunExperiment(c, out, ro);
    ADD_FAILURE() << "a foreign episode file was reported";
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find(row), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not written by this experiment"), std::string::npos)
        << e.what();
  }
}

// A folder no experiment wrote: its figures/ and summary.md are the user's, kept (before, the
// report deleted the figures and replaced the summary) unless --force; an experiment file inside
// its own output folder under an output's name is refused (it was overwritten by run.yaml).
TEST(FolderLock, WhatNoExperimentWroteIsNotReplacedWithoutForce) {
  TempDir tmp;
  const std::string out = tmp.File("mine");
  tmp.Write("mine/figures/my_plot.png", "mine");
  tmp.Write("mine/summary.md", "my notes\n");
  testing::ExpectBadInput("experiment", "-e " + Other(tmp, "{timeout: 3}") + " --out " + out, tmp,
                          tmp.File("nothing"), {"holds", "no experiment wrote", "--force"});
  EXPECT_EQ(ReadFile(out + "/figures/my_plot.png"), "mine");
  EXPECT_EQ(ReadFile(out + "/summary.md"), "my notes\n");
  EXPECT_FALSE(fs::exists(out + "/experiment.lock"));
  const testing::ToolRun forced =
      RunTool("experiment", "-e " + Other(tmp, "{timeout: 3}") + " --out " + out + " --force", tmp);
  EXPECT_EQ(forced.status, 0) << forced.err;
  EXPECT_FALSE(fs::exists(out + "/figures/my_plot.png"));
  // The experiment file as the run.yaml of its own output folder.
  const std::string inside = tmp.File("inside");
  fs::create_directories(inside);
  fs::copy_file(Other(tmp, "{timeout: 3}"), inside + "/run.yaml");
  const std::string before = ReadFile(inside + "/run.yaml");
  const testing::ToolRun own =
      RunTool("experiment", "-e " + inside + "/run.yaml --out " + inside, tmp);
  EXPECT_EQ(own.status, 2) << own.err;
  EXPECT_NE(own.err.find("the experiment file is one of the files the run writes"),
            std::string::npos)
      << own.err;
  EXPECT_EQ(ReadFile(inside + "/run.yaml"), before);
}

TEST(FolderLock, ChangedLinesPairsKeysAndCountsTheRest) {
  EXPECT_EQ(ChangedLines("a: 1\nb: 2\n", "a: 1\nb: 3\n"), "b: 2 -> 3");
  EXPECT_EQ(ChangedLines("a: 1\n", "a: 1\nc: 4\n"), "c: 4 (new)");
  EXPECT_EQ(ChangedLines("a: 1\nb: 1\nc: 1\n", "a: 2\nb: 2\nc: 2\n", 2),
            "a: 1 -> 2; b: 1 -> 2; and 1 more");
  EXPECT_TRUE(IsExperimentOutput("trajectories_scenario8.png"));
  // Everything a report writes is the experiment's: --force clears it, and another run's
  // statistics and figures cannot stay beside new episodes.
  for (const char* name : {"stats.csv", "figures", "report.html", "summary.md"})
    EXPECT_TRUE(IsExperimentOutput(name)) << name;
  EXPECT_FALSE(IsExperimentOutput("notes.txt"));
}

}  // namespace
}  // namespace imaginav::experiment
