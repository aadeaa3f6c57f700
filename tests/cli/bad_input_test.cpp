// The bad-input matrix: every tool, run as a subprocess, against broken files, options and
// folders. Each case expects exit status 2, exactly one error line naming the file and the
// field, and nothing written to the output folder. Episode outcomes (an unreachable goal) are
// rows with a reason instead.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cli_util.h"
#include "core/io.h"

namespace imaginav {
namespace {

namespace fs = std::filesystem;
using testing::ExpectBadInput;
using testing::RunTool;
using testing::SourcePath;
using testing::TempDir;

// A small valid map: a 6 m x 6 m room, one table, one path. `extra` is appended at top level;
// `objects` and `paths` replace the defaults when given.
std::string TinyMap(const std::string& extra = "", const std::string& objects = "",
                    const std::string& paths = "") {
  return "name: tiny\nrole: test\ncatalog: " + SourcePath("maps/objects.yaml") +
         "\nbounds: [0, 0, 6, 6]\n"
         "walls: [{box: [-0.1, -0.1, 6.1, 0]}, {box: [-0.1, 6, 6.1, 6.1]},\n"
         "        {box: [-0.1, 0, 0, 6]}, {box: [6, 0, 6.1, 6]}]\n" +
         (objects.empty() ? "objects: [{type: table4, pose: [3, 3, 0]}]\n" : objects) +
         (paths.empty() ? "paths: [{name: p1, start: [0.5, 0.5, 0], goals: [[5.5, 5.5]]}]\n"
                        : paths) +
         extra;
}

struct Files {
  std::string empty, garbage, malformed, unknown_key, wrong_type, non_finite, unknown_type,
      non_simple, outside, start_inside, good, walled_goal, huge_bounds, km_bounds, far_wall;
};

Files MakeFiles(const TempDir& tmp) {
  Files f;
  f.empty = tmp.Write("empty.yaml", "");
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>((i * 37) & 0xff);
  f.garbage = tmp.Write("garbage.yaml", bytes);
  f.malformed = tmp.Write("malformed.yaml", "name: [tiny\nbounds: {0, 0\n");
  f.unknown_key = tmp.Write("unknown_key.yaml", TinyMap("colour: red\n"));
  f.wrong_type =
      tmp.Write("wrong_type.yaml", TinyMap("", "objects: [{type: table4, pose: three}]\n"));
  f.non_finite =
      tmp.Write("non_finite.yaml", TinyMap("", "objects: [{type: table4, pose: [3, .nan, 0]}]\n"));
  f.unknown_type =
      tmp.Write("unknown_type.yaml", TinyMap("", "objects: [{type: sofa9, pose: [3, 3, 0]}]\n"));
  f.non_simple = tmp.Write("non_simple.yaml", TinyMap("", "objects: []\n") + "  # bow tie wall\n");
  {
    std::string m = TinyMap("", "objects: []\n");
    m.replace(m.find("walls: ["), 8, "walls: [{polygon: [[1, 1], [2, 2], [2, 1], [1, 2]]}, ");
    f.non_simple = tmp.Write("non_simple.yaml", m);
  }
  f.outside =
      tmp.Write("outside.yaml", TinyMap("", "objects: [{type: table4, pose: [5.9, 3, 0]}]\n"));
  f.start_inside =
      tmp.Write("start_inside.yaml",
                TinyMap("", "", "paths: [{name: p1, start: [3, 3, 0], goals: [[5.5, 5.5]]}]\n"));
  f.good = tmp.Write("good.yaml", TinyMap());
  // Geometry that would need grids of gigabytes (or overflow them): bounds of 1e10 m and of
  // 1 km, and a wall 1 km outside a 6 m room.
  const auto with_bounds = [&](const std::string& name, const std::string& bounds) {
    std::string m = TinyMap();
    m.replace(m.find("bounds: [0, 0, 6, 6]"), 20, "bounds: " + bounds);
    return tmp.Write(name, m);
  };
  f.huge_bounds = with_bounds("huge_bounds.yaml", "[0, 0, 1e10, 1e10]");
  f.km_bounds = with_bounds("km_bounds.yaml", "[0, 0, 1000, 1000]");
  {
    std::string m = TinyMap();
    m.replace(m.find("walls: ["), 8, "walls: [{box: [1000, 1000, 1001, 1001]}, ");
    f.far_wall = tmp.Write("far_wall.yaml", m);
  }
  // The goal sits in a closed box of walls: reachable by nobody.
  {
    std::string m = TinyMap("", "objects: []\n");
    m.replace(m.find("walls: ["), 8,
              "walls: [{box: [4.8, 4.8, 6, 4.9]}, {box: [4.8, 4.8, 4.9, 6]}, ");
    f.walled_goal = tmp.Write("walled_goal.yaml", m);
  }
  return f;
}

struct Case {
  std::string name;  // map file case
  std::string file;  // the file given
  std::vector<std::string> fragments;
};

// Every map-reading tool against every broken map.
TEST(BadInputMatrix, MapFiles) {
  TempDir tmp;
  const Files f = MakeFiles(tmp);
  const std::vector<Case> cases = {
      {"missing file", tmp.File("nowhere.yaml"), {"nowhere.yaml"}},
      {"empty file", f.empty, {"empty.yaml"}},
      {"binary garbage", f.garbage, {"garbage.yaml"}},
      {"malformed YAML", f.malformed, {"malformed.yaml", "line"}},
      {"unknown key", f.unknown_key, {"unknown_key.yaml", "colour"}},
      {"wrong type", f.wrong_type, {"wrong_type.yaml", "objects[0].pose"}},
      {"non-finite number", f.non_finite, {"non_finite.yaml", "objects[0].pose"}},
      {"unknown object type", f.unknown_type, {"unknown_type.yaml", "sofa9"}},
      {"non-simple polygon", f.non_simple, {"non_simple.yaml", "walls[0]", "not simple"}},
      {"object outside bounds", f.outside, {"outside.yaml", "objects[0]", "outside"}},
      {"start inside an obstacle", f.start_inside, {"start_inside.yaml", "paths[0].start"}},
      {"bounds of 1e10 m", f.huge_bounds, {"huge_bounds.yaml", "bounds", "1000 m of the origin"}},
      {"bounds of 1 km", f.km_bounds, {"km_bounds.yaml", "bounds", "more than the limit"}},
      {"a wall 1 km away", f.far_wall, {"far_wall.yaml", "walls[0]", "outside the bounds"}},
  };
  const std::string out = tmp.File("out");
  int n = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ExpectBadInput("render", "--map " + c.file + " --out " + out, tmp, out, c.fragments);
    ExpectBadInput("scan", "--map " + c.file + " --pose 1,1,0 --out " + out, tmp, out, c.fragments);
    ExpectBadInput("navigate", "--map " + c.file + " --path p1 --out " + out, tmp, out,
                   c.fragments);
    ExpectBadInput("plan", "--map " + c.file + " --start 1,1 --goal 5,5 --out " + out, tmp, out,
                   c.fragments);
    ExpectBadInput("dataset", "--maps " + c.file + " --samples 2 --out " + out, tmp, out,
                   c.fragments);
    n += 5;
  }
  EXPECT_EQ(n, 70);
}

// One pose and goal validator (world::Map::CheckRobotPose, CheckGoal) for every tool: a start
// 0.2 m from a wall is valid for the default robot (radius 0.105 m) and invalid for a 0.3 m
// one in navigate, scan, plan and an experiment alike (before, navigate ran it into a collision
// row while scan refused it); a goal on a table top is refused by plan as by the map loader.
TEST(BadInputMatrix, OneValidatorForStartsAndGoals) {
  TempDir tmp;
  const std::string map =
      tmp.Write("near_wall.yaml",
                TinyMap("", "", "paths: [{name: p1, start: [0.2, 3, 0], goals: [[5, 5]]}]\n"));
  const std::string out = tmp.File("out");
  ExpectBadInput("navigate", "--map " + map + " --path p1 --robot-radius 0.3 --out " + out, tmp,
                 out, {"near_wall.yaml", "paths[p1].start", "overlaps wall"});
  ExpectBadInput("scan", "--map " + map + " --pose 0.2,3,0 --robot-radius 0.3 --out " + out, tmp,
                 out, {"near_wall.yaml", "--pose", "overlaps wall"});
  ExpectBadInput(
      "plan",
      "--map " + map + " --start 0.2,3 --goal 5,5 --costmap-inscribed-radius 0.3 --out " + out, tmp,
      out, {"near_wall.yaml", "--start", "overlaps wall"});
  const std::string exp =
      tmp.Write("exp.yaml", "maps: [" + map +
                                "]\npaths: all\nagents: [none]\nepisode: {robot: {radius: 0.3}}\n");
  ExpectBadInput("experiment", "-e " + exp + " --out " + out, tmp, out,
                 {"near_wall.yaml", "paths[p1].start", "overlaps wall"});
  // The default robot fits: the same start is valid everywhere.
  EXPECT_EQ(RunTool("scan", "--map " + map + " --pose 0.2,3,0 --out " + out, tmp).status, 0);
  // A goal on the table top: refused by plan as the loader refuses it in a map's paths.
  ExpectBadInput("plan", "--map " + map + " --start 1,1 --goal 3,3 --out " + tmp.File("o2"), tmp,
                 tmp.File("o2"), {"--goal", "inside the top of object 0"});
  const std::string top_goal = tmp.Write(
      "top_goal.yaml", TinyMap("", "", "paths: [{name: p1, start: [1, 1, 0], goals: [[3, 3]]}]\n"));
  ExpectBadInput("navigate", "--map " + top_goal + " --path p1 --out " + tmp.File("o3"), tmp,
                 tmp.File("o3"), {"paths[0].goals[0]", "inside the top of object 0"});
}

// Bounds on everything a user can ask for: physical values, timeouts, dataset size and jobs.
TEST(BadInputMatrix, ImplausibleValuesAndRunawayRequestsAreRefused) {
  TempDir tmp;
  const Files f = MakeFiles(tmp);
  const std::string out = tmp.File("out");
  const std::string nav = "--map " + f.good + " --path p1 --out " + out + " ";
  ExpectBadInput("navigate", nav + "--robot-radius 1e6", tmp, out, {"radius", "1000000"});
  ExpectBadInput("navigate", nav + "--goal-tolerance 1e6", tmp, out, {"goal_tolerance"});
  ExpectBadInput("navigate", nav + "--robot-v-max 1e-9", tmp, out, {"v_max"});
  for (const char* t : {"--timeout", "--no-path-timeout", "--progress-timeout", "--stall-timeout"})
    ExpectBadInput("navigate", nav + t + " 1e12", tmp, out, {"timeout"});
  // 10 M samples would need hundreds of GB held in memory: refused before any work.
  ExpectBadInput("dataset", "--maps " + f.good + " --samples 10000000 --out " + out, tmp, out,
                 {"--samples", "GB"});
  // --jobs beyond the cores is capped with a warning, not obeyed.
  const std::string exp =
      tmp.Write("exp.yaml", "maps: [" + f.good + "]\npaths: all\nagents: [none]\n");
  const testing::ToolRun jobs =
      RunTool("experiment", "-e " + exp + " --out " + out + " -j 1024", tmp);
  EXPECT_EQ(jobs.status, 0) << jobs.err;
  EXPECT_NE(jobs.err.find("--jobs 1024 capped"), std::string::npos) << jobs.err;
}

// A full disk while imaginav-dataset writes: nothing is left behind (before, run.yaml was).
TEST(BadInputMatrix, AFullDiskDuringDatasetLeavesNothing) {
  TempDir tmp;
  const std::string disk = tmp.File("disk");
  fs::create_directories(disk);
  const std::string mount = "mount -t tmpfs -o size=64k tmpfs " + disk + " 2> /dev/null";
  if (geteuid() != 0 || std::system(mount.c_str()) != 0)
    GTEST_SKIP() << "needs root to mount a small tmpfs";
  const Files f = MakeFiles(tmp);
  const testing::ToolRun r =
      RunTool("dataset", "--maps " + f.good + " --samples 40 --out " + disk + "/out", tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(testing::Lines(r.err), 1) << r.err;
  size_t left = 0;
  for (const auto& e : fs::recursive_directory_iterator(disk)) left += e.is_regular_file();
  EXPECT_EQ(left, 0u) << "files left on the full disk";
  std::system(("umount " + disk).c_str());
}

// --config files are strict like experiment files, and unknown names get a suggestion.
TEST(BadInputMatrix, ConfigFilesAreStrictAndNamesGetSuggestions) {
  TempDir tmp;
  const Files f = MakeFiles(tmp);
  const std::string out = tmp.File("out");
  const std::string nav = "--map " + f.good + " --path p1 --out " + out + " ";
  const std::string typo = tmp.Write("typo.yaml", "timout: 100\n");
  ExpectBadInput("navigate", nav + "--config " + typo, tmp, out,
                 {"typo.yaml", "unknown key 'timout'", "did you mean 'timeout'", "goal-tolerance"});
  const std::string twice = tmp.Write("twice.yaml", "timeout: 100\ntimeout: 200\n");
  ExpectBadInput("navigate", nav + "--config " + twice, tmp, out, {"twice.yaml", "timeout"});
  const std::string bomb = tmp.Write("bomb.yaml", "seed: [1, 2\n");
  ExpectBadInput("navigate", nav + "--config " + bomb, tmp, out, {"bomb.yaml"});
  // A FIFO or a device as --config would block or never end; a huge file is no option list; a
  // huge value is shown cut, on one line.
  const std::string fifo = tmp.File("fifo.yaml");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  ExpectBadInput("navigate", nav + "--config " + fifo, tmp, out, {"fifo.yaml", "regular file"});
  ExpectBadInput("navigate", nav + "--config /dev/zero", tmp, out, {"/dev/zero", "regular file"});
  const std::string big =
      tmp.Write("big.yaml", "timeout: 3\n# " + std::string(2 << 20, 'x') + "\n");
  ExpectBadInput("navigate", nav + "--config " + big, tmp, out, {"big.yaml", "1 MiB"});
  const std::string long_value =
      tmp.Write("long.yaml", "postprocess: \"" + std::string(5 << 20, 'y') + "\"\n");
  const testing::ToolRun lr = RunTool("navigate", nav + "--config " + long_value, tmp);
  EXPECT_EQ(lr.status, 2) << lr.err.substr(0, 300);
  EXPECT_LT(lr.err.size(), 1000u) << lr.err.substr(0, 300);
  // A count that means nothing, an empty --out, a model listed twice.
  ExpectBadInput("navigate", "--map " + f.good + " --path p1 --out ''", tmp, out,
                 {"--out", "names no folder"});
  ExpectBadInput(
      "eval",
      "--models models/unet60.pt models/unet60.pt --maps " + f.good + " --samples 2 --out " + out,
      tmp, out, {"--models", "unet60 twice"});
  ExpectBadInput("experiment", "-e experiments/quick.yaml --max-episodes -5 --out " + out, tmp, out,
                 {"--max-episodes", "-5"});
  // Seeds out of range are refused like an experiment's, not saturated.
  ExpectBadInput("navigate", nav + "--seed -1", tmp, out, {"--seed", "non-negative"});
  ExpectBadInput("navigate", nav + "--seed 99999999999999999999", tmp, out,
                 {"--seed", "at most 9223372036854775807"});
  ExpectBadInput("generate", "--seed 1.5 --count 1 --out " + out, tmp, out, {"--seed"});
  ExpectBadInput("navigate", nav + "--agnet oracle", tmp, out,
                 {"--agnet", "did you mean '--agent'"});
  // The mistyped flag is named even when a required flag is missing (it was "--map is
  // required", the typo unmentioned), for subcommands too.
  ExpectBadInput("render", "--mapp maps/test/scenario8.yaml --out " + out, tmp, out,
                 {"unknown flag --mapp", "did you mean '--map'"});
  ExpectBadInput("import", "map-server x.yaml --outt " + out, tmp, out,
                 {"unknown flag --outt", "did you mean '--out'"});
  ExpectBadInput("navigate", nav + "--agent unet60xt", tmp, out,
                 {"unet60xt", "did you mean 'unet60ext'"});
  // An angle in degrees by mistake: accepted, with a warning naming radians (into a folder of
  // its own: the navigate run below would refuse a folder of imaginav-scan).
  const testing::ToolRun degrees =
      RunTool("scan", "--map " + f.good + " --pose 1,1,90 --out " + tmp.File("scan"), tmp);
  EXPECT_EQ(degrees.status, 0) << degrees.err;
  EXPECT_NE(degrees.err.find("radians"), std::string::npos) << degrees.err;
  // A valid file is read, and flags override it.
  const std::string good = tmp.Write("good_config.yaml", "timeout: 3\n");
  EXPECT_EQ(RunTool("navigate", nav + "--config " + good, tmp).status, 0);
  EXPECT_NE(ReadFile(out + "/episode.csv").find(",timeout,"), std::string::npos);
}

// Exit codes: 0 equal, 3 differences found, 2 bad input; 1 is reserved for internal errors.
TEST(BadInputMatrix, CompareExitCodesTellDifferencesFromErrors) {
  TempDir tmp;
  tmp.Write("a/t.csv", "x\n1.5\n");
  tmp.Write("b/t.csv", "x\n2.5\n");
  const std::string a = tmp.File("a"), b = tmp.File("b");
  EXPECT_EQ(RunTool("compare", a + " " + a, tmp).status, 0);
  EXPECT_EQ(RunTool("compare", a + " " + b, tmp).status, 3);
  ExpectBadInput("compare", a + " " + tmp.File("nowhere"), tmp, tmp.File("x"), {"nowhere"});
}

TEST(BadInputMatrix, OptionsAndOutputs) {
  TempDir tmp;
  const Files f = MakeFiles(tmp);
  const std::string out = tmp.File("out");
  const std::string map = " --map " + f.good;
  // Non-finite and out-of-range options, named by their field.
  ExpectBadInput("scan", map + " --pose 1,nan,0 --out " + out, tmp, out, {"--pose"});
  ExpectBadInput("scan", map + " --pose 1,1,0 --laser-noise-sigma -1 --out " + out, tmp, out,
                 {"noise"});
  ExpectBadInput("navigate", map + " --path p1 --timeout inf --out " + out, tmp, out, {"timeout"});
  ExpectBadInput("navigate", map + " --path p1 --scan-rate 0 --out " + out, tmp, out,
                 {"scan_rate"});
  ExpectBadInput("navigate", map + " --path p2 --out " + out, tmp, out, {"--path", "p2"});
  ExpectBadInput("navigate", map + " --path p1 --agent teleport --out " + out, tmp, out,
                 {"--agent", "teleport"});
  ExpectBadInput("plan", map + " --start 0.05,3 --goal 5,5 --out " + out, tmp, out,
                 {"--start", "overlaps wall"});
  ExpectBadInput("plan", " --map " + f.walled_goal + " --start 1,1 --goal 5.5,5.5 --out " + out,
                 tmp, out, {"--goal", "unreachable"});
  // A dangling symbolic link as --out: refused before the episode runs, in one line.
  const std::string link = tmp.File("dangling");
  fs::create_symlink(tmp.File("nowhere/at/all"), link);
  ExpectBadInput("navigate", map + " --path p1 --out " + link, tmp, link, {"dangling"});
  ExpectBadInput("experiment", "-e experiments/quick.yaml --out " + link, tmp, link, {"dangling"});
  // Unwritable output: a folder below a regular file.
  const std::string file = tmp.Write("a_file", "x");
  ExpectBadInput("render", map + " --out " + file + "/out", tmp, file + "/out", {"a_file"});
  ExpectBadInput("navigate", map + " --path p1 --out " + file + "/out", tmp, file + "/out",
                 {"a_file"});
  ExpectBadInput("plan", map + " --start 1,1 --goal 5,5 --out " + file + "/out", tmp, file + "/out",
                 {"a_file"});
  // Malformed --config files.
  ExpectBadInput("render", map + " --config " + f.malformed + " --out " + out, tmp, out,
                 {"malformed.yaml"});
}

// The ROS-facing inputs: a bag where none can be written, a recorded scan that is not one, and a
// single scan for a model that sees a memory.
TEST(BadInputMatrix, BagsAndRecordedScans) {
  TempDir tmp;
  const Files f = MakeFiles(tmp);
  const std::string out = tmp.File("out");
  const std::string map = " --map " + f.good;
  ExpectBadInput("navigate", map + " --path p1 --out " + out + " --bag " + tmp.File("no/dir/e.bag"),
                 tmp, out, {"--bag", "folder does not exist"});
  ExpectBadInput("navigate", map + " --path p1 --out " + out + " --bag " + f.good, tmp, out,
                 {"--bag", "own input"});
  const std::string s8 = testing::SourcePath("maps/test/scenario8.yaml");
  const std::string imagine = " --map " + s8 + " --pose 14.9789,12.711,0 --out " + out;
  const std::string scan =
      tmp.Write("scan.yaml",
                "angle_min: 0.0\nangle_increment: 0.1\nrange_min: 0.1\nrange_max: 3.5\n"
                "ranges: [1.0, inf, 2.0]\nintensities: [1.0, 0.0, 7.0]\n");
  const std::string model = testing::SourcePath("models/unet60ext.pt");
  ExpectBadInput("imagine", " --model " + model + imagine + " --scan " + scan, tmp, out,
                 {"scan.yaml", "intensities[2]", "class code"});
  const std::string no_ranges = tmp.Write("no_ranges.yaml",
                                          "angle_min: 0.0\nangle_increment: 0.1\n"
                                          "range_min: 0.1\nrange_max: 3.5\n");
  ExpectBadInput("imagine", " --model " + model + imagine + " --scan " + no_ranges, tmp, out,
                 {"no_ranges.yaml", "ranges"});
  ExpectBadInput(
      "imagine",
      " --model " + testing::SourcePath("models/mem60ext.pt") + imagine + " --scan " + scan, tmp,
      out, {"--scan", "mem60ext", "memory"});
}

// The PyTorch interchange without Python: a model exported and imported back runs; what is no
// state dict, no model or no .pt is refused in one line, and nothing is written.
TEST(BadInputMatrix, ModelExportAndImport) {
  TempDir tmp;
  const std::string model = testing::SourcePath("models/unet60.pt");
  const std::string out = tmp.File("exported");
  const testing::ToolRun e =
      testing::RunTool("model", "export --to pytorch " + model + " " + out, tmp);
  ASSERT_EQ(e.status, 0) << e.err;
  const std::string back = tmp.File("models/back.pt");
  const std::string meta = out + "/meta.yaml";
  const testing::ToolRun i = testing::RunTool(
      "model", "import --from pytorch " + out + "/state_dict.pt --meta " + meta + " --out " + back,
      tmp);
  ASSERT_EQ(i.status, 0) << i.err;
  EXPECT_TRUE(fs::exists(tmp.File("models/back.yaml")));
  const std::string not_dict = tmp.Write("not_a_dict.pt", "PK\x03\x04 this is no archive");
  const std::string target = tmp.File("models2/x.pt");
  ExpectBadInput("model",
                 "import --from pytorch " + not_dict + " --meta " + meta + " --out " + target, tmp,
                 tmp.File("models2"), {"not_a_dict.pt", "dict of tensors"});
  ExpectBadInput("model",
                 "import --from pytorch " + out + "/state_dict.pt --meta " + meta + " --out " +
                     tmp.File("models2/x.bin"),
                 tmp, tmp.File("models2"), {"--out", "must end in .pt"});
  ExpectBadInput("model",
                 "import --from onnx " + out + "/state_dict.pt --meta " + meta + " --out " + target,
                 tmp, tmp.File("models2"), {"--from", "onnx"});
  ExpectBadInput("model", "export --to pytorch " + tmp.File("none.pt") + " " + tmp.File("o2"), tmp,
                 tmp.File("o2"), {"none.pt"});
}

TEST(BadInputMatrix, ModelsAndDatasets) {
  TempDir tmp;
  const Files f = MakeFiles(tmp);
  const std::string out = tmp.File("out");
  // A truncated model beside its real metadata.
  const std::string models = tmp.File("models");
  fs::create_directories(models);
  const std::string weights = ReadFile(SourcePath("models/unet60.pt"));
  WriteFileAtomic(models + "/unet60.pt", weights.substr(0, weights.size() / 3));
  fs::copy_file(SourcePath("models/unet60.yaml"), models + "/unet60.yaml");
  // Metadata that does not match the weights: another width of the network.
  WriteFileAtomic(models + "/unet60ext.pt", ReadFile(SourcePath("models/unet60ext.pt")));
  std::string meta = ReadFile(SourcePath("models/unet60ext.yaml"));
  const size_t base = meta.find("base: ");
  ASSERT_NE(base, std::string::npos);
  meta.replace(base, meta.find('\n', base) - base, "base: 16");
  WriteFileAtomic(models + "/unet60ext.yaml", meta);
  for (const char* name : {"unet60", "unet60ext"}) {
    SCOPED_TRACE(name);
    const std::string model = models + "/" + name + ".pt";
    ExpectBadInput("imagine",
                   "--model " + model + " --map " + f.good + " --pose 1,1,0 --out " + out, tmp, out,
                   {model});
    ExpectBadInput(
        "navigate",
        "--map " + f.good + " --path p1 --agent " + name + " --models " + models + " --out " + out,
        tmp, out, {model});
    ExpectBadInput("eval", "--models " + model + " --maps " + f.good + " --samples 2 --out " + out,
                   tmp, out, {model});
  }
  // A dataset with the wrong magic, and one cut short.
  const std::string data = tmp.File("data");
  fs::create_directories(data);
  WriteFileAtomic(data + "/dataset.bin", "NOTADATASET-------------------------------------");
  ExpectBadInput("train", "--data " + data + " --size 60 --truth normal --out " + out + "/m.pt",
                 tmp, out, {"dataset.bin", "magic"});
  const std::string data2 = tmp.File("data2");
  ASSERT_EQ(RunTool("dataset", "--maps " + f.good + " --samples 3 --out " + data2, tmp).status, 0);
  const std::string bin = ReadFile(data2 + "/dataset.bin");
  WriteFileAtomic(data2 + "/dataset.bin", bin.substr(0, bin.size() - 100));
  ExpectBadInput("train", "--data " + data2 + " --size 60 --truth normal --out " + out + "/m.pt",
                 tmp, out, {"dataset.bin"});
}

TEST(BadInputMatrix, ExperimentsAndComparisons) {
  TempDir tmp;
  const Files f = MakeFiles(tmp);
  const std::string out = tmp.File("out");
  const std::string head = "maps: [" + f.good + "]\n";
  const std::string tail = "agents: [none]\nmodels: " + SourcePath("models") + "\n";
  struct ExpCase {
    std::string body;
    std::vector<std::string> fragments;
  };
  const std::vector<ExpCase> cases = {
      {head + "paths: all\n" + tail + "speed: 3\n", {"speed", "unknown key"}},
      {"maps: [" + tmp.File("nowhere.yaml") + "]\npaths: all\n" + tail, {"maps[0]"}},
      {head + "paths: all\nagents: [none, robot]\n", {"agents[1]", "robot"}},
      {head + "paths: {tiny: []}\n" + tail, {"paths", "no path"}},
      {head + "paths: all\nagents: [unet60]\nmodels: " + tmp.File("none") + "\n",
       {"agents[0]", "unet60.pt"}},
      {head + "paths: all\n" + tail + "episode: {timeout: .inf}\n", {"timeout"}},
      {"[1, 2", {"line"}},
  };
  int i = 0;
  for (const auto& c : cases) {
    const std::string file = tmp.Write("exp" + std::to_string(i++) + ".yaml", c.body);
    std::vector<std::string> fr = c.fragments;
    fr.push_back(fs::path(file).filename().string());
    ExpectBadInput("experiment", "-e " + file + " --out " + out, tmp, out, fr);
  }
  const std::string good = tmp.Write("good_exp.yaml", head + "paths: all\n" + tail);
  const std::string file = tmp.Write("a_file", "x");
  ExpectBadInput("experiment", "-e " + good + " --out " + file + "/out", tmp, file + "/out",
                 {"a_file"});
  // Shards: K/N with 0 <= K < N; a report needs finished episodes.
  for (const char* shard : {"0/0", "5/4", "x", "4/4", "-1/3", "1/", "2/1x"})
    ExpectBadInput("experiment", "-e " + good + " --out " + out + " --shard " + shard, tmp, out,
                   {"--shard", shard});
  fs::create_directories(out);
  ExpectBadInput("experiment", "-e " + good + " --out " + out + " --report-only", tmp, out,
                 {"--report-only", "nothing to report"});
  ExpectBadInput("experiment", "-e " + good + " --out " + out + " --report-only --shard 1/2", tmp,
                 out, {"--report-only"});
  ExpectBadInput("compare", tmp.File("nowhere") + " " + tmp.path(), tmp, out, {"nowhere"});
  const std::string tol = tmp.Write("tol.yaml", "numbers: {abs: -3}\n");
  ExpectBadInput("compare", tmp.path() + " " + tmp.path() + " --tol " + tol, tmp, out,
                 {"tol.yaml", "numbers.abs"});
}

// An unreachable goal is an outcome, not an error: the episode is a row with its reason.
TEST(BadInputMatrix, UnreachableGoalIsARow) {
  TempDir tmp;
  const Files f = MakeFiles(tmp);
  const std::string out = tmp.File("out");
  const testing::ToolRun r = RunTool(
      "navigate", "--map " + f.walled_goal + " --path p1 --no-path-timeout 2 --out " + out, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable t = ParseCsv(ReadFile(out + "/episode.csv"), "episode.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][static_cast<size_t>(t.Column("reason"))], "no_path");
  EXPECT_EQ(t.rows[0][static_cast<size_t>(t.Column("success"))], "0");
}

}  // namespace
}  // namespace imaginav

namespace imaginav::testing {
namespace {

// No tool writes over what it reads: render, export and import refuse an --out that would
// replace their input map (exit 2, one line naming it), and the input stays as it was.
TEST(BadInputMatrix, NoToolWritesOverItsOwnInput) {
  TempDir tmp;
  namespace fs = std::filesystem;
  fs::create_directories(tmp.File("room"));
  fs::copy_file(SourcePath("maps/objects.yaml"), tmp.File("objects.yaml"));
  fs::copy_file(SourcePath("maps/test/scenario7.yaml"), tmp.File("room/map.yaml"));
  const std::string map = tmp.File("room/map.yaml"), before = ReadFile(map);
  for (const std::string& run :
       {std::string("render --map ") + map + " --out " + tmp.File("room"),
        std::string("export flatland ") + map + " --out " + tmp.File("room")}) {
    const std::string tool = run.substr(0, run.find(' '));
    const ToolRun r = RunTool(tool, run.substr(run.find(' ') + 1), tmp);
    EXPECT_EQ(r.status, 2) << run << "\n" << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("own input " + map), std::string::npos) << r.err;
    EXPECT_EQ(ReadFile(map), before) << run;
  }
  // A map_server map imported onto its own YAML.
  ASSERT_EQ(RunTool("render", "--map " + map + " --out " + tmp.File("ms"), tmp).status, 0);
  const std::string ms = tmp.File("ms/map.yaml"), ms_before = ReadFile(ms);
  const ToolRun r = RunTool("import", "map-server " + ms + " --out " + ms, tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("own input"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(ms), ms_before);
  // Elsewhere, the same runs work.
  EXPECT_EQ(RunTool("render", "--map " + map + " --out " + tmp.File("r2"), tmp).status, 0);
}

// `text` with the line that starts with `key` (after spaces) replaced by `line`.
std::string WithLine(std::string text, const std::string& key, const std::string& line) {
  const size_t at = text.find(key);
  if (at == std::string::npos) return text;
  return text.replace(at, text.find('\n', at) - at, line);
}

// `text` with every `from` replaced by `to`.
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// Names follow one rule at every reader (world/map.h): before, `--name ../evil`, path names with
// spaces and catalog types named `../../X` or with a newline passed import, render and export,
// and failed only in an experiment (or wrote outside --out); Flatland model ids over 250 and
// duplicate ids were taken or renumbered silently.
TEST(BadInputMatrix, NamesFollowOneRuleAtEveryReader) {
  TempDir tmp;
  namespace fs = std::filesystem;
  ASSERT_EQ(RunTool("render", "--map maps/test/scenario7.yaml --out " + tmp.File("ms"), tmp).status,
            0);
  const std::string ms = tmp.File("ms/map.yaml");
  ExpectBadInput("import", "map-server " + ms + " --name ../evil --out " + tmp.File("i/a.yaml"),
                 tmp, tmp.File("i"), {"--name", "../evil", "letters, digits"});
  ExpectBadInput("import", "map-server " + ms + " --out '" + tmp.File("j/two words.yaml") + "'",
                 tmp, tmp.File("j"), {"--out", "two words"});
  // A path name with a space, in a map file: every tool that reads the map refuses it.
  std::string text = ReadFile(SourcePath("maps/test/scenario7.yaml"));
  const size_t at = text.find("name: p1");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 8, "name: 'p 1'");
  text = WithLine(text, "catalog: ", "catalog: " + SourcePath("maps/objects.yaml"));
  const std::string spaced = tmp.Write("spaced.yaml", text);
  ExpectBadInput("render", "--map " + spaced + " --out " + tmp.File("r"), tmp, tmp.File("r"),
                 {"spaced.yaml", "name", "path name"});
  ExpectBadInput("export", "flatland " + spaced + " --out " + tmp.File("e"), tmp, tmp.File("e"),
                 {"spaced.yaml", "path name"});
  // A catalog type named to climb out of the export folder, one with a newline.
  std::string catalog = ReadFile(SourcePath("maps/objects.yaml"));
  for (const std::string& bad : {std::string("\"../../../../X\""), std::string("\"a\\nb\"")}) {
    std::string c = catalog;
    const size_t t1 = c.find("\ntable1:");
    ASSERT_NE(t1, std::string::npos);
    c.replace(t1, 8, "\n" + bad + ":");
    tmp.Write("cat/objects.yaml", c);
    std::string m = ReadFile(SourcePath("maps/test/scenario7.yaml"));
    m = WithLine(m, "catalog: ", "catalog: objects.yaml");
    const std::string map = tmp.Write("cat/map.yaml", m);
    ExpectBadInput("export", "flatland " + map + " --out " + tmp.File("x"), tmp, tmp.File("x"),
                   {"objects.yaml", "type name"});
  }
  EXPECT_FALSE(fs::exists(tmp.File("X")));
  // Flatland model files: an id over 250, and two files with one id.
  ASSERT_EQ(
      RunTool("export", "flatland maps/test/scenario7.yaml --out " + tmp.File("fl"), tmp).status,
      0);
  std::string world = ReadFile(tmp.File("fl/map.world.yaml"));
  const size_t placed = world.find("models/");  // the first model the world places
  ASSERT_NE(placed, std::string::npos);
  const std::string first = world.substr(placed + 7, world.find('"', placed) - placed - 7);
  const std::string type = first.substr(first.find('_') + 1);
  fs::copy_file(tmp.File("fl/models/" + first), tmp.File("fl/models/300_" + type));
  const std::string with_300 = Replaced(world, "models/" + first, "models/300_" + type);
  tmp.Write("fl/w300.world.yaml", with_300);
  ExpectBadInput("import",
                 "flatland " + tmp.File("fl/w300.world.yaml") + " --out " + tmp.File("o1/m.yaml"),
                 tmp, tmp.File("o1"), {"300_", "[1, 250]"});
  // The same id under another type name, for one of the world's objects.
  const std::string id = first.substr(0, first.find('_'));
  fs::copy_file(tmp.File("fl/models/" + first), tmp.File("fl/models/" + id + "_zother.model.yaml"));
  const size_t use = world.find("models/" + first);
  ASSERT_NE(use, std::string::npos);
  world.replace(use, 7 + first.size(), "models/" + id + "_zother.model.yaml");
  tmp.Write("fl/dup.world.yaml", world);
  ExpectBadInput("import",
                 "flatland " + tmp.File("fl/dup.world.yaml") + " --out " + tmp.File("o2/m.yaml"),
                 tmp, tmp.File("o2"), {"dup.world.yaml", "type id " + id});
}

// Tools that write a set (generate, export, import) hold their folder while they write, and
// replace only what their last run wrote. Before, two generate runs both exited 0 with one set
// left, --force deleted whatever a hand-edited manifest.csv named, and a second export left the
// first's model files (two with one id) beside its own.
TEST(BadInputMatrix, SetWritersHoldTheirFolderAndReplaceOnlyWhatTheyWrote) {
  TempDir tmp;
  namespace fs = std::filesystem;
  const std::string gen = tmp.File("gen");
  ToolRun r = RunTool("generate", "--count 3 --seed 4 --out " + gen, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  {  // Another writer holds the folder: refused, nothing changed.
    const int fd = ::open((gen + "/.imaginav-written").c_str(), O_RDWR);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX), 0);
    const std::string before = ReadFile(gen + "/manifest.csv");
    r = RunTool("generate", "--count 2 --seed 5 --force --out " + gen, tmp);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("another imaginav tool is writing into this folder"), std::string::npos)
        << r.err;
    EXPECT_EQ(ReadFile(gen + "/manifest.csv"), before);
    r = RunTool("export", "flatland maps/test/scenario7.yaml --out " + gen, tmp);
    EXPECT_EQ(r.status, 2) << r.err;
    ::close(fd);
  }
  // A user's note named in manifest.csv survives --force; the earlier set's third map goes.
  tmp.Write("gen/notes.txt", "mine\n");
  std::string manifest = ReadFile(gen + "/manifest.csv");
  const std::string header = manifest.substr(0, manifest.find('\n'));
  std::string row = manifest.substr(manifest.find('\n') + 1);
  row = row.substr(0, row.find('\n'));
  const std::string first_map = row.substr(0, row.find(','));
  ASSERT_EQ(header.substr(0, 4), "file");
  manifest += "notes.txt" + row.substr(row.find(',')) + "\n";
  tmp.Write("gen/manifest.csv", manifest);
  std::vector<std::string> earlier;
  for (const auto& e : fs::directory_iterator(gen))
    if (e.path().extension() == ".yaml" && e.path().filename() != "run.yaml")
      earlier.push_back(e.path().filename().string());
  ASSERT_EQ(earlier.size(), 3u);
  r = RunTool("generate", "--count 2 --seed 5 --force --out " + gen, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadFile(gen + "/notes.txt"), "mine\n");
  size_t maps = 0;
  for (const auto& e : fs::directory_iterator(gen))
    maps += e.path().extension() == ".yaml" && e.path().filename() != "run.yaml";
  EXPECT_EQ(maps, 2u);
  // Two exports into one folder: the second's files only, each model id once.
  const std::string fl = tmp.File("fl");
  ASSERT_EQ(RunTool("export", "flatland maps/test/scenario8.yaml --out " + fl, tmp).status, 0);
  const std::string one_type = tmp.Write("one/objects.yaml", [] {
    const std::string cat = ReadFile(SourcePath("maps/objects.yaml"));
    return cat.substr(0, cat.find("\ntable2:")) + "\n";
  }());
  std::string small = ReadFile(SourcePath("maps/test/scenario8.yaml"));
  small = WithLine(small, "catalog: ", "catalog: objects.yaml");
  small =
      small.substr(0, small.find("\nobjects:")) + "\n" + small.substr(small.find("\npaths:") + 1);
  const std::string small_map = tmp.Write("one/small.yaml", small);
  (void)one_type;
  r = RunTool("export", "flatland " + small_map + " --out " + fl, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> models;
  for (const auto& e : fs::directory_iterator(fl + "/models"))
    models.push_back(e.path().filename().string());
  ASSERT_EQ(models.size(), 1u);
  EXPECT_EQ(models[0], "1_table1.model.yaml");
  (void)first_map;
}

// A map written through a symlinked folder (import, generate) names its catalog so that it loads
// by the link's path and by the real one (before, the catalog path was worked out from the link's
// path, and a load through the real folder, one level deeper, did not find it).
TEST(BadInputMatrix, MapsWrittenThroughASymlinkedFolderLoadByEitherPath) {
  TempDir tmp;
  namespace fs = std::filesystem;
  fs::create_directories(tmp.File("real/deeper"));
  fs::create_directory_symlink(tmp.File("real/deeper"), tmp.File("link"));
  ASSERT_EQ(RunTool("render", "--map maps/test/scenario7.yaml --out " + tmp.File("ms"), tmp).status,
            0);
  ToolRun r = RunTool(
      "import",
      "map-server " + tmp.File("ms/map.yaml") + " --out " + tmp.File("link/imported.yaml"), tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunTool("generate", "--count 1 --seed 3 --out " + tmp.File("link/gen"), tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  std::string generated;
  for (const auto& e : fs::directory_iterator(tmp.File("real/deeper/gen")))
    if (e.path().extension() == ".yaml" && e.path().filename() != "run.yaml")
      generated = e.path().filename().string();
  ASSERT_FALSE(generated.empty());
  for (const std::string& map :
       {tmp.File("link/imported.yaml"), tmp.File("real/deeper/imported.yaml"),
        tmp.File("link/gen/" + generated), tmp.File("real/deeper/gen/" + generated)}) {
    r = RunTool("render", "--map " + map + " --out " + tmp.File("out"), tmp);
    EXPECT_EQ(r.status, 0) << map << "\n" << r.err;
  }
}

}  // namespace
}  // namespace imaginav::testing
