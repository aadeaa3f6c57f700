// The bad-input matrix: every tool, run as a subprocess, against broken files, options and
// folders. Each case expects exit status 2, exactly one error line naming the file and the
// field, and nothing written to the output folder. Episode outcomes (an unreachable goal) are
// rows with a reason instead.
#include <gtest/gtest.h>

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

TEST(BadInputMatrix, OptionsAndOutputs) {
  TempDir tmp;
  const Files f = MakeFiles(tmp);
  const std::string out = tmp.File("out");
  const std::string map = " --map " + f.good;
  // Non-finite and out-of-range options, named by their field.
  ExpectBadInput("scan", map + " --pose 1,nan,0 --out " + out, tmp, out, {"--pose"});
  ExpectBadInput("scan", map + " --pose 1,1,0 --noise -1 --out " + out, tmp, out, {"noise"});
  ExpectBadInput("navigate", map + " --path p1 --timeout inf --out " + out, tmp, out, {"timeout"});
  ExpectBadInput("navigate", map + " --path p1 --scan-rate 0 --out " + out, tmp, out,
                 {"scan_rate"});
  ExpectBadInput("navigate", map + " --path p2 --out " + out, tmp, out, {"--path", "p2"});
  ExpectBadInput("navigate", map + " --path p1 --agent teleport --out " + out, tmp, out,
                 {"--agent", "teleport"});
  ExpectBadInput("plan", map + " --start 0.05,3 --goal 5,5 --out " + out, tmp, out,
                 {"--start", "blocked"});
  ExpectBadInput("plan", " --map " + f.walled_goal + " --start 1,1 --goal 5.5,5.5 --out " + out,
                 tmp, out, {"--goal", "unreachable"});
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
