// The experiment runner: config parsing and its errors, comparisons with tolerances, and the
// quick experiment's resume, determinism and reference.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <opencv2/imgcodecs.hpp>

#include "cli_util.h"
#include "core/error.h"
#include "core/io.h"
#include "episodes_util.h"
#include "experiment/compare.h"
#include "experiment/compare_report.h"
#include "experiment/config.h"
#include "experiment/runner.h"
#include "sim/record.h"
#include "test_util.h"

namespace imaginav::experiment {
namespace {

namespace fs = std::filesystem;
using testing::SourcePath;
using testing::TempDir;

// An experiment file in a temporary folder, with paths relative to the source tree.
std::string WriteConfig(const TempDir& tmp, const std::string& body) {
  const std::string root = SourcePath("");
  std::string text = body;
  for (size_t p; (p = text.find("@")) != std::string::npos;) text.replace(p, 1, root);
  return tmp.Write("exp.yaml", text);
}

const char* kGood =
    "name: t\nmaps: [@/maps/test/scenario8.yaml]\npaths: {scenario8: [p4, p6]}\n"
    "agents: [none, unet60ext]\nmodels: @/models\nseeds: [1, 2]\n";

TEST(ExperimentConfig, LoadsTheQuickExperiment) {
  const ExperimentConfig c = ExperimentConfig::Load(SourcePath("experiments/quick.yaml"));
  EXPECT_EQ(c.name, "quick");
  ASSERT_EQ(c.maps.size(), 1u);
  EXPECT_EQ(c.paths[0], (std::vector<std::string>{"p2", "p6"}));
  EXPECT_EQ(c.agents, (std::vector<std::string>{"none", "unet60ext"}));
  EXPECT_EQ(c.Episodes().size(), 4u);
  EXPECT_EQ(c.Episodes()[1].Key(c.maps), "scenario8__p2__unet60ext__1");
}

// `episode: {record: true}` writes each episode's record beside its row; it is no episode
// option (same hash), and an episode whose record is missing runs again.
TEST(Experiment, RecordsEachEpisodeForReplay) {
  TempDir tmp;
  const std::string body =
      "name: rec\nmaps: [@/maps/test/scenario8.yaml]\npaths: {scenario8: [p2]}\n"
      "agents: [none]\nepisode: {timeout: 6";
  const ExperimentConfig plain = ExperimentConfig::Load(WriteConfig(tmp, body + "}\n"));
  const ExperimentConfig c = ExperimentConfig::Load(WriteConfig(tmp, body + ", record: true}\n"));
  EXPECT_TRUE(c.record);
  EXPECT_EQ(c.EpisodeHash(c.Episodes()[0]), plain.EpisodeHash(plain.Episodes()[0]));
  RunOptions ro;
  ro.progress = false;
  EXPECT_EQ(RunExperiment(c, tmp.File("out"), ro).ran, 1u);
  const std::string rec = tmp.File("out/episodes/scenario8__p2__none__1.record");
  const sim::EpisodeRecord r = sim::EpisodeRecord::Load(rec);
  EXPECT_EQ(r.cycles.size(), 60u);
  EXPECT_EQ(r.agent, "none");
  EXPECT_EQ(r.map_file, fs::absolute(SourcePath("maps/test/scenario8.yaml")).lexically_normal());
  EXPECT_EQ(RunExperiment(c, tmp.File("out"), ro).ran, 0u);
  fs::remove_all(rec);
  EXPECT_EQ(RunExperiment(c, tmp.File("out"), ro).ran, 1u);
  EXPECT_TRUE(fs::exists(rec + "/record.yaml"));
}

TEST(ExperimentConfig, AFolderEntryStandsForTheMapsItsManifestLists) {
  const ExperimentConfig c = ExperimentConfig::Load(SourcePath("experiments/heldout.yaml"));
  ASSERT_EQ(c.maps.size(), 20u);
  EXPECT_EQ(c.maps.front().name(), "heldout0000");
  EXPECT_EQ(c.maps.back().name(), "heldout0019");
  EXPECT_EQ(c.maps.front().role(), "heldout");
  EXPECT_EQ(c.Episodes().size(), 20u * 3 * 7);
  const ExperimentConfig dev = ExperimentConfig::Load(SourcePath("experiments/dev.yaml"));
  EXPECT_EQ(dev.maps.size(), 10u);
  // The paper's columns belong beside results on the paper's maps only.
  EXPECT_FALSE(c.OnPaperMaps());
  EXPECT_FALSE(dev.OnPaperMaps());
  EXPECT_TRUE(ExperimentConfig::Load(SourcePath("experiments/paper.yaml")).OnPaperMaps());
  // quick.yaml runs two of scenario8's paths: not the paper's suite, so no paper columns.
  EXPECT_FALSE(ExperimentConfig::Load(SourcePath("experiments/quick.yaml")).OnPaperMaps());
}

TEST(ExperimentConfig, PaperSelectsEveryPathAndAgent) {
  const ExperimentConfig c = ExperimentConfig::Load(SourcePath("experiments/paper.yaml"));
  EXPECT_EQ(c.Episodes().size(), 3u * 7u * 7u * 3u);  // maps, paths, agents, seeds
  EXPECT_EQ(c.seeds, (std::vector<unsigned long long>{1, 2, 3}));
}

TEST(ExperimentConfig, EpisodeOverridesAndHashes) {
  TempDir tmp;
  const ExperimentConfig a = ExperimentConfig::Load(WriteConfig(tmp, kGood));
  const ExperimentConfig b = ExperimentConfig::Load(
      WriteConfig(tmp, std::string(kGood) + "episode: {timeout: 90, robot: {v_max: 0.2}}\n"));
  EXPECT_DOUBLE_EQ(b.episode.timeout, 90.0);
  EXPECT_DOUBLE_EQ(b.episode.robot.v_max, 0.2);
  EXPECT_DOUBLE_EQ(b.episode.Resolve().local.band.v_max, 0.2);
  EXPECT_EQ(a.Episodes().size(), 8u);
  EXPECT_NE(a.EpisodeHash(a.Episodes()[0]), b.EpisodeHash(b.Episodes()[0]));
  EXPECT_NE(a.EpisodeHash(a.Episodes()[0]), a.EpisodeHash(a.Episodes()[1]));
  EXPECT_EQ(a.EpisodeHash(a.Episodes()[0]), a.EpisodeHash(a.Episodes()[0]));
}

// The imagination table: a column whose imagination options are the model's (another planner)
// is the model's column; one with options of its own is a column named by it.
TEST(ExperimentConfig, OnlyAColumnImaginingDifferentlyHasAnImaginationColumnOfItsOwn) {
  TempDir tmp;
  const std::string body =
      "name: t\nmaps: [@/maps/test/scenario8.yaml]\npaths: {scenario8: [p4]}\n"
      "agents: [{name: u-dwa, agent: unet60ext, episode: {local_planner: dwa}}, unet60ext,\n"
      "         {name: u-t9, agent: unet60ext, episode: {imaginer: {threshold: 0.9}}}]\n"
      "models: @/models\nseeds: [1]\nepisode: {timeout: 6}\n"
      "evaluation: {samples: 2, examples: 0}\n";
  RunOptions ro;
  ro.jobs = 2;
  ro.progress = false;
  const std::string out = tmp.File("out");
  ASSERT_TRUE(RunExperiment(ExperimentConfig::Load(WriteConfig(tmp, body)), out, ro).complete);
  const std::string table = ReadFile(out + "/table_imagination.csv");
  EXPECT_EQ(
      table.rfind(
          "metric,unet60ext,unet60ext+postprocess_paper,u-t9,u-t9+postprocess_paper,dilate60,", 0),
      0u)
      << table;
}

// A column of its own: the same model under another name with its own episode options runs
// beside the plain one, hashes apart from it, and the options show in the resolved text.
TEST(ExperimentConfig, PerAgentSettingsMakeAColumnOfTheirOwn) {
  TempDir tmp;
  const std::string body =
      "name: t\nmaps: [@/maps/test/scenario8.yaml]\npaths: {scenario8: [p4]}\n"
      "agents: [unet60, {name: unet60-paper, agent: unet60, episode: {postprocess: paper}}]\n"
      "models: @/models\nseeds: [1]\nepisode: {timeout: 6}\nevaluation: {samples: 2}\n";
  const ExperimentConfig c = ExperimentConfig::Load(WriteConfig(tmp, body));
  EXPECT_EQ(c.agents, (std::vector<std::string>{"unet60", "unet60-paper"}));
  EXPECT_EQ(c.EpisodeFor("unet60").postprocess, imagination::PostProcessing::kCalibrated);
  EXPECT_EQ(c.EpisodeFor("unet60-paper").postprocess, imagination::PostProcessing::kPaper);
  EXPECT_DOUBLE_EQ(c.EpisodeFor("unet60-paper").timeout, 6.0);  // the experiment's, beneath
  const auto episodes = c.Episodes();
  ASSERT_EQ(episodes.size(), 2u);
  EXPECT_NE(c.EpisodeHash(episodes[0]), c.EpisodeHash(episodes[1]));
  EXPECT_NE(c.ResolvedText().find("agents: [unet60, unet60-paper]\nagent_options:\n"
                                  "  unet60-paper: {agent: unet60, postprocess: paper}\nmodels: "),
            std::string::npos)
      << c.ResolvedText();
  EXPECT_EQ(c.MakeAgent("unet60-paper")->model()->postprocess(),
            imagination::PostProcessing::kPaper);
  EXPECT_EQ(c.MakeAgent("unet60")->model()->postprocess(),
            imagination::PostProcessing::kCalibrated);
  RunOptions ro;
  ro.jobs = 2;
  ro.progress = false;
  const std::string out = tmp.File("out");
  ASSERT_TRUE(RunExperiment(c, out, ro).complete);
  const std::string rows = ReadFile(out + "/episodes.csv");
  EXPECT_NE(rows.find("scenario8,p4,unet60,1"), std::string::npos) << rows;
  EXPECT_NE(rows.find("scenario8,p4,unet60-paper,1"), std::string::npos) << rows;
  const std::string table = ReadFile(out + "/table_navigation.csv");
  EXPECT_NE(table.find("unet60-paper"), std::string::npos) << table;
  EXPECT_NE(ReadFile(out + "/summary.md").find("postprocess: paper"), std::string::npos);
  // The imagination table names the column's model columns by the column, not by the model.
  const std::string imagination = ReadFile(out + "/table_imagination.csv");
  EXPECT_EQ(
      imagination.rfind(
          "metric,unet60,unet60+postprocess_paper,unet60-paper+postprocess_paper,unet60-paper,", 0),
      0u)
      << imagination;
  // Errors: a column named like another agent, an unknown key, a bad override.
  for (const auto& [entry, fragment] : std::vector<std::pair<std::string, std::string>>{
           {"{name: oracle, agent: unet60}", "names another agent"},
           {"{name: unet100, agent: unet60}", "names another agent"},
           {"{name: x, agent: unet60, seed: 3}", "seed"},
           {"{name: x, agent: unet60, episode: {timeout: -1}}", "agents[1].episode.timeout"},
           {"{name: x, agent: nosuch}", "nosuch"},
           {"{name: unet60, agent: unet60ext}", "names another agent"},
           {"unet60]\nseeds: [1, 2, 1", "seed listed twice"}}) {
    const std::string bad =
        "name: t\nmaps: [@/maps/test/scenario8.yaml]\npaths: all\nagents: [none, " + entry +
        "]\nmodels: @/models\n";
    try {
      ExperimentConfig::Load(WriteConfig(tmp, bad));
      ADD_FAILURE() << entry;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
          << entry << ": " << e.what();
    }
  }
  // A path listed twice, and a model file named like a built-in agent.
  fs::copy_file(SourcePath("models/unet60.pt"), tmp.File("oracle.pt"));
  fs::copy_file(SourcePath("models/unet60.yaml"), tmp.File("oracle.yaml"));
  for (const auto& [body2, fragment] : std::vector<std::pair<std::string, std::string>>{
           {"paths: {scenario8: [p4, p4]}\nagents: [none]\n", "path listed twice"},
           {"paths: all\nagents: [oracle.pt]\n", "named like the built-in agent"}}) {
    try {
      ExperimentConfig::Load(WriteConfig(
          tmp, "name: t\nmaps: [@/maps/test/scenario8.yaml]\n" + body2 + "models: @/models\n"));
      ADD_FAILURE() << body2;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(imagination::MakeAgent(tmp.File("oracle.pt"), {}, ""), ValidationError);
}

// A copy of scenario8 with its own catalog beside it, named `name` (and its first path `path`).
std::string CopyScenario8(const TempDir& tmp, const std::string& dir, const std::string& name,
                          const std::string& path = "p1") {
  std::string map = ReadFile(SourcePath("maps/test/scenario8.yaml"));
  const auto swap = [&](const std::string& from, const std::string& to) {
    map.replace(map.find(from), from.size(), to);
  };
  swap("name: scenario8", "name: " + name);
  swap("name: p1", "name: " + path);
  swap("../objects.yaml", "objects.yaml");
  tmp.Write(dir + "/objects.yaml", ReadFile(SourcePath("maps/objects.yaml")));
  return tmp.Write(dir + "/map.yaml", map);
}

TEST(ExperimentConfig, EditingTheCatalogChangesTheEpisodeHash) {
  TempDir tmp;
  const std::string map = CopyScenario8(tmp, "m", "room");
  const std::string exp =
      tmp.Write("exp.yaml", "maps: [" + map + "]\npaths: all\nagents: [none]\n");
  const ExperimentConfig before = ExperimentConfig::Load(exp);
  tmp.Write("m/objects.yaml", ReadFile(tmp.File("m/objects.yaml")) + "\n");  // any edit counts
  const ExperimentConfig after = ExperimentConfig::Load(exp);
  EXPECT_NE(before.EpisodeHash(before.Episodes()[0]), after.EpisodeHash(after.Episodes()[0]));
}

// The model bytes are read once, at load: a model file replaced while the experiment runs
// changes neither its episodes nor their hash. (Before, each worker loaded the file when it
// started, so the swapped model drove under the first model's hash.)
TEST(Experiment, AModelSwappedMidRunChangesNothingInThatRun) {
  TempDir tmp;
  const auto put = [&](const std::string& model) {
    for (const char* ext : {".pt", ".yaml"})
      tmp.Write(std::string("models/mine") + ext, ReadFile(SourcePath("models/" + model + ext)));
  };
  put("unet60ext");
  const std::string exp =
      WriteConfig(tmp,
                  "name: swap\nmaps: [@/maps/test/scenario8.yaml]\npaths: {scenario8: [p2]}\n"
                  "agents: [mine]\nmodels: models\nepisode: {precision: fp32}\n");
  const ExperimentConfig c = ExperimentConfig::Load(exp);
  const std::string hash = c.EpisodeHash(c.Episodes()[0]);
  put("unet60");  // replaced after the run read it
  RunOptions ro;
  ro.progress = false;
  RunExperiment(c, tmp.File("out"), ro);
  const CsvTable got = ParseCsv(ReadFile(tmp.File("out/episodes/scenario8__p2__mine__1.csv")), "");
  EXPECT_EQ(got.rows[0].back(), hash);
  // The row is the quick reference's unet60ext row (same bytes, same seed, fp32).
  const CsvTable ref = ParseCsv(ReadFile(SourcePath("results/reference/quick/episodes.csv")), "");
  const auto row = std::find_if(ref.rows.begin(), ref.rows.end(),
                                [](const auto& r) { return r[1] == "p2" && r[2] == "unet60ext"; });
  ASSERT_NE(row, ref.rows.end());
  for (const char* col : {"success", "reason", "path_length_m", "duration_s", "under_object_s",
                          "collisions", "min_clearance_m"})
    EXPECT_EQ(got.rows[0][static_cast<size_t>(got.Column(col))],
              (*row)[static_cast<size_t>(ref.Column(col))])
        << col;
  // A config loaded now reads the new bytes: another hash, so the episode would run again.
  const ExperimentConfig now = ExperimentConfig::Load(exp);
  EXPECT_NE(now.EpisodeHash(now.Episodes()[0]), hash);
}

TEST(ExperimentConfig, NamesThatWouldCollideOrEscapeAreRefused) {
  TempDir tmp;
  for (const auto& [name, path] : std::vector<std::pair<std::string, std::string>>{
           {"a__b", "c"},
           {"a", "b__c"},
           {"../../X", "p1"},
           {".hidden", "p1"},
           {"a/b", "p1"},
           {std::string(150, 'x'), "p1"}}) {  // too long for a file name: refused at load
    const std::string map = CopyScenario8(tmp, "n", "'" + name + "'", path);
    const std::string exp =
        tmp.Write("exp.yaml", "maps: [" + map + "]\npaths: all\nagents: [none]\n");
    try {
      ExperimentConfig::Load(exp);
      ADD_FAILURE() << "accepted map " << name << " path " << path;
    } catch (const ValidationError& e) {
      EXPECT_NE(std::string(e.what()).find("episode keys"), std::string::npos) << e.what();
    }
  }
}

void ExpectConfigError(const std::string& body, const std::vector<std::string>& fragments) {
  TempDir tmp;
  const std::string file = WriteConfig(tmp, body);
  try {
    ExperimentConfig::Load(file);
    ADD_FAILURE() << "accepted: " << body;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("exp.yaml"), std::string::npos) << what;
    for (const auto& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << what;
  }
}

TEST(ExperimentConfig, Errors) {
  const std::string maps = "maps: [@/maps/test/scenario8.yaml]\n";
  const std::string rest = "agents: [none]\nmodels: @/models\n";
  ExpectConfigError(maps + "paths: all\n" + rest + "colour: red\n", {"colour", "unknown key"});
  ExpectConfigError("maps: [@/maps/test/nowhere.yaml]\npaths: all\n" + rest,
                    {"maps[0]", "not found"});
  ExpectConfigError(maps + "paths: all\nagents: [teleport]\n", {"agents[0]", "teleport"});
  ExpectConfigError(maps + "paths: all\nagents: [unet60]\nmodels: /nonexistent\n",
                    {"agents[0]", "unet60.pt"});
  ExpectConfigError(maps + "paths: {scenario8: []}\n" + rest, {"paths", "no path"});
  ExpectConfigError(maps + "paths: {scenario8: [p42]}\n" + rest, {"paths.scenario8[0]", "p42"});
  ExpectConfigError(maps + "paths: {scenario9: [p1]}\n" + rest, {"scenario9", "unknown key"});
  ExpectConfigError(maps + "paths: some\n" + rest, {"paths", "some"});
  ExpectConfigError(maps + "paths: all\n" + rest + "episode: {timeout: -1}\n", {"timeout", "-1"});
  ExpectConfigError(maps + "paths: all\n" + rest + "episode: {band: {speed: 1}}\n",
                    {"episode.band.speed", "unknown key"});
  ExpectConfigError(maps + "paths: all\n" + rest + "seeds: []\n", {"seeds", "no seeds"});
  ExpectConfigError(maps + "paths: all\n", {"agents"});
}

TEST(Compare, TolerancesOnTablesAndImages) {
  TempDir tmp;
  const std::string a = tmp.File("a"), b = tmp.File("b");
  fs::create_directories(a);
  fs::create_directories(b);
  WriteFileAtomic(a + "/t.csv", "name,count,length,cycle_ms_p95\nx,3,1.0000000000,5.0\n");
  WriteFileAtomic(b + "/t.csv", "name,count,length,cycle_ms_p95\nx,3,1.0000000001,9.0\n");
  cv::Mat img(10, 10, CV_8UC1, cv::Scalar(7));
  cv::imwrite(a + "/m.pgm", img);
  cv::imwrite(b + "/m.pgm", img);
  CompareOptions o = CompareOptions::Defaults();
  CompareReport r = CompareFolders(a, b, o);
  EXPECT_EQ(r.differences, 0);  // 1e-10 relative is within 1e-9; cycle time is ignored
  EXPECT_EQ(r.files_compared, 2);

  WriteFileAtomic(b + "/t.csv", "name,count,length,cycle_ms_p95\nx,4,1.001,5.0\n");
  r = CompareFolders(a, b, o);
  EXPECT_EQ(r.differences, 2);  // the count differs exactly, the length beyond 1e-9
  o.columns["length"] = {0.01, 0, false};
  EXPECT_EQ(CompareFolders(a, b, o).differences, 1);  // 3 vs 4: counts are exact by default
  o.counts = {0, 0.3, false};                         // a relative tolerance for counts
  EXPECT_EQ(CompareFolders(a, b, o).differences, 0);
  o.counts = {0, 0.2, false};
  EXPECT_EQ(CompareFolders(a, b, o).differences, 1);
  o.counts = {};
  o.columns["count"] = {1, 0, false};
  EXPECT_EQ(CompareFolders(a, b, o).differences, 0);

  img.at<unsigned char>(2, 3) = 0;
  cv::imwrite(b + "/m.pgm", img);
  r = CompareFolders(a, b, o);
  EXPECT_EQ(r.differences, 1);
  EXPECT_NE(r.lines.back().find("1 pixels differ"), std::string::npos) << r.lines.back();
  o.pixel_share = 0.01;  // 1 of 100
  EXPECT_EQ(CompareFolders(a, b, o).differences, 0);

  WriteFileAtomic(a + "/only.csv", "a\n1\n");
  EXPECT_EQ(CompareFolders(a, b, o).differences, 1);

  const std::string tol = tmp.Write("tol.yaml", "columns: {count: {abs: -1}}\n");
  CompareOptions bad;
  EXPECT_THROW(bad.LoadFile(tol), InputError);
  const std::string tol2 = tmp.Write("tol2.yaml", "pixels: 3\n");
  EXPECT_THROW(bad.LoadFile(tol2), InputError);
}

TEST(Experiment, QuickResumesAfterACutAndEqualsAFullRunAndTheReference) {
  TempDir tmp;
  const ExperimentConfig c = ExperimentConfig::Load(SourcePath("experiments/quick.yaml"));
  RunOptions ro;
  ro.jobs = 2;
  ro.progress = false;
  // A run cut short after one episode leaves that episode and no results.
  const std::string cut = tmp.File("cut");
  ro.max_episodes = 1;
  RunReport r = RunExperiment(c, cut, ro);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.ran, 1u);
  EXPECT_FALSE(fs::exists(cut + "/episodes.csv"));
  // The rerun runs the other three, nothing twice.
  ro.max_episodes = -1;
  r = RunExperiment(c, cut, ro);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.skipped, 1u);
  EXPECT_EQ(r.ran, 3u);
  // An uninterrupted run gives the same episodes and tables.
  const std::string full = tmp.File("full");
  r = RunExperiment(c, full, ro);
  EXPECT_EQ(r.ran, 4u);
  for (const char* f : {"episodes.csv", "table_navigation.csv", "table_imagination.csv",
                        "stats.csv", "figures/paths_scenario8.png", "figures/paths_scenario8.gp",
                        "figures/paths_scenario8.dat", "figures/imagination_scenario8.png",
                        "figures/box_spl.png", "figures/box_spl.dat", "summary.md"})
    EXPECT_TRUE(fs::exists(full + "/" + f)) << f;
  EXPECT_EQ(ReadFile(cut + "/stats.csv"), ReadFile(full + "/stats.csv"));  // seeded bootstrap
  EXPECT_EQ(testing::WithoutWallClock(ReadFile(cut + "/episodes.csv")),
            testing::WithoutWallClock(ReadFile(full + "/episodes.csv")));
  EXPECT_EQ(ReadFile(cut + "/table_imagination.csv"), ReadFile(full + "/table_imagination.csv"));
  EXPECT_EQ(CompareFolders(cut, full, CompareOptions::Defaults()).differences, 0);
  // A rerun of a complete folder runs nothing.
  r = RunExperiment(c, full, ro);
  EXPECT_EQ(r.ran, 0u);
  EXPECT_EQ(r.skipped, 4u);
  // The committed quick reference (`make reference`).
  const CompareReport ref =
      CompareFolders(SourcePath("results/reference/quick"), full, CompareOptions::Defaults());
  std::string lines;
  for (const auto& l : ref.lines) lines += l + "\n";
  EXPECT_EQ(ref.differences, 0) << lines;
  // report.html in a real browser: every figure loads, no script error, a PNG and a PDF.
  ASSERT_TRUE(fs::exists(full + "/report.html"));
  const std::string html = ReadFile(full + "/report.html");
  for (const char* part : {"<h2>Key metrics</h2>", "figures/box_spl.png", "paths_scenario8.png",
                           "class=\"sortable\"", "Configuration (resolved)"})
    EXPECT_NE(html.find(part), std::string::npos) << part;
  const testing::BrowserRun b = testing::RenderInChromium(
      full + "/report.html", tmp.File("report.png"), tmp.File("report.pdf"), tmp);
  EXPECT_EQ(b.status, 0);
  EXPECT_EQ(b.report_status.rfind("images: all ", 0), 0u) << b.report_status;
  EXPECT_EQ(b.console_errors, "");
  EXPECT_TRUE(b.png);
  EXPECT_TRUE(b.pdf);
  // The maps' paths come before the box plots; each gallery episode shows its own crop; the
  // per-path table scrolls within the page; with 2 episodes per agent no box is drawn.
  EXPECT_LT(html.find("figures/paths_scenario8.png"), html.find("figures/box_spl.png"));
  EXPECT_NE(html.find("<img src=\"figures/episode_scenario8__p2__none__1.png\""),
            std::string::npos);
  EXPECT_TRUE(fs::exists(full + "/figures/episode_scenario8__p6__none__1.png"));
  EXPECT_NE(html.find("<div class=\"wide\"><table class=\"sortable\">"), std::string::npos);
  EXPECT_EQ(ReadFile(full + "/figures/box_spl.gp").find("with boxplot"), std::string::npos);
  // --self-contained: every image inlined, so the page alone, moved elsewhere, still shows them.
  RunOptions inlined = ro;
  inlined.report_only = true;
  inlined.self_contained = true;
  RunExperiment(c, full, inlined);
  const std::string one = ReadFile(full + "/report.html");
  EXPECT_EQ(one.find("src=\"figures/"), std::string::npos);
  EXPECT_NE(one.find("src=\"data:image/png;base64,iVBORw0KGgo"), std::string::npos);
  fs::create_directories(tmp.File("sent"));
  fs::copy_file(full + "/report.html", tmp.File("sent/report.html"));
  const testing::BrowserRun sent = testing::RenderInChromium(
      tmp.File("sent/report.html"), tmp.File("sent.png"), tmp.File("sent.pdf"), tmp);
  EXPECT_EQ(sent.report_status.rfind("images: all ", 0), 0u) << sent.report_status;
  EXPECT_EQ(sent.report_status, b.report_status);
  RunOptions linked = ro;
  linked.report_only = true;
  RunExperiment(c, full, linked);
  // A missing figure is reported by the page itself: the check can fail.
  fs::remove(full + "/figures/box_spl.png");
  const testing::BrowserRun broken = testing::RenderInChromium(
      full + "/report.html", tmp.File("broken.png"), tmp.File("broken.pdf"), tmp);
  EXPECT_NE(broken.report_status.find("did not load: figures/box_spl.png"), std::string::npos)
      << broken.report_status;
}

}  // namespace
}  // namespace imaginav::experiment

