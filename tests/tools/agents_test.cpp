// Agents by name: an agent preset (agents/NAME.yaml beside the models folder) runs in every tool
// that takes an agent, labelled by its name, with its episode options under those a user gives;
// the shipped recommended agent, wide60ext-eroded, is the inline wide60ext with the plan
// tolerance 0.19 m and its imagination eroded by 2 cells.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "cli_util.h"
#include "core/io.h"

namespace imaginav {
namespace {

namespace fs = std::filesystem;
using testing::RunTool;
using testing::SourcePath;
using testing::TempDir;
using testing::ToolRun;

const std::string kShort =
    "--map maps/test/scenario8.yaml --path p4 --timeout 12 --precision fp32 ";

std::string Field(const std::string& yaml, const std::string& key) {
  const size_t at = yaml.find("\n  " + key + ": ");
  if (at == std::string::npos) return "";
  const size_t start = at + key.size() + 5;
  return yaml.substr(start, yaml.find('\n', start) - start);
}

TEST(AgentPreset, NavigateRunsTheRecommendedAgentByNameAsItsInlineOptions) {
  TempDir tmp;
  const std::string a = tmp.File("preset"), b = tmp.File("inline"), c = tmp.File("given");
  ToolRun r = RunTool("navigate", kShort + "--agent wide60ext-eroded --out " + a, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("scenario8 p4 wide60ext-eroded:"), std::string::npos) << r.err;
  r = RunTool(
      "navigate",
      kShort + "--agent wide60ext --astar-goal-tolerance 0.19 --imaginer-erode 2 --out " + b, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadFile(a + "/trajectory.csv"), ReadFile(b + "/trajectory.csv"));
  EXPECT_NE(ReadFile(a + "/episode.csv").find(",p4,wide60ext-eroded,"), std::string::npos);
  // run.yaml holds what ran: the preset's options.
  const std::string run = ReadFile(a + "/run.yaml");
  EXPECT_EQ(Field(run, "imaginer-erode"), "2");
  EXPECT_EQ(Field(run, "astar-goal-tolerance"), "0.19");
  // A flag given wins over the preset.
  r = RunTool("navigate", kShort + "--agent wide60ext-eroded --imaginer-erode 0 --out " + c, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Field(ReadFile(c + "/run.yaml"), "imaginer-erode"), "0");
  EXPECT_EQ(Field(ReadFile(c + "/run.yaml"), "astar-goal-tolerance"), "0.19");
  EXPECT_NE(ReadFile(c + "/trajectory.csv"), ReadFile(a + "/trajectory.csv"));
}

// An episode's run.yaml reruns as written, from another folder: its files by absolute path.
TEST(AgentPreset, AnEpisodesRunYamlRerunsAsWrittenFromAnyFolder) {
  TempDir tmp;
  const std::string a = tmp.File("first"), b = tmp.File("again");
  ASSERT_EQ(RunTool("navigate", kShort + "--agent wide60ext-eroded --out " + a, tmp).status, 0);
  const std::string err = tmp.File("err.txt");
  const std::string cmd = "cd " + tmp.path() + " && " + std::string(IMAGINAV_BIN_DIR) +
                          "/imaginav-navigate --config " + a + "/run.yaml --out " + b + " 2> " +
                          err;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << ReadFile(err);
  EXPECT_EQ(ReadFile(a + "/trajectory.csv"), ReadFile(b + "/trajectory.csv"));
}

TEST(AgentPreset, AnExperimentColumnByPresetEqualsItsInlineColumn) {
  TempDir tmp;
  const std::string e = tmp.Write(
      "e.yaml", "name: presets\nmaps: [" + SourcePath("maps/test/scenario8.yaml") +
                    "]\npaths: {scenario8: [p4]}\nagents:\n  - wide60ext-eroded\n"
                    "  - {name: inline, agent: wide60ext, episode: {astar: {goal_tolerance: "
                    "0.19}, imaginer: {erode: 2}}}\n"
                    "  - {name: e0, agent: wide60ext-eroded, episode: {imaginer: {erode: 0}}}\n"
                    "models: " +
                    SourcePath("models") +
                    "\nseeds: [1]\nepisode: {precision: fp32, timeout: 12}\nevaluation: "
                    "{samples: 2, seed: 7}\n");
  const ToolRun r = RunTool("experiment", "-e " + e + " --out " + tmp.File("out") + " -j 2", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable t = ParseCsv(ReadFile(tmp.File("out/episodes.csv")), "episodes.csv");
  std::map<std::string, std::vector<std::string>> rows;
  for (const auto& row : t.rows) rows[row[2]] = row;
  ASSERT_EQ(rows.size(), 3u);
  for (size_t i = 3; i < t.header.size(); ++i) {
    if (t.header[i].find("wall") != std::string::npos ||
        t.header[i].find("_ms") != std::string::npos)
      continue;
    EXPECT_EQ(rows["wide60ext-eroded"][i], rows["inline"][i]) << t.header[i];
  }
  EXPECT_NE(rows["e0"], rows["inline"]);
  const std::string run = ReadFile(tmp.File("out/run.yaml"));
  EXPECT_NE(run.find("wide60ext-eroded: {agent: wide60ext-eroded, runs: wide60ext, "
                     "astar.goal_tolerance: 0.19, imaginer.erode: 2}"),
            std::string::npos)
      << run;
  // The imagination table has the preset's column.
  EXPECT_NE(ReadFile(tmp.File("out/table_imagination.csv")).find("wide60ext-eroded"),
            std::string::npos);
}

TEST(AgentPreset, ImagineAndEvalRunThePresetsModelWithItsImaginationOptions) {
  TempDir tmp;
  const std::string pose = "--map maps/test/scenario8.yaml --pose 16,4,3.14 --precision fp32 ";
  ASSERT_EQ(
      RunTool("imagine", pose + "--model wide60ext-eroded --out " + tmp.File("p"), tmp).status, 0);
  ASSERT_EQ(RunTool("imagine", pose + "--model wide60ext --out " + tmp.File("m"), tmp).status, 0);
  const std::string run = ReadFile(tmp.File("p/run.yaml"));
  EXPECT_NE(run.find("  agent: wide60ext-eroded\n"), std::string::npos) << run;
  EXPECT_NE(run.find("  erode: 2\n"), std::string::npos) << run;
  const cv::Mat eroded = cv::imread(tmp.File("p/result.pgm"), cv::IMREAD_GRAYSCALE);
  const cv::Mat plain = cv::imread(tmp.File("m/result.pgm"), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(eroded.empty());
  ASSERT_FALSE(plain.empty());
  EXPECT_GT(cv::countNonZero(plain), 0);
  EXPECT_LT(cv::countNonZero(eroded), cv::countNonZero(plain));
  // A built-in agent runs no network: refused in one line.
  const ToolRun bad = RunTool("imagine", pose + "--model oracle --out " + tmp.File("o"), tmp);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--model = oracle: is built in"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(tmp.File("o")));

  const ToolRun ev = RunTool("eval",
                             "--models wide60ext-eroded wide60ext --maps maps/test/scenario8.yaml "
                             "--samples 3 --examples 0 --precision fp32 --out " +
                                 tmp.File("ev"),
                             tmp);
  ASSERT_EQ(ev.status, 0) << ev.err;
  const CsvTable t = ParseCsv(ReadFile(tmp.File("ev/table_imagination.csv")), "t");
  const int p = t.Column("wide60ext-eroded"), m = t.Column("wide60ext");
  ASSERT_GE(p, 0);
  ASSERT_GE(m, 0);
  ASSERT_EQ(t.rows[0][0], "imagination_pixels");
  EXPECT_LT(std::stod(t.rows[0][static_cast<size_t>(p)]),
            std::stod(t.rows[0][static_cast<size_t>(m)]));
}

TEST(AgentPreset, AReplayShowsThePresetsRecord) {
  TempDir tmp;
  const std::string out = tmp.File("nav");
  ASSERT_EQ(RunTool("navigate",
                    "--map maps/test/scenario8.yaml --path p4 --timeout 3 --precision fp32 "
                    "--agent wide60ext-eroded --record --out " +
                        out,
                    tmp)
                .status,
            0);
  EXPECT_NE(ReadFile(out + "/record/record.yaml").find("agent: wide60ext-eroded"),
            std::string::npos);
  const ToolRun r = RunTool("replay", out + " --sheet-frames 2 --frame-period 1", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out + "/replay/replay.png"));
}

// A user's preset beside their own models folder; its mistakes are one line naming the file.
TEST(AgentPreset, AUsersPresetIsFoundBesideItsModelsAndItsErrorsNameTheFile) {
  TempDir tmp;
  fs::create_directories(tmp.File("models"));
  fs::copy_file(SourcePath("models/unet60ext.pt"), tmp.File("models/unet60ext.pt"));
  fs::copy_file(SourcePath("models/unet60ext.yaml"), tmp.File("models/unet60ext.yaml"));
  tmp.Write("agents/slow-oracle.yaml",
            "agent: oracle\ndescription: the oracle, slower\nepisode: {robot: {v_max: 0.3}}\n");
  tmp.Write("agents/typo.yaml", "agent: oracle\nepisode: {robot: {v_maxx: 0.3}}\n");
  tmp.Write("agents/nomodel.yaml", "agent: unet100\n");
  tmp.Write("agents/unet60ext.yaml", "agent: oracle\n");
  const std::string models = " --models " + tmp.File("models") + " --out ";
  const std::string base = "--map maps/test/scenario8.yaml --path p4 --timeout 3 ";
  ToolRun r = RunTool("navigate", base + "--agent slow-oracle" + models + tmp.File("s"), tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Field(ReadFile(tmp.File("s/run.yaml")), "robot-v-max"), "0.3");
  auto refused = [&](const std::string& agent, const std::vector<std::string>& parts) {
    const ToolRun bad =
        RunTool("navigate", base + "--agent " + agent + models + tmp.File("x"), tmp);
    EXPECT_EQ(bad.status, 2) << agent;
    EXPECT_EQ(testing::Lines(bad.err), 1) << bad.err;
    for (const auto& p : parts) EXPECT_NE(bad.err.find(p), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(tmp.File("x")));
  };
  // In an experiment, a preset of a built-in agent runs under its name.
  const std::string e =
      tmp.Write("e.yaml", "name: mine\nmaps: [" + SourcePath("maps/test/scenario8.yaml") +
                              "]\npaths: {scenario8: [p4]}\nagents: [slow-oracle]\nmodels: " +
                              tmp.File("models") + "\nepisode: {timeout: 3}\n");
  r = RunTool("experiment", "-e " + e + " --out " + tmp.File("ex"), tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(ReadFile(tmp.File("ex/episodes.csv")).find("scenario8,p4,slow-oracle,1,"),
            std::string::npos);
  refused("typo", {tmp.File("agents/typo.yaml"), "v_maxx", "did you mean 'v_max'"});
  refused("nomodel", {tmp.File("agents/nomodel.yaml"), "agent", "unet100", "unknown agent"});
  refused("unet60ext", {tmp.File("agents/unet60ext.yaml"), "named like the model"});
  refused("slow-orcale", {"unknown agent", "did you mean 'slow-oracle'"});
}

}  // namespace
}  // namespace imaginav
