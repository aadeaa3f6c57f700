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
    if (name[0] == '.') continue;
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