namespace imaginav::experiment {
namespace {

// Replaces the cell of `row` (first column) and `column` in a CSV text.
std::string SetCell(const std::string& csv, const std::string& row, const std::string& column,
                    const std::function<std::string(const std::string&)>& change) {
  CsvTable t = ParseCsv(csv, "t");
  const int j = t.Column(column);
  CsvWriter out(t.header);
  for (auto& r : t.rows) {
    if (r[0] == row) r[static_cast<size_t>(j)] = change(r[static_cast<size_t>(j)]);
    for (const auto& c : r) out.Col(c);
    out.EndRow();
  }
  return out.str();
}

TEST(Compare, TheImaginationTablePassesAcrossCpusAndARegressionDoesNot) {
  testing::TempDir tmp;
  const std::string ref =
      ReadFile(testing::SourcePath("results/reference/quick/table_imagination.csv"));
  const std::string a = tmp.File("a"), b = tmp.File("b");
  fs::create_directories(a);
  fs::create_directories(b);
  WriteFileAtomic(a + "/table_imagination.csv", ref);
  auto compare_with = [&](const std::string& text) {
    WriteFileAtomic(b + "/table_imagination.csv", text);
    return CompareFolders(a, b, CompareOptions::Defaults());
  };
  auto add = [](double delta, bool integer) {
    return [=](const std::string& cell) {
      const double v = std::stod(cell) + delta;
      return integer ? std::to_string(std::llround(v)) : FormatValue(v);
    };
  };
  auto scale = [](double factor) {
    return [=](const std::string& cell) {
      return std::to_string(std::llround(std::stod(cell) * factor));
    };
  };
  EXPECT_EQ(compare_with(ref).differences, 0);
  // One pixel more, and the scores it moves by a few 1e-6: another CPU's BLAS.
  std::string one = SetCell(ref, "imagination_pixels", "unet60ext", add(1, true));
  one = SetCell(one, "iou_own", "unet60ext", add(3e-6, false));
  CompareReport r = compare_with(one);
  EXPECT_EQ(r.differences, 0) << (r.lines.empty() ? "" : r.lines[0]);
  // The reference was written before today's column names (unet60ext:paper): the same table
  // under the new names compares with 0 differences, and a renamed column that is not the same
  // one does not.
  auto renamed = [&](const std::string& to) {
    std::string text = ref;
    const std::string from = "unet60ext:paper,";
    EXPECT_NE(text.find(from), std::string::npos);
    if (text.find(from) != std::string::npos) text.replace(text.find(from), from.size(), to);
    return text;
  };
  r = compare_with(renamed("unet60ext+postprocess_paper,"));
  EXPECT_EQ(r.differences, 0) << (r.lines.empty() ? "" : r.lines[0]);
  EXPECT_GT(compare_with(renamed("unet60ext+postprocess_none,")).differences, 0);
  // 1 % of the pixels, or an IoU lower by 0.005: a regression.
  r = compare_with(SetCell(ref, "imagination_pixels", "unet60ext", scale(1.01)));
  EXPECT_EQ(r.differences, 1);
  ASSERT_FALSE(r.lines.empty());
  EXPECT_NE(r.lines[0].find("metric = imagination_pixels, unet60ext"), std::string::npos)
      << r.lines[0];
  const CsvTable t = ParseCsv(ref, "ref");
  long long pixels = -1;
  for (const auto& row : t.rows)
    if (row[0] == "imagination_pixels")
      pixels = std::stoll(row[static_cast<size_t>(t.Column("unet60ext"))]);
  ASSERT_GT(pixels, 0);
  const long long delta = std::llround(static_cast<double>(pixels) * 1.01) - pixels;
  EXPECT_NE(r.lines[0].find("(B - A +" + std::to_string(delta) + ", +"), std::string::npos)
      << r.lines[0];
  EXPECT_EQ(compare_with(SetCell(ref, "iou_own", "unet60ext", add(-0.005, false))).differences, 1);
}

// A column that runs a built-in agent under a name of its own (a preset, or another column's
// name) has no network: across arithmetics it still compares episode by episode. compare reads
// what each column runs from run.yaml's agent_options.
TEST(Compare, AColumnRunningABuiltInAgentComparesEpisodeByEpisodeAcrossArithmetics) {
  TempDir tmp;
  auto prepare = [&](const std::string& dir, bool record_runs) {
    std::filesystem::copy(SourcePath("results/reference/quick"), dir,
                          std::filesystem::copy_options::recursive);
    auto edit = [&](const std::string& file, const std::string& from, const std::string& to) {
      std::string text = ReadFile(dir + "/" + file);
      for (size_t at = text.find(from); at != std::string::npos;
           at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
      WriteFileAtomic(dir + "/" + file, text);
    };
    edit("episodes.csv", ",none,", ",plain,");
    if (record_runs)
      edit("run.yaml",
           "\n  models: ", "\n  agent_options:\n    plain: {agent: plain, runs: none}\n  models: ");
    return edit;
  };
  for (const bool record_runs : {true, false}) {
    const std::string a = tmp.File(record_runs ? "a" : "a0"),
                      b = tmp.File(record_runs ? "b" : "b0");
    prepare(a, record_runs);
    auto edit_b = prepare(b, record_runs);
    edit_b("run.yaml", "precision: fp32", "precision: bf16");
    edit_b("episodes.csv", "scenario8,p2,plain,1,1,goal_reached,10.",
           "scenario8,p2,plain,1,1,goal_reached,11.");
    const CompareReport r = CompareFolders(a, b, CompareOptions::Defaults());
    std::string report;
    for (const auto& l : r.lines) report += l + "\n";
    if (record_runs)
      EXPECT_GT(r.differences, 0) << report;  // plain runs `none`: no network
    else
      EXPECT_EQ(r.differences, 0) << report;  // unknown to be built in: compared as a model
  }
}

// Runs whose networks ran in different arithmetic (bf16 on one CPU, fp32 on another): the report
// says so first; the model agents compare by their statistics' intervals, the agents without a
// network still episode by episode.
TEST(Compare, AcrossArithmeticsModelAgentsCompareByTheirIntervals) {
  TempDir tmp;
  const std::string a = tmp.File("a"), b = tmp.File("b");
  std::filesystem::copy(SourcePath("results/reference/quick"), a,
                        std::filesystem::copy_options::recursive);
  std::filesystem::copy(a, b, std::filesystem::copy_options::recursive);
  auto edit = [&](const std::string& file, const std::string& from, const std::string& to) {
    std::string text = ReadFile(b + "/" + file);
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << file << ": " << from;
    text.replace(at, from.size(), to);
    WriteFileAtomic(b + "/" + file, text);
  };
  // A model episode of another length: a difference in the same arithmetic.
  edit("episodes.csv", "unet60ext,1,1,goal_reached,11.", "unet60ext,1,1,goal_reached,12.");
  EXPECT_GT(CompareFolders(a, b, CompareOptions::Defaults()).differences, 0);
  // B ran in bf16: the model's episodes no longer compare; its statistics are unchanged.
  edit("run.yaml", "precision: fp32", "precision: bf16");
  CompareReport r = CompareFolders(a, b, CompareOptions::Defaults());
  ASSERT_FALSE(r.lines.empty());
  std::string report;
  for (const auto& l : r.lines) report += l + "\n";
  EXPECT_NE(report.find("A ran its networks in fp32, B in bf16"), std::string::npos) << report;
  // The report starts with what differs in the configuration, then the paired table: the one
  // longer episode of unet60ext's two moves its mean length by half its change.
  ASSERT_EQ(r.configuration.size(), 1u) << report;
  EXPECT_EQ(r.configuration[0], "configuration: episode.precision: fp32 -> bf16");
  EXPECT_EQ(r.lines[0], r.configuration[0]);
  bool found = false;
  for (const auto& p : r.paired) {
    if (p.agent == "none") {
      EXPECT_EQ(p.mean, 0.0) << p.metric;
    }
    if (p.agent != "unet60ext" || p.metric != "path_length_m") continue;
    found = true;
    EXPECT_EQ(p.episodes, 2);
    EXPECT_EQ(p.paths, 2);
    EXPECT_NEAR(p.mean, 0.5, 1e-9);
    EXPECT_LE(p.low, p.mean);
    EXPECT_GE(p.high, p.mean);
  }
  EXPECT_TRUE(found) << report;
  EXPECT_NE(report.find("paired B - A, unet60ext (2 shared episodes on 2 paths)"),
            std::string::npos)
      << report;
  EXPECT_EQ(r.differences, 0);
  // compare.html: the configuration diff, the paired table, A's and B's paths over one map and
  // their box plots side by side, every image loading in a real browser.
  WriteCompareReport(a, b, r, tmp.File("cmp"));
  const std::string html = ReadFile(tmp.File("cmp/compare.html"));
  for (const char* part :
       {"<h2>What differs in the configuration</h2>", "episode.precision: fp32 -&gt; bf16",
        "<h2>Paired differences B - A</h2>",
        "<td>unet60ext</td><td>path_length_m</td><td>2</td><td>2</td>",
        "figures/compare_paths_scenario8.png", "figures/compare_box_path_length_m.png"})
    EXPECT_NE(html.find(part), std::string::npos) << part;
  for (const char* f : {"compare_paths_scenario8.pdf", "compare_paths_scenario8.gp",
                        "compare_box_spl.pdf", "compare_box_spl.dat"})
    EXPECT_TRUE(fs::exists(tmp.File(std::string("cmp/figures/") + f))) << f;
  const testing::BrowserRun page = testing::RenderInChromium(
      tmp.File("cmp/compare.html"), tmp.File("cmp.png"), tmp.File("cmp.pdf"), tmp);
  EXPECT_EQ(page.report_status.rfind("images: all ", 0), 0u) << page.report_status;
  EXPECT_EQ(page.console_errors, "");
  // A model mean outside both intervals is a difference; one inside them is not.
  const std::string row = "path_length_m,unet60ext,,2,2,10.";
  edit("stats.csv", row, "path_length_m,unet60ext,,2,2,11.");
  EXPECT_EQ(CompareFolders(a, b, CompareOptions::Defaults()).differences, 0);
  edit("stats.csv", "path_length_m,unet60ext,,2,2,11.", "path_length_m,unet60ext,,2,2,19.");
  r = CompareFolders(a, b, CompareOptions::Defaults());
  EXPECT_EQ(r.differences, 1);
  std::string lines;
  for (const auto& l : r.lines) lines += l + "\n";
  EXPECT_NE(lines.find("mean outside the other run's 95 % interval"), std::string::npos) << lines;
  // An agent without a network still compares episode by episode.
  edit("stats.csv", "path_length_m,unet60ext,,2,2,19.", "path_length_m,unet60ext,,2,2,10.");
  edit("episodes.csv", "scenario8,p2,none,1,1,goal_reached,10.",
       "scenario8,p2,none,1,1,goal_reached,11.");
  EXPECT_EQ(CompareFolders(a, b, CompareOptions::Defaults()).differences, 1);
}

// Non-finite cells are values: an infinity equals only itself, NaN only NaN; a key listed twice
// is an error naming the file and the key, not a silent overwrite.
TEST(Compare, NonFiniteValuesAndDuplicateKeys) {
  TempDir tmp;
  const std::string a = tmp.File("a"), b = tmp.File("b");
  std::filesystem::create_directories(a);
  std::filesystem::create_directories(b);
  // By default any finite difference passes; `exact`: numbers within 0.
  auto differences = [&](const std::string& va, const std::string& vb, bool exact = false) {
    WriteFileAtomic(a + "/t.csv", "metric,v\nx," + va + "\n");
    WriteFileAtomic(b + "/t.csv", "metric,v\nx," + vb + "\n");
    CompareOptions o = CompareOptions::Defaults();
    o.numbers = exact ? Tolerance{0, 0, false} : Tolerance{1e9, 1e9, false};
    return CompareFolders(a, b, o).differences;
  };
  EXPECT_EQ(differences("inf", "inf"), 0);
  EXPECT_EQ(differences("-inf", "-inf"), 0);
  EXPECT_EQ(differences("inf", "-inf"), 1);
  EXPECT_EQ(differences("inf", "1e300"), 1);
  EXPECT_EQ(differences("nan", "nan"), 0);
  EXPECT_EQ(differences("nan", "1.5"), 1);
  EXPECT_EQ(differences("2.5", "nan"), 1);
  // Counts compare exactly as integers, beyond double's 2^53 too; a number beyond double's
  // range is text, not the 0 or inf it would round to.
  const auto exact = [&](const std::string& va, const std::string& vb) {
    return differences(va, vb, true);
  };
  EXPECT_EQ(exact("9007199254740992", "9007199254740993"), 1);
  EXPECT_EQ(exact("9007199254740993", "9007199254740993"), 0);
  EXPECT_EQ(exact("0", "1e-400"), 1);
  EXPECT_EQ(exact("1e400", "inf"), 1);
  EXPECT_EQ(exact("0.5", "0.5"), 0);
  WriteFileAtomic(b + "/t.csv", "metric,v\nx,1.0\nx,2.0\n");
  try {
    CompareFolders(a, b, CompareOptions::Defaults());
    ADD_FAILURE() << "a duplicated key was accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv (B): metric = x: row listed twice"),
              std::string::npos)
        << e.what();
  }
}

// A run.yaml that is not this project's (a scalar, a map as revision, broken resolved text) is
// a ParseError naming it (found by the compare fuzz target: it was an internal error, exit 1).
TEST(Compare, AMalformedRunYamlIsAnInputErrorNamingIt) {
  TempDir tmp;
  const std::string a = tmp.File("a"), b = tmp.File("b");
  fs::copy(SourcePath("results/reference/quick"), a, fs::copy_options::recursive);
  fs::copy(a, b, fs::copy_options::recursive);
  for (const char* text : {"just a scalar\n", "revision: {a: 1}\n", "resolved: [1, 2]\n",
                           "resolved: \"x: [1\"\n", "resolved: \"{[1]: 2}\"\n"}) {
    WriteFileAtomic(b + "/run.yaml", text);
    try {
      CompareFolders(a, b, CompareOptions::Defaults());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("run.yaml"), std::string::npos) << e.what();
    }
  }
}

