// End-to-end checks of the command-line tools: outputs, and the bad-input contract (exit 2,
// exactly one error line naming the file/field, nothing written).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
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

// imaginav-scan at the table group's pose with a --config file and more flags.
ToolRun ScanWithConfig(const std::string& cfg, const std::string& flags, const std::string& out,
                       const TempDir& tmp) {
  return RunTool("scan",
                 "--config " + cfg + " " + flags +
                     " --map maps/test/scenario6.yaml --pose 3.8,6.2,1.5708 --out " + out,
                 tmp);
}

TEST(ScanTool, OptionsFromYamlAndFlags) {
  TempDir tmp;
  const std::string cfg =
      tmp.Write("scan.yaml", "laser-beams: 90\nlaser-noise-sigma: 0.0\nseed: 3\n");
  const std::string out = tmp.File("out");
  const ToolRun r = ScanWithConfig(cfg, "--laser-beams 45", out, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Lines(ReadFile(out + "/scan.csv")), 46);  // the flag wins over the file
  const std::string meta = ReadFile(out + "/run.yaml");
  EXPECT_NE(meta.find("laser-beams: 45"), std::string::npos) << meta;
  EXPECT_NE(meta.find("laser-noise-sigma: 0"), std::string::npos) << meta;
  EXPECT_NE(meta.find("revision:"), std::string::npos);
}

