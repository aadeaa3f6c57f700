// The tools' edges as an attacker or a careless user meets them: no string read from a file
// reaches a script, no tool replaces a FIFO, a device or a link, none writes over its inputs
// (by file identity), none deletes what it did not write, none writes its run.yaml into another
// tool's folder; values are strict and declared ranges are safe.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_util.h"
#include "core/apng.h"
#include "core/io.h"
#include "test_util.h"

namespace imaginav::testing {
namespace {

namespace fs = std::filesystem;

bool IsFifo(const std::string& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && S_ISFIFO(st.st_mode);
}

// A map name holding a line break and a gnuplot `system` line, in episodes.csv and in the path
// figures' file names that compare's report reads: refused at the reader, and nothing runs.
TEST(WriterRule, CompareRefusesAMapNameThatIsNoName) {
  TempDir tmp;
  const std::string mark = tmp.File("MARK");
  const std::string map = "x\nsystem 'touch " + mark + "'\n#";
  const std::string csv_map = "\"" + map + "\"";
  const cv::Mat image(4, 4, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<unsigned char> png;
  cv::imencode(".png", image, png);
  for (const char* side : {"a", "b"}) {
    const std::string dir = tmp.File(side);
    tmp.Write(std::string(side) + "/episodes.csv",
              "map,path,agent,seed,success\n" + csv_map + ",p1,none,1,1\n");
    fs::create_directories(dir + "/figures");
    std::ofstream(dir + "/figures/paths_" + map + ".dat")
        << "# map image paths_x_map.png: origin 0 0, pixel 0.05 m\n# none\n0 0\n1 1\n";
    std::ofstream(dir + "/figures/paths_" + map + "_map.png", std::ios::binary)
        .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  }
  const ToolRun r = RunTool(
      "compare", tmp.File("a") + " " + tmp.File("b") + " --report " + tmp.File("report"), tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("episodes.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("map"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(mark));
  EXPECT_FALSE(fs::exists(tmp.File("report")));
}

const std::string kEpisode = "--map maps/test/scenario8.yaml --path p1 --agent none --timeout 3 ";

// A FIFO, a link to a device or a folder in place of an output file: refused, left as it was.
TEST(WriterRule, NoToolReplacesAFifoALinkOrADevice) {
  TempDir tmp;
  const std::string out = tmp.File("nav");
  fs::create_directories(out);
  ASSERT_EQ(::mkfifo((out + "/episode.csv").c_str(), 0644), 0);
  ToolRun r = RunTool("navigate", kEpisode + "--out " + out, tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("FIFO"), std::string::npos) << r.err;
  EXPECT_TRUE(IsFifo(out + "/episode.csv"));
  EXPECT_FALSE(fs::exists(out + "/trajectory.csv"));

  const std::string fifo = tmp.File("bag.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  r = RunTool("navigate", kEpisode + "--out " + tmp.File("n2") + " --bag " + fifo, tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--bag"), std::string::npos) << r.err;
  EXPECT_TRUE(IsFifo(fifo));
  const std::string link = tmp.File("null.bag");
  fs::create_symlink("/dev/null", link);
  r = RunTool("navigate", kEpisode + "--out " + tmp.File("n3") + " --bag " + link, tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("symbolic link"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

// --bag naming the catalog, the model or the --config file (by another name too: a hard link).
TEST(WriterRule, TheBagNeverReplacesAnInput) {
  TempDir tmp;
  fs::create_directories(tmp.File("room"));
  fs::create_directories(tmp.File("m"));
  fs::copy_file(SourcePath("maps/objects.yaml"), tmp.File("objects.yaml"));
  fs::copy_file(SourcePath("maps/test/scenario8.yaml"), tmp.File("room/map.yaml"));
  fs::copy_file(SourcePath("models/unet60.pt"), tmp.File("m/mine.pt"));
  fs::copy_file(SourcePath("models/unet60.yaml"), tmp.File("m/mine.yaml"));
  const std::string config = tmp.Write("cfg.yaml", "timeout: 3\n");
  fs::create_hard_link(tmp.File("m/mine.pt"), tmp.File("alias.bag"));
  const std::string base = "--map " + tmp.File("room/map.yaml") + " --path p1 --agent " +
                           tmp.File("m/mine.pt") + " --config " + config + " --out " +
                           tmp.File("nav") + " --bag ";
  for (const std::string& input : {tmp.File("objects.yaml"), tmp.File("m/mine.pt"),
                                   tmp.File("m/mine.yaml"), config, tmp.File("alias.bag")}) {
    const std::string before = ReadFile(input);
    const ToolRun r = RunTool("navigate", base + input, tmp);
    EXPECT_EQ(r.status, 2) << input << "\n" << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("own input"), std::string::npos) << input << "\n" << r.err;
    EXPECT_EQ(ReadFile(input), before) << input;
  }
}

// A rerun deletes only what its writer list says it wrote: a user's record/ and profile.csv in
// the folder stay; a folder whose run.yaml another tool wrote is refused.
TEST(WriterRule, NavigateDeletesOnlyWhatItWroteAndOnlyInItsOwnFolder) {
  TempDir tmp;
  const std::string out = tmp.File("nav");
  tmp.Write("nav/record/notes.txt", "mine\n");
  tmp.Write("nav/profile.csv", "mine\n");
  ToolRun r = RunTool("navigate", kEpisode + "--out " + out, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadFile(out + "/record/notes.txt"), "mine\n");
  EXPECT_EQ(ReadFile(out + "/profile.csv"), "mine\n");
  // Its own earlier outputs do go.
  const std::string own = tmp.File("own");
  ASSERT_EQ(RunTool("navigate", kEpisode + "--record --out " + own, tmp).status, 0);
  ASSERT_TRUE(fs::exists(own + "/record/cycles.csv"));
  ASSERT_EQ(RunTool("navigate", kEpisode + "--out " + own, tmp).status, 0);
  EXPECT_FALSE(fs::exists(own + "/record"));

  const std::string exp = tmp.Write("exp/run.yaml", "tool: imaginav-experiment\nrevision: x\n");
  r = RunTool("navigate", kEpisode + "--out " + tmp.File("exp"), tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("imaginav-experiment"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(exp), "tool: imaginav-experiment\nrevision: x\n");
  EXPECT_FALSE(fs::exists(tmp.File("exp/episode.csv")));
  // The replay into an episode's folder: that folder is navigate's.
  r = RunTool("replay", own + " --out " + own, tmp);
  EXPECT_EQ(r.status, 2) << r.err;
}

// What a killed run left (a partial output and a partial bag with its error file, their
// process gone) is removed by the next run in that folder; a live process's would stay.
TEST(WriterRule, TheNextRunRemovesAKilledRunsTemporaries) {
  TempDir tmp;
  const std::string out = tmp.File("nav"), bags = tmp.File("bags");
  fs::create_directories(out);
  fs::create_directories(bags);
  const std::string dead = "~" + HostName() + "~999999~0123abcd";  // no such process
  const std::string partial = out + "/.episode.csv.tmp" + dead;
  const std::string bag = bags + "/.e.bag.tmp" + dead, err = bag + ".err";
  for (const std::string& f : {partial, bag, err}) tmp.Write(fs::relative(f, tmp.path()), "x");
  ASSERT_EQ(::kill(999999, 0), -1);
  const ToolRun r = RunTool("navigate", kEpisode + "--out " + out, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(partial));
  // The bag's folder: whether or not a bag can be written here (python3-rosbag), the recorder
  // cleans its folder before it starts.
  RunTool("navigate", kEpisode + "--out " + tmp.File("nav2") + " --bag " + bags + "/e.bag", tmp);
  EXPECT_FALSE(fs::exists(bag));
  EXPECT_FALSE(fs::exists(err));
}

// Built-in agent names are reserved in any case, at every reader.
TEST(WriterRule, BuiltInNamesInAnotherCaseAreRefused) {
  TempDir tmp;
  for (const char* name : {"None", "ORACLE", "Dilate"}) {
    const std::string out = tmp.File(std::string("n_") + name);
    ExpectBadInput("navigate",
                   "--map maps/test/scenario8.yaml --path p1 --timeout 3 --agent " +
                       std::string(name) + " --out " + out,
                   tmp, out, {"--agent", name, "built-in"});
  }
  const std::string e =
      tmp.Write("e.yaml", "name: e\nmaps: [" + SourcePath("maps/test/scenario8.yaml") +
                              "]\npaths: {scenario8: [p1]}\nagents: [Oracle]\nmodels: " +
                              SourcePath("models") + "\nseeds: [1]\n");
  ExpectBadInput("experiment", "-e " + e + " --out " + tmp.File("eo"), tmp, tmp.File("eo"),
                 {"Oracle", "oracle"});
}

// An experiment's own file inside a folder that --force clears is refused, not deleted.
TEST(WriterRule, AnExperimentNeverClearsItsOwnFile) {
  TempDir tmp;
  const std::string e = tmp.Write("out/figures/e.yaml",
                                  "name: e\nmaps: [" + SourcePath("maps/test/scenario8.yaml") +
                                      "]\npaths: {scenario8: [p1]}\nagents: [none]\nseeds: [1]\n" +
                                      "episode: {timeout: 3}\n");
  const ToolRun r =
      RunTool("experiment", "-e " + e + " --out " + tmp.File("out") + " --force", tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("figures"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(e));
}

// Model writers apply the name rule; a folder named like the model file is refused before
// anything is written.
TEST(WriterRule, ModelImportAppliesTheNameRuleAndLeavesNoOrphan) {
  TempDir tmp;
  ASSERT_EQ(RunTool("model", "export --to pytorch models/unet60.pt " + tmp.File("sd"), tmp).status,
            0);
  const std::string from = "import --from pytorch " + tmp.File("sd/state_dict.pt") + " --meta " +
                           tmp.File("sd/meta.yaml");
  for (const char* bad : {"oracle.pt", "NONE.pt", "a__b.pt", "x.pt.pt", ".hidden.pt"}) {
    const ToolRun r = RunTool("model", from + " --out " + tmp.File(std::string("m/") + bad), tmp);
    EXPECT_EQ(r.status, 2) << bad << "\n" << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(tmp.File(std::string("m/") + bad))) << bad;
  }
  fs::create_directories(tmp.File("m/dir.pt"));
  const ToolRun r = RunTool("model", from + " --out " + tmp.File("m/dir.pt"), tmp);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp.File("m/dir.yaml")));
  // predict onto its own model or dataset: refused, both unchanged.
  ASSERT_EQ(RunTool("model", from + " --out " + tmp.File("m/good.pt"), tmp).status, 0);
  const std::string data = tmp.File("data");
  ASSERT_EQ(
      RunTool("dataset", "--maps maps/train/scenario3.yaml --samples 2 --seed 1 --out " + data, tmp)
          .status,
      0);
  for (const std::string& target :
       {tmp.File("m/good.pt"), tmp.File("m/good.yaml"), data + "/dataset.bin"}) {
    const std::string before = ReadFile(target);
    const ToolRun p =
        RunTool("model", "predict " + tmp.File("m/good.pt") + " " + data + " --out " + target, tmp);
    EXPECT_EQ(p.status, 2) << target << "\n" << p.err;
    EXPECT_NE(p.err.find("own input"), std::string::npos) << p.err;
    EXPECT_EQ(ReadFile(target), before) << target;
  }
}

// A 3 s episode with `flags` is bad input (exit 2, one line holding each fragment, no output).
void ExpectEpisodeRefused(const TempDir& tmp, const std::string& flags,
                          const std::vector<std::string>& fragments) {
  const std::string out = tmp.File("nav");
  ExpectBadInput("navigate", kEpisode + flags + " --out " + out, tmp, out, fragments);
}

// An empty number or bool is an error, not 0; a bool is true or false.
TEST(StrictValues, EmptyValuesAndBoolsOtherThanTrueOrFalseAreRefused) {
  TempDir tmp;
  ExpectEpisodeRefused(tmp, "--safety-horizon ''", {"--safety-horizon", "empty"});
  ExpectEpisodeRefused(tmp, "--robot-v-max ''", {"--robot-v-max", "empty"});
  for (const char* v : {"2", "''", "yes", "1"})
    ExpectEpisodeRefused(tmp, std::string("--robot-allow-reverse ") + v, {"--robot-allow-reverse"});
  const std::string config = tmp.Write("c.yaml", "safety-horizon:\n");
  ExpectEpisodeRefused(tmp, "--config " + config, {"safety-horizon"});
  EXPECT_EQ(
      RunTool("navigate", kEpisode + "--robot-allow-reverse false --out " + tmp.File("ok"), tmp)
          .status,
      0);
}

// One option given twice in one YAML, nested and dotted, top level or per agent: an error naming
// both places.
TEST(StrictValues, AnOptionGivenTwiceInOneYamlNamesBothPlaces) {
  TempDir tmp;
  const std::string head = "name: e\nmaps: [" + SourcePath("maps/test/scenario8.yaml") +
                           "]\npaths: {scenario8: [p1]}\nseeds: [1]\n";
  const std::string top =
      tmp.Write("top.yaml", head +
                                "agents: [none]\nepisode:\n  robot: {v_max: 0.3}\n"
                                "  robot.v_max: 0.2\n");
  ExpectBadInput("experiment", "-e " + top + " --out " + tmp.File("o1"), tmp, tmp.File("o1"),
                 {"robot.v_max", "twice", "under 'robot'"});
  const std::string agent =
      tmp.Write("agent.yaml", head +
                                  "agents:\n  - name: slow\n    agent: none\n    episode: "
                                  "{robot.v_max: 0.2, robot: {v_max: 0.3}}\n");
  ExpectBadInput("experiment", "-e " + agent + " --out " + tmp.File("o2"), tmp, tmp.File("o2"),
                 {"robot.v_max", "twice"});
}

// Declared ranges are safe: a grid too large for memory is refused before it is allocated,
// naming the options and the limit; a weight beyond what the solver handles is out of range.
TEST(DeclaredRanges, ResourceLimitsAndSolverWeightsAreCheckedFirst) {
  TempDir tmp;
  ExpectEpisodeRefused(tmp, "--laser-range-max 1000", {"laser.range_max", "limit"});
  ExpectEpisodeRefused(tmp, "--fused-resolution 0.001", {"fused.resolution", "limit"});
  for (const char* w : {"--band-w-velocity", "--band-w-obstacle", "--band-w-time"})
    ExpectEpisodeRefused(tmp, std::string(w) + " 1e308", {"1e+308"});
}

// A valid room without walls or objects: min_clearance_m is inf, written as such; the
// experiment's figures and compare's report leave it out instead of failing in gnuplot.
TEST(DeclaredRanges, NonFiniteMetricsAreWrittenAndTheFiguresHandleThem) {
  TempDir tmp;
  fs::copy_file(SourcePath("maps/objects.yaml"), tmp.File("objects.yaml"));
  tmp.Write("open.yaml",
            "name: open\nrole: test\ncatalog: objects.yaml\nbounds: [0, 0, 6, 6]\nwalls: []\n"
            "objects: []\npaths:\n  - {name: p1, start: [1, 1, 0], goals: [[5, 5]]}\n");
  const std::string e = tmp.Write("e.yaml",
                                  "name: open\nmaps: [open.yaml]\npaths: {open: [p1]}\n"
                                  "agents: [none]\nseeds: [1]\nepisode: {timeout: 5}\n");
  ToolRun r = RunTool("experiment", "-e " + e + " --out " + tmp.File("a"), tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable t = ParseCsv(ReadFile(tmp.File("a/episodes.csv")), "episodes.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][static_cast<size_t>(t.Column("min_clearance_m"))], "inf");
  EXPECT_TRUE(fs::exists(tmp.File("a/report.html")));
  r = RunTool("compare", tmp.File("a") + " " + tmp.File("a") + " --report " + tmp.File("c"), tmp);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(tmp.File("c/compare.html")));
}

// The replay streams its frames: 301 frames of 1200 px (about 0.9 GB held together) take the
// memory of a few.
TEST(Replay, MemoryIsBoundedByAFrameNotByTheEpisode) {
  TempDir tmp;
  const std::string nav = tmp.File("nav");
  ASSERT_EQ(RunTool("navigate", kEpisode + "--record --out " + nav, tmp).status, 0);
  const ToolRun r =
      RunTool("replay", nav + " --frame-period 0.01 --width 1200 --out " + tmp.File("replay"), tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  struct rusage usage {};
  ASSERT_EQ(::getrusage(RUSAGE_CHILDREN, &usage), 0);
  EXPECT_LT(usage.ru_maxrss, 500L * 1024) << "peak resident set of a child [KiB]";
  const ApngInfo info = InspectApng(ReadFile(tmp.File("replay/replay.png")), "replay.png");
  EXPECT_EQ(info.frames, 301);
}

}  // namespace
}  // namespace imaginav::testing