TEST(Compare, RowsMatchByTheirKeyAndMissingOnesAreNamed) {
  testing::TempDir tmp;
  const std::string a = tmp.File("a"), b = tmp.File("b");
  fs::create_directories(a);
  fs::create_directories(b);
  WriteFileAtomic(
      a + "/episodes.csv",
      "map,path,agent,seed,path_length_m\nm,p1,none,1,10\nm,p1,mine,1,12\nm,p2,none,1,8\n");
  // Another order is no difference.
  WriteFileAtomic(
      b + "/episodes.csv",
      "map,path,agent,seed,path_length_m\nm,p2,none,1,8\nm,p1,mine,1,12\nm,p1,none,1,10\n");
  EXPECT_EQ(CompareFolders(a, b, CompareOptions::Defaults()).differences, 0);
  WriteFileAtomic(
      b + "/episodes.csv",
      "map,path,agent,seed,path_length_m\nm,p1,none,1,10\nm,p1,mine,1,11\nm,p3,none,1,8\n");
  const CompareReport r = CompareFolders(a, b, CompareOptions::Defaults());
  EXPECT_EQ(r.differences, 3);
  std::string all;
  for (const auto& l : r.lines) all += l + "\n";
  EXPECT_NE(
      all.find("map/path/agent/seed = m/p1/mine/1, path_length_m: 12 vs 11 (B - A -1, -8.33333 %)"),
      std::string::npos)
      << all;
  EXPECT_NE(all.find("row map/path/agent/seed = m/p2/none/1 only in A"), std::string::npos) << all;
  EXPECT_NE(all.find("row map/path/agent/seed = m/p3/none/1 only in B"), std::string::npos) << all;
  EXPECT_NE(all.find("column path_length_m differs in 1 of 3 rows"), std::string::npos) << all;
  // From a zero baseline there is no relative change: the column line gives none.
  WriteFileAtomic(a + "/episodes.csv",
                  "map,path,agent,seed,recoveries\nm,p1,none,1,0\nm,p2,none,1,0\n");
  WriteFileAtomic(b + "/episodes.csv",
                  "map,path,agent,seed,recoveries\nm,p1,none,1,3\nm,p2,none,1,0\n");
  const CompareReport z = CompareFolders(a, b, CompareOptions::Defaults());
  std::string zero;
  for (const auto& l : z.lines) zero += l + "\n";
  EXPECT_NE(zero.find("recoveries: 0 vs 3 (B - A +3)\n"), std::string::npos) << zero;
  EXPECT_NE(zero.find("column recoveries differs in 1 of 2 rows, max |B - A| 3\n"),
            std::string::npos)
      << zero;
  EXPECT_EQ(zero.find("%"), std::string::npos) << zero;
}

}  // namespace
}  // namespace imaginav::experiment