// An option's former spelling still works for one release, with one warning line naming the
// spelling to use, on the command line and in a --config file.
TEST(Tools, AFormerSpellingWarnsAndStillWorks) {
  TempDir tmp;
  const std::string cfg = tmp.Write("scan.yaml", "beams: 30\n");
  const std::string out = tmp.File("out");
  const ToolRun r = ScanWithConfig(cfg, "--noise 0", out, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Lines(ReadFile(out + "/scan.csv")), 31);
  EXPECT_NE(r.err.find("warning: --noise is deprecated and goes in the next release: use "
                       "--laser-noise-sigma"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("warning: --beams is deprecated and goes in the next release: use "
                       "--laser-beams"),
            std::string::npos)
      << r.err;
  EXPECT_NE(ReadFile(out + "/run.yaml").find("laser-noise-sigma: 0"), std::string::npos);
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
  ExpectBadInput("scan", "--map maps/test/scenario6.yaml --laser-range-max -1" + pose, tmp, out,
                 {"range_max", "-1"});
  ExpectBadInput("scan", "--map maps/test/scenario6.yaml --laser-beams ten" + pose, tmp, out,
                 {"--laser-beams"});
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

// Runs a tool from `dir` (not the source folder); returns its exit status.
int RunIn(const std::string& dir, const std::string& tool, const std::string& args,
          const std::string& err) {
  const std::string cmd = "cd " + dir + " && " + std::string(IMAGINAV_BIN_DIR) + "/imaginav-" +
                          tool + " " + args + " > /dev/null 2> " + err;
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

TEST(NavigateTool, FindsModelsByPathByFolderAndFromOutsideTheRepository) {
  TempDir tmp;
  const std::string map = SourcePath("maps/test/scenario8.yaml");
  const std::string base = "--map " + map + " --path p1 --timeout 2 ";
  const std::string err = tmp.File("err.txt");
  // From a folder without models/: the repository's shipped models.
  ASSERT_EQ(RunIn(tmp.path(), "navigate", base + "--agent unet60 --out a", err), 0)
      << ReadFile(err);
  EXPECT_NE(ReadFile(tmp.File("a/episode.csv")).find(",unet60,"), std::string::npos);
  // A model file by its path: the agent is named by the stem.
  fs::create_directories(tmp.File("mine"));
  fs::copy_file(SourcePath("models/unet60ext.pt"), tmp.File("mine/tiny.pt"));
  fs::copy_file(SourcePath("models/unet60ext.yaml"), tmp.File("mine/tiny.yaml"));
  ASSERT_EQ(RunIn(tmp.path(), "navigate", base + "--agent mine/tiny.pt --out b", err), 0)
      << ReadFile(err);
  EXPECT_NE(ReadFile(tmp.File("b/episode.csv")).find(",tiny,"), std::string::npos);
  // --models names the folder; a name missing there is bad input naming it.
  ASSERT_EQ(RunIn(tmp.path(), "navigate", base + "--agent tiny --models mine --out c", err), 0)
      << ReadFile(err);
  EXPECT_EQ(RunIn(tmp.path(), "navigate", base + "--agent unet60 --models mine --out d", err), 2);
  EXPECT_NE(ReadFile(err).find("tiny"), std::string::npos) << ReadFile(err);  // what is there
  EXPECT_EQ(RunIn(tmp.path(), "navigate", base + "--agent mine/nope.pt --out d", err), 2);
  EXPECT_FALSE(fs::exists(tmp.File("d")));
}

// generate and import find the object catalog from any folder, like the models; generate's
// --paths is a count, not a path, also in a --config file (its own run.yaml's options).
TEST(GenerateTool, WorksFromOutsideTheRepositoryAndReadsItsOwnOptions) {
  TempDir tmp;
  const std::string err = tmp.File("err.txt");
  ASSERT_EQ(RunIn(tmp.path(), "generate", "--count 1 --seed 3 --paths 2 --out set", err), 0)
      << ReadFile(err);
  EXPECT_TRUE(fs::exists(tmp.File("set/manifest.csv")));
  const std::string config = tmp.Write("gen.yaml", "count: 1\nseed: 3\npaths: 2\n");
  ASSERT_EQ(RunIn(tmp.path(), "generate", "--config gen.yaml --out again", err), 0)
      << ReadFile(err);
  EXPECT_EQ(ReadFile(tmp.File("set/manifest.csv")), ReadFile(tmp.File("again/manifest.csv")));
}

TEST(ImagineTool, ResultIsTheThresholdedImaginationAndRunYamlRecordsWhatWasUsed) {
  TempDir tmp;
  const std::string out = tmp.File("im");
  const ToolRun r = RunTool("imagine",
                            "--model models/unet100ext.pt --map maps/test/scenario8.yaml "
                            "--pose 13.5,7,0 --out " +
                                out,
                            tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const cv::Mat result = cv::imread(out + "/result.pgm", cv::IMREAD_UNCHANGED);
  const cv::Mat probability = cv::imread(out + "/probability.pgm", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(result.empty());
  ASSERT_FALSE(probability.empty());
  EXPECT_EQ(result.rows, 100);
  // 0 or 255 only, and 255 exactly where the probability is above the threshold.
  const std::string run = ReadFile(out + "/run.yaml");
  EXPECT_NE(run.find("used:\n  postprocess: calibrated\n"), std::string::npos) << run;
  const size_t at = run.find("\n  threshold: ", run.find("used:\n"));
  ASSERT_NE(at, std::string::npos) << run;
  const double threshold = std::stod(run.substr(at + 14));
  EXPECT_GT(threshold, 0.0);
  EXPECT_LT(threshold, 1.0);
  const std::string meta = ReadFile(SourcePath("models/unet100ext.yaml"));
  const size_t sigma = meta.find("\nmask_sigma: ");
  ASSERT_NE(sigma, std::string::npos);
  // The model's calibrated mask, or "none" where its calibration chose no mask (sigma 0).
  const std::string model_sigma = meta.substr(sigma + 13, meta.find('\n', sigma + 1) - sigma - 13);
  EXPECT_NE(run.find("mask_sigma: " + (model_sigma == "0" ? std::string("none") : model_sigma)),
            std::string::npos)
      << run;
  int set = 0;
  for (int y = 0; y < result.rows; ++y)
    for (int x = 0; x < result.cols; ++x) {
      const int v = result.at<unsigned char>(y, x);
      ASSERT_TRUE(v == 0 || v == 255) << v;
      set += v == 255;
      if (std::abs(probability.at<unsigned char>(y, x) - 255.0 * threshold) > 1.5) {
        EXPECT_EQ(v == 255, probability.at<unsigned char>(y, x) > 255.0 * threshold);
      }
    }
  EXPECT_GT(set, 0);
}

TEST(EvalTool, ReportsEveryPostProcessingOfEveryModelAsItsOwnColumn) {
  TempDir tmp;
  const std::string out = tmp.File("ev");
  const ToolRun r = RunTool("eval",
                            "--models models/unet60ext.pt --maps maps/test/scenario8.yaml "
                            "--samples 3 --examples 0 --postprocess calibrated,paper,none --out " +
                                out,
                            tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> lines;
  std::stringstream csv(ReadFile(out + "/table_imagination.csv"));
  for (std::string l; std::getline(csv, l);) lines.push_back(l);
  ASSERT_FALSE(lines.empty());
  // NAME+postprocess_paper: this model with the paper's post-processing. No paper:NAME (the
  // paper's published figures): they are sums over its three test maps, and this run has one.
  EXPECT_EQ(
      lines[0].rfind("metric,unet60ext,unet60ext+postprocess_paper,unet60ext+postprocess_none,", 0),
      0u)
      << lines[0];
  bool threshold_row = false;
  for (const auto& l : lines)
    if (l.rfind("threshold,", 0) == 0) {
      threshold_row = true;
      EXPECT_NE(l.find(",0.2,0.5,"), std::string::npos) << l;  // paper's, then none's
    }
  EXPECT_TRUE(threshold_row);
  // On the three test maps the paper's figures stand beside the model's.
  const ToolRun three = RunTool("eval",
                                "--models models/unet60ext.pt --maps maps/test/scenario6.yaml "
                                "maps/test/scenario7.yaml maps/test/scenario8.yaml --samples 1 "
                                "--examples 0 --out " +
                                    tmp.File("ev3"),
                                tmp);
  ASSERT_EQ(three.status, 0) << three.err;
  EXPECT_EQ(ReadFile(tmp.File("ev3/table_imagination.csv"))
                .rfind("metric,unet60ext,paper:unet60ext,unet60ext+postprocess_paper,", 0),
            0u);
  const ToolRun bad = RunTool("eval",
                              "--models models/unet60ext.pt --maps maps/test/scenario8.yaml "
                              "--samples 3 --postprocess paper,Paper --out " +
                                  tmp.File("ev2"),
                              tmp);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--postprocess"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.File("ev2")));
}

TEST(Tools, ConfigPathsAreRelativeToTheConfigFile) {
  TempDir tmp;
  fs::create_directories(tmp.File("cfg"));
  tmp.Write("cfg/render.yaml", "map: " + SourcePath("maps/test/scenario6.yaml") + "\nout: here\n");
  const std::string err = tmp.File("err.txt");
  // Run from the source folder: `out: here` is cfg/here, not ./here.
  ASSERT_EQ(RunIn(SourcePath(""), "render", "--config " + tmp.File("cfg/render.yaml"), err), 0)
      << ReadFile(err);
  EXPECT_TRUE(fs::exists(tmp.File("cfg/here/map.png")));
  EXPECT_FALSE(fs::exists(SourcePath("here")));
  // A flag still wins over the file.
  ASSERT_EQ(RunIn(SourcePath(""), "render",
                  "--config " + tmp.File("cfg/render.yaml") + " --out " + tmp.File("flag"), err),
            0);
  EXPECT_TRUE(fs::exists(tmp.File("flag/map.png")));
}

TEST(NavigateTool, ARerunLeavesNoOutputOfTheEarlierRun) {
  TempDir tmp;
  const std::string out = tmp.File("nav");
  const std::string base =
      "--map maps/test/scenario8.yaml --path p1 --agent none --timeout 3 --out " + out;
  ASSERT_EQ(RunTool("navigate", base + " --profile", tmp).status, 0);
  EXPECT_TRUE(fs::exists(out + "/profile.csv"));
  ASSERT_EQ(RunTool("navigate", base, tmp).status, 0);
  EXPECT_FALSE(fs::exists(out + "/profile.csv"));  // not this run's
  EXPECT_TRUE(fs::exists(out + "/trajectory.png"));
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
  // The costmap loads as map_server reads it: free space free, walls and legs occupied (before,
  // raw costs under negate 0 loaded free space as occupied).
  MapServerInfo info;
  const Grid8 occ = ReadMapServer(out + "/costmap.yaml", &info);
  EXPECT_DOUBLE_EQ(info.resolution, 0.05);
  EXPECT_EQ(info.mode, "scale");
  ASSERT_GT(occ.width(), 0);
  long free = 0, occupied = 0, unknown = 0;
  for (unsigned char v : occ.data()) {
    free += v == kOccFree;
    occupied += v == kOccOccupied;
    unknown += v == kOccUnknown;
  }
  EXPECT_GT(free, occupied);
  EXPECT_GT(occupied, 0);
  EXPECT_EQ(unknown, 0);
  const Eigen::Vector2i wall = occ.WorldToCell({-5.0, 5.0});  // scenario8's west wall
  EXPECT_EQ(occ.at(wall.x(), wall.y()), kOccOccupied);
  // And this project's own map_server importer reads it as a map with walls.
  const ToolRun imported =
      RunTool("import", "map-server " + out + "/costmap.yaml --out " + tmp.File("costs.yaml"), tmp);
  EXPECT_EQ(imported.status, 0) << imported.err;
  EXPECT_TRUE(fs::exists(tmp.File("costs.yaml")));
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
  ExpectBadInput("plan", map + " --start 1,1 --goal 8,8 --astar-cost-weight -1", tmp, out2,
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
  EXPECT_LT(imag.Column("paper:mine"), 0);  // the paper has no such model
}

// Validation by map through the tool, and --calibrate-only rewriting the calibration record on
// the model's own validation maps.
TEST(TrainTool, ValidatesByMapAndRecalibratesOnTheRecordedValidationMaps) {
  TempDir tmp;
  const std::string data = tmp.File("data"), models = tmp.File("models");
  ToolRun r = RunTool("dataset",
                      "--maps maps/train/scenario3.yaml maps/train/scenario4.yaml --samples 16 "
                      "--seed 1 --hard-share 0.5 --long-table-weight 3 --out " +
                          data,
                      tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  fs::create_directories(models);
  const std::string model = models + "/m.pt";
  r = RunTool("train",
              "--data " + data + " --size 60 --truth normal --epochs 1 --batch 4 --val-maps " +
                  "scenario4 --precision fp32 --out " + model,
              tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  auto list = [](const YAML::Node& n) { return n.as<std::vector<std::string>>(); };
  YAML::Node info = YAML::LoadFile(models + "/m.yaml");
  EXPECT_EQ(list(info["validation"]["maps"]), std::vector<std::string>{"scenario4"});
  EXPECT_EQ(list(info["training"]["maps"]), std::vector<std::string>{"scenario3"});
  EXPECT_EQ(info["training"]["precision"].as<std::string>(), "fp32");
  EXPECT_EQ(info["training"]["samples"].as<int>() + info["validation"]["samples"].as<int>(), 16);
  const std::string revision = info["revision"].as<std::string>();
  EXPECT_EQ(info["calibration"]["revision"].as<std::string>(), revision);
  // Spoil the calibration record; --calibrate-only (no --val-maps) writes it again.
  info["calibration"]["revision"] = "spoiled";
  info["threshold"] = 0.999;
  YAML::Emitter e;
  e << info;
  WriteFileAtomic(models + "/m.yaml", std::string(e.c_str()) + "\n");
  r = RunTool("train",
              "--data " + data + " --size 60 --truth normal --calibrate-only --out " + model, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const YAML::Node again = YAML::LoadFile(models + "/m.yaml");
  EXPECT_EQ(again["calibration"]["revision"].as<std::string>(), revision);
  EXPECT_NE(again["threshold"].as<double>(), 0.999);
  EXPECT_EQ(list(again["validation"]["maps"]), std::vector<std::string>{"scenario4"});
  EXPECT_EQ(list(again["training"]["maps"]), std::vector<std::string>{"scenario3"});
  ExpectBadInput(
      "train",
      "--data " + data + " --size 60 --truth normal --val-maps scenario9 --out " + models + "/n.pt",
      tmp, models + "/n.pt", {"val_maps", "scenario9"});
}

// A tool's own run.yaml is a --config: the same options again (before, generate refused it:
// "unknown key 'tool'"); another tool's run.yaml is refused naming both tools.
TEST(GenerateTool, ItsOwnRunYamlReproducesTheSet) {
  TempDir tmp;
  ToolRun r = RunTool("generate", "--count 2 --seed 5 --density 0.2 --out " + tmp.File("a"), tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunTool("generate", "--config " + tmp.File("a/run.yaml") + " --out " + tmp.File("b"), tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const auto& e : fs::directory_iterator(tmp.File("a"))) {
    const std::string name = e.path().filename().string();
    if (name == "run.yaml" || !e.is_regular_file()) continue;
    EXPECT_EQ(ReadFile(e.path().string()), ReadFile(tmp.File("b/" + name))) << name;
  }
  ExpectBadInput("render",
                 "--config " + tmp.File("a/run.yaml") + " --map maps/test/scenario8.yaml --out " +
                     tmp.File("c"),
                 tmp, tmp.File("c"), {"run.yaml of imaginav-generate, not of imaginav-render"});
}

// An episode recorded by navigate --record turns into an animation and a contact sheet; a rerun
// without --record leaves no record behind; bad input to the replay is one line and exit 2.
TEST(ReplayTool, RecordsAnEpisodeAndReplaysIt) {
  TempDir tmp;
  const std::string out = tmp.File("nav");
  const std::string base =
      "--map maps/test/scenario8.yaml --path p4 --agent dilate --timeout 12 --out " + out;
  ToolRun r = RunTool("navigate", base + " --record", tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"record.yaml", "cycles.csv", "band.csv", "plans.csv", "scans.csv",
                        "imagination.csv", "events.csv", "fused.csv", "fused/00000.png"})
    EXPECT_TRUE(fs::exists(out + "/record/" + f)) << f;
  // From another folder: the record names its map by an absolute path.
  const std::string cmd = "cd " + tmp.path() + " && " + std::string(IMAGINAV_BIN_DIR) +
                          "/imaginav-replay nav --fps 5 --frame-period 1 > /dev/null 2> " +
                          tmp.File("replay.err");
  ASSERT_EQ(std::system(cmd.c_str()), 0) << ReadFile(tmp.File("replay.err"));
  const std::string apng = ReadFile(out + "/replay/replay.png");
  EXPECT_NE(apng.find("acTL"), std::string::npos);  // animated
  EXPECT_NE(apng.find("fdAT"), std::string::npos);
  const cv::Mat sheet = cv::imread(out + "/replay/contact_sheet.png");
  EXPECT_GT(sheet.cols, 600);
  const cv::Mat first = cv::imread(out + "/replay/replay.png");  // the first frame
  EXPECT_EQ(first.cols, 720);
  ExpectBadInput("replay", out + " --fps 0 --out " + tmp.File("r1"), tmp, tmp.File("r1"),
                 {"--fps", "0"});
  ExpectBadInput("replay", tmp.path() + " --out " + tmp.File("r2"), tmp, tmp.File("r2"),
                 {"record.yaml"});
  ExpectBadInput("replay", out + " --map maps/test/scenario6.yaml --out " + tmp.File("r3"), tmp,
                 tmp.File("r3"), {"record.yaml", "map", "scenario8"});
  // A rerun without --record: no record of the earlier run stays.
  r = RunTool("navigate", base, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(out + "/record"));
}

TEST(Tools, HelpExitsZeroWithAnExampleAndNoDefaultOnARequiredOption) {
  TempDir tmp;
  for (const char* t : {"scan", "render", "dataset", "train", "imagine", "eval", "navigate", "plan",
                        "experiment", "compare", "generate", "import", "export", "replay"}) {
    EXPECT_EQ(RunTool(t, "--help", tmp).status, 0) << t;
    const std::string file = tmp.File(std::string(t) + ".help");
    ASSERT_EQ(std::system(
                  (std::string(IMAGINAV_BIN_DIR) + "/imaginav-" + t + " --help > " + file).c_str()),
              0);
    const std::string help = ReadFile(file);
    EXPECT_NE(help.find("Example"), std::string::npos) << t;
    std::istringstream lines(help);
    for (std::string line; std::getline(lines, line);) {
      if (line.find("REQUIRED") == std::string::npos) continue;
      const std::string head = line.substr(0, line.find("REQUIRED"));
      EXPECT_EQ(head.find('='), std::string::npos) << t << ": " << line;  // INT=60 REQUIRED
    }
    EXPECT_EQ(help.find("=nan"), std::string::npos) << t;  // a default in words instead
  }
}

}  // namespace
}  // namespace imaginav
