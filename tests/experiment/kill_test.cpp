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

pid_t Start(const std::string& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string bin = std::string(IMAGINAV_BIN_DIR) + "/imaginav-experiment";
    const std::string exp = SourcePath("experiments/quick.yaml");
    freopen("/dev/null", "w", stderr);
    execl(bin.c_str(), "imaginav-experiment", "-e", exp.c_str(), "--out", out.c_str(), "--jobs",
          "2", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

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
    const pid_t pid = Start(out);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ExpectCompleteFiles(out);
  }
  const pid_t pid = Start(out);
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

}  // namespace
}  // namespace imaginav