namespace imaginav::experiment {
namespace {

TEST(ExperimentConfig, AnAgentMayNameAModelFileRelativeToTheExperiment) {
  testing::TempDir tmp;
  fs::create_directories(tmp.File("mine"));
  fs::copy_file(testing::SourcePath("models/unet60ext.pt"), tmp.File("mine/tiny.pt"));
  fs::copy_file(testing::SourcePath("models/unet60ext.yaml"), tmp.File("mine/tiny.yaml"));
  const std::string maps =
      "maps: [" + testing::SourcePath("maps/test/scenario8.yaml") + "]\npaths: {scenario8: [p1]}\n";
  const ExperimentConfig c = ExperimentConfig::Load(
      tmp.Write("e.yaml", maps + "agents: [none, mine/tiny.pt, unet60]\nmodels: " +
                              testing::SourcePath("models") + "\n"));
  EXPECT_EQ(c.agents, (std::vector<std::string>{"none", "tiny", "unet60"}));
  EXPECT_TRUE(c.model_files.count("tiny"));
  EXPECT_FALSE(c.OnPaperMaps());  // one path of scenario8 is not the paper's suite
  try {
    ExperimentConfig::Load(tmp.Write("bad.yaml", maps + "agents: [mine/nope.pt]\n"));
    ADD_FAILURE() << "a missing model file loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.pt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace imaginav::experiment
