// Atomicity under SIGKILL: imaginav-experiment is killed five times at seeded random moments;
// every result file present must be complete each time, and the resumed run must end with the
// same episodes as an uninterrupted one (the committed quick reference).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include "core/io.h"
#include "episodes_util.h"
#include "test_util.h"

namespace imaginav {
namespace {

namespace fs = std::filesystem;
using testing::SourcePath;
using testing::TempDir;

// Every visible file must parse completely; temporaries of a killed run are hidden files.
void ExpectCompleteFiles(const std::string& out) {
  if (!fs::exists(out)) return;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    // Temporaries are hidden; the lock of a run killed before it wrote its identity may be
    // empty, and the resume takes it.
    if (name[0] == '.' || name == "experiment.lock") continue;
    const std::string text = ReadFile(e.path().string());
    ASSERT_FALSE(text.empty()) << e.path();
    if (e.path().extension() == ".csv") {
      EXPECT_EQ(text.back(), '\n') << e.path();
      EXPECT_NO_THROW(ParseCsv(text, e.path().string())) << e.path();
      if (e.path().parent_path().filename() == "episodes" &&
          name.find(".trajectory.") == std::string::npos) {
        EXPECT_EQ(ParseCsv(text, name).rows.size(), 1u) << e.path();
      }
    }
  }
}

TEST(ExperimentKill, FiveKillsThenResumeEqualsAnUninterruptedRun) {
  TempDir tmp;
  const std::string out = tmp.File("out");
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> delay_ms(300, 9000);
  for (int k = 0; k < 5; ++k) {
    const pid_t pid = testing::StartQuick(out, "2");
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ExpectCompleteFiles(out);
  }
  const pid_t pid = testing::StartQuick(out, "2");
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ExpectCompleteFiles(out);
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_NE(e.path().filename().string()[0], '.') << "temporary left: " << e.path();
  EXPECT_EQ(
      testing::WithoutWallClock(ReadFile(out + "/episodes.csv")),
      testing::WithoutWallClock(ReadFile(SourcePath("results/reference/quick/episodes.csv"))));
}

// SIGINT and SIGTERM: a message naming how many episodes are done, exit 128 + the signal, no
// temporaries; the resumed run counts on from the episodes already done.
TEST(ExperimentKill, SignalsSayHowFarTheRunGotAndTheResumeCountsOn) {
  TempDir tmp;
  const std::string out = tmp.File("out"), err = tmp.File("err.txt");
  const auto finished = [&] {
    size_t n = 0;
    if (!fs::exists(out + "/episodes")) return n;
    for (const auto& e : fs::directory_iterator(out + "/episodes")) {
      const std::string name = e.path().filename().string();
      n += name[0] != '.' && name.find(".trajectory.") == std::string::npos;
    }
    return n;
  };
  size_t expected_done = 0;
  for (const int sig : {SIGINT, SIGTERM}) {
    const pid_t pid = testing::StartQuick(out, "1", err);
    ASSERT_GT(pid, 0);
    const size_t before = finished();
    for (int i = 0; i < 1200 && finished() == before; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    kill(pid, sig);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << status;
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    expected_done = finished();
    const std::string text = ReadFile(err);
    EXPECT_NE(text.find("interrupted after " + std::to_string(expected_done) +
                        " of 4 episodes; run the same command to resume"),
              std::string::npos)
        << text;
    for (const auto& e : fs::recursive_directory_iterator(out))
      EXPECT_NE(e.path().filename().string()[0], '.') << "temporary left: " << e.path();
  }
  ASSERT_LT(expected_done, 4u) << "the run finished before the signal";
  // The resume's first progress line (stdout, off a terminal) counts on from those done.
  const std::string log = tmp.File("out.txt");
  const std::string cmd = std::string(IMAGINAV_BIN_DIR) + "/imaginav-experiment -e " +
                          SourcePath("experiments/quick.yaml") + " --out " + out + " --jobs 1 > " +
                          log + " 2> /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string progress = ReadFile(log);
  EXPECT_EQ(progress.find("quick: " + std::to_string(expected_done + 1) + "/4"),
            progress.find("quick: "))
      << progress;
}

// A kill between the final renames: the folder is marked INCOMPLETE, imaginav-compare refuses
// it (exit 2) naming the marker, and a rerun commits the whole set again.
TEST(ExperimentKill, AKillBetweenTheFinalRenamesIsMarkedAndARerunRepairsIt) {
  TempDir tmp;
  const std::string exp =
      tmp.Write("e.yaml", "name: e\nmaps: [" + SourcePath("maps/test/scenario8.yaml") +
                              "]\npaths: {scenario8: [p2]}\nagents: [none, oracle]\n");
  const std::string out = tmp.File("out"), good = tmp.File("good");
  const std::string run = std::string(IMAGINAV_BIN_DIR) + "/imaginav-experiment -e " + exp;
  ASSERT_EQ(std::system((run + " --out " + good + " 2> /dev/null").c_str()), 0);
  ASSERT_EQ(std::system((run + " --out " + out + " 2> /dev/null").c_str()), 0);
  EXPECT_FALSE(fs::exists(out + "/INCOMPLETE"));
  // The rerun finds every episode done and writes the results again: killed after 2 renames.
  const int killed = std::system(
      ("IMAGINAV_TEST_KILL_AFTER_RENAMES=2 " + run + " --out " + out + " 2> /dev/null").c_str());
  EXPECT_TRUE(WIFSIGNALED(killed) || (WIFEXITED(killed) && WEXITSTATUS(killed) == 128 + 9))
      << killed;
  EXPECT_TRUE(fs::exists(out + "/INCOMPLETE"));
  const std::string compare = std::string(IMAGINAV_BIN_DIR) + "/imaginav-compare " + good + " " +
                              out + " > /dev/null 2> " + tmp.File("err.txt");
  const int refused = std::system(compare.c_str());
  EXPECT_EQ(WEXITSTATUS(refused), 2);
  EXPECT_NE(ReadFile(tmp.File("err.txt")).find("INCOMPLETE"), std::string::npos);
  ASSERT_EQ(std::system((run + " --out " + out + " 2> /dev/null").c_str()), 0);
  EXPECT_FALSE(fs::exists(out + "/INCOMPLETE"));
  EXPECT_EQ(WEXITSTATUS(std::system(compare.c_str())), 0);
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_NE(e.path().filename().string()[0], '.') << "temporary left: " << e.path();
}

}  // namespace
}  // namespace imaginav
