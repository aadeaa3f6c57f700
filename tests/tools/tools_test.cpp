// End-to-end checks of the command-line tools: outputs, and the bad-input contract (exit 2,
// exactly one error line naming the file/field, nothing written).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_util.h"
#include "core/io.h"

namespace imaginav {
namespace {

namespace fs = std::filesystem;
using testing::ExpectBadInput;
using testing::Lines;
using testing::RunTool;
using testing::SourcePath;
using testing::TempDir;
using testing::ToolRun;

TEST(ScanTool, WritesEveryFileForTheTableGroupPose) {
  TempDir tmp;
  const std::string out = tmp.File("out");
  const ToolRun r =
      RunTool("scan", "--map maps/test/scenario6.yaml --pose 3.8,6.2,1.5708 --out " + out, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> files = {"scan.csv",    "scene.png", "run.yaml",    "gt60.pgm",
                                    "gt60ext.pgm", "gt100.pgm", "gt100ext.pgm"};
  for (const char* ch : {"unknown", "free", "wall", "chair", "table"})
    for (const char* s : {"60", "100"})
      files.push_back(std::string("input") + s + "_" + ch + ".pgm");
  for (const auto& f : files) EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const std::string csv = ReadFile(out + "/scan.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "beam,angle_rad,range_m,hit,class,type_id,object");
  EXPECT_EQ(Lines(csv), 361);
  EXPECT_NE(csv.find(",object,table,4,"), std::string::npos);  // the table4 group's legs
  EXPECT_NE(csv.find(",object,chair,9,"), std::string::npos);  // the chair3 legs
  // Same seed, same bytes.
  const std::string out2 = tmp.File("out2");
  ASSERT_EQ(
      RunTool("scan", "--map maps/test/scenario6.yaml --pose 3.8,6.2,1.5708 --out " + out2, tmp)
          .status,
      0);
  EXPECT_EQ(ReadFile(out2 + "/scan.csv"), csv);
  EXPECT_EQ(ReadFile(out2 + "/gt100ext.pgm"), ReadFile(out + "/gt100ext.pgm"));
}

TEST(ScanTool, OptionsFromYamlAndFlags) {
  TempDir tmp;
  const std::string cfg = tmp.Write("scan.yaml", "beams: 90\nnoise: 0.0\nseed: 3\n");
  const std::string out = tmp.File("out");
  const ToolRun r = RunTool("scan",
                            "--config " + cfg +
                                " --beams 45 --map maps/test/scenario6.yaml"
                                " --pose 3.8,6.2,1.5708 --out " +
                                out,
                            tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Lines(ReadFile(out + "/scan.csv")), 46);  // the flag wins over the file
  const std::string meta = ReadFile(out + "/run.yaml");
  EXPECT_NE(meta.find("beams: 45"), std::string::npos) << meta;
  EXPECT_NE(meta.find("noise: 0"), std::string::npos) << meta;
  EXPECT_NE(meta.find("revision:"), std::string::npos);
}

TEST(ScanTool, BadInput) {
  TempDir tmp;
  const std::string out = tmp.File("out");
  const std::string pose = " --pose 3.8,6.2,1.5708 --out " + out;
  ExpectBadInput("scan", "--map maps/test/nope.yaml" + pose, tmp, out, {"nope.yaml"});
  const std::string bad = tmp.Write("bad.yaml", "name: x\nbounds: [0, 0\n");
  ExpectBadInput("scan", "--map " + bad + pose, tmp, out, {"bad.yaml", "malformed YAML"});
  const std::string unknown =
      tmp.Write("m/unknown.yaml",
                "catalog: " + SourcePath("maps/objects.yaml") +
                    "\nbounds: [0, 0, 10, 10]\nobjects:\n  - {type: sofa, pose: [5, 5, 0]}\n");
  ExpectBadInput("scan", "--map " + unknown + pose, tmp, out,
                 {"unknown.yaml", "objects[0].type", "sofa"});
  ExpectBadInput("scan", "--map maps/test/scenario6.yaml --pose 40,6.2,0 --out " + out, tmp, out,
                 {"scenario6.yaml", "--pose", "outside the map"});
  ExpectBadInput("scan", "--map maps/test/scenario6.yaml --pose 2.4,8.2,0 --out " + out, tmp, out,
                 {"--pose", "overlaps a leg of object 0 (table4)"});
  ExpectBadInput("scan", "--map maps/test/scenario6.yaml --pose 1,2 --out " + out, tmp, out,
                 {"--pose", "x,y,theta"});
  ExpectBadInput("scan", "--map maps/test/scenario6.yaml --range-max -1" + pose, tmp, out,
                 {"range_max", "-1"});
  ExpectBadInput("scan", "--map maps/test/scenario6.yaml --beams ten" + pose, tmp, out,
                 {"--beams"});
  const std::string file = tmp.Write("afile", "x");
  ExpectBadInput("scan", "--map maps/test/scenario6.yaml --pose 3.8,6.2,0 --out " + file + "/sub",
                 tmp, file + "/sub", {"afile/sub", "--out"});
}

TEST(RenderTool, WritesMapServerPairAndPng) {
  TempDir tmp;
  const std::string out = tmp.File("r");
  const ToolRun r = RunTool("render", "--map maps/train/scenario4.yaml --out " + out, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  MapServerInfo info;
  const Grid8 occ = ReadMapServer(out + "/map.yaml", &info);
  EXPECT_DOUBLE_EQ(info.resolution, 0.05);
  EXPECT_DOUBLE_EQ(info.origin.x(), -6.0);
  EXPECT_EQ(occ.width(), 666);
  EXPECT_EQ(occ.height(), 521);
  EXPECT_TRUE(fs::exists(out + "/map.png"));
  ExpectBadInput("render", "--map maps/train/scenario4.yaml --resolution 0 --out " + tmp.File("r2"),
                 tmp, tmp.File("r2"), {"--resolution", "0"});
}

TEST(NavigateTool, BadInput) {
  TempDir tmp;
  const std::string out = tmp.File("nav");
  const std::string base = "--map maps/test/scenario8.yaml --path p1 --out " + out;
  ExpectBadInput("navigate", base + " --agent teleport", tmp, out, {"--agent", "teleport"});
  ExpectBadInput("navigate", base + " --agent unet60 --models " + tmp.File("none"), tmp, out,
                 {"--agent", "unet60.pt"});
  ExpectBadInput("navigate", "--map maps/test/scenario8.yaml --path p9 --out " + out, tmp, out,
                 {"scenario8.yaml", "--path", "p9"});
  ExpectBadInput("navigate", base + " --timeout -5", tmp, out, {"timeout", "-5"});
  ExpectBadInput("navigate", base + " --robot-v-max nan", tmp, out, {"v_max"});
  ExpectBadInput("navigate", base + " --safety-margin 5", tmp, out, {"safety_margin", "5"});
  ExpectBadInput("navigate", base + " --imagination-rate 10", tmp, out, {"imagination_rate", "10"});
}

TEST(NavigateTool, WritesTheEpisodeFiles) {
  TempDir tmp;
  const std::string out = tmp.File("nav");
  const ToolRun r = RunTool("navigate",
                            "--map maps/test/scenario8.yaml --path p1 --agent oracle --timeout 8 "
                            "--seed 3 --out " +
                                out,
                            tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"episode.csv", "trajectory.csv", "trajectory.png", "costmap.pgm",
                        "costmap.yaml", "run.yaml"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  std::istringstream episode(ReadFile(out + "/episode.csv"));
  std::string header, row, extra;
  std::getline(episode, header);
  std::getline(episode, row);
  EXPECT_FALSE(std::getline(episode, extra));
  EXPECT_EQ(header,
            "map,path,agent,seed,success,reason,path_length_m,duration_s,avg_velocity_mps,"
            "under_object_s,under_object_share,collisions,min_clearance_m,cycle_ms_mean,"
            "cycle_ms_p95,fallback_s,fallback_plans,recoveries,keepouts,replans,shortest_path_m,"
            "spl,safety_share_0.1,jerk_rms,curvature_mean,imagination_ms_mean");
  EXPECT_EQ(row.rfind("scenario8,p1,oracle,3,0,timeout,", 0), 0u) << row;
  // 8 s at 10 Hz: one trajectory row per control cycle.
  std::istringstream traj(ReadFile(out + "/trajectory.csv"));
  std::string line;
  std::getline(traj, line);
  EXPECT_EQ(line, "t,x,y,theta,v,omega,under_object,clearance");
  int rows = 0;
  while (std::getline(traj, line)) ++rows;
  EXPECT_EQ(rows, 80);
  MapServerInfo info;
  const Grid8 cost = ReadMapServer(out + "/costmap.yaml", &info);
  EXPECT_DOUBLE_EQ(info.resolution, 0.05);
  EXPECT_GT(cost.width(), 0);
}

TEST(PlanTool, PlansAndRejectsBlockedOrUnreachableQueries) {
  TempDir tmp;
  const std::string out = tmp.File("plan");
  const ToolRun r =
      RunTool("plan", "--map maps/test/scenario6.yaml --start 1,1 --goal 8,8 --out " + out, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out + "/path.png"));
  std::istringstream csv(ReadFile(out + "/path.csv"));
  std::string line, last;
  std::getline(csv, line);
  EXPECT_EQ(line, "x,y,s");
  while (std::getline(csv, line)) last = line;
  const double length = std::stod(last.substr(last.rfind(',') + 1));
  EXPECT_GE(length, std::hypot(7.0, 7.0) - 0.1);
  const std::string out2 = tmp.File("plan2");
  const std::string map = "--map maps/test/scenario6.yaml --out " + out2;
  ExpectBadInput("plan", map + " --start 1,1 --goal 80,80", tmp, out2, {"outside"});
  ExpectBadInput("plan", map + " --start 1,x --goal 8,8", tmp, out2, {"--start", "1,x"});
  ExpectBadInput("plan", map + " --start 1,1 --goal 8,8 --cost-weight -1", tmp, out2,
                 {"cost_weight"});
}

// A model the user trains is an agent with no code change: imaginav-train --out DIR/mine.pt,
// then --agent mine in imaginav-navigate and `agents: [mine]` in an experiment file.
TEST(OwnModel, TrainedModelRunsAsAnAgentInNavigateAndExperiments) {
  TempDir tmp;
  const std::string data = tmp.File("data"), models = tmp.File("models");
  ToolRun r = RunTool("dataset",
                      "--maps maps/train/scenario3.yaml --samples 12 --seed 1 --out " + data, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  fs::create_directories(models);
  r = RunTool("train",
              "--data " + data + " --size 60 --truth normal --epochs 1 --batch 4 --seed 1 --out " +
                  models + "/mine.pt",
              tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(models + "/mine.yaml"));

  const std::string nav = tmp.File("nav");
  r = RunTool("navigate",
              "--map maps/test/scenario8.yaml --path p2 --agent mine --models " + models +
                  " --timeout 10 --out " + nav,
              tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable ep = ParseCsv(ReadFile(nav + "/episode.csv"), "episode.csv");
  EXPECT_EQ(ep.rows[0][static_cast<size_t>(ep.Column("agent"))], "mine");
  // An unknown name lists the agents that exist.
  ExpectBadInput("navigate",
                 "--map maps/test/scenario8.yaml --path p2 --agent yours --models " + models +
                     " --out " + tmp.File("nav2"),
                 tmp, tmp.File("nav2"), {"--agent", "yours", "none, dilate, oracle, mine"});

  const std::string exp = tmp.Write(
      "mine.yaml", "name: mine\nmaps: [" + SourcePath("maps/test/scenario8.yaml") +
                       "]\npaths: {scenario8: [p2]}\nagents: [none, mine]\nmodels: " + models +
                       "\nepisode: {timeout: 10}\nevaluation: {samples: 3, examples: 0}\n");
  const std::string out = tmp.File("exp");
  r = RunTool("experiment", "-e " + exp + " --out " + out + " --jobs 2", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string episodes = ReadFile(out + "/episodes.csv");
  EXPECT_NE(episodes.find("scenario8,p2,mine,1,"), std::string::npos) << episodes;
  const CsvTable imag = ParseCsv(ReadFile(out + "/table_imagination.csv"), "imagination");
  EXPECT_GE(imag.Column("mine"), 0);
  EXPECT_LT(imag.Column("mine_paper"), 0);  // the paper has no such model
}

TEST(Tools, HelpExitsZero) {
  TempDir tmp;
  EXPECT_EQ(RunTool("scan", "--help", tmp).status, 0);
  EXPECT_EQ(RunTool("render", "--help", tmp).status, 0);
  for (const char* t : {"dataset", "train", "imagine", "eval", "navigate", "plan"})
    EXPECT_EQ(RunTool(t, "--help", tmp).status, 0) << t;
}

}  // namespace
}  // namespace imaginav
