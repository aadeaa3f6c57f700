// One robot description: the radius and limits reach planning, the local planner, the fused map
// and the collision test through EpisodeOptions::Resolve().
#include "sim/episode_options.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>

#include "core/error.h"
#include "sim/episode.h"
#include "sim/episode_config.h"
#include "test_util.h"

namespace imaginav::sim {
namespace {

TEST(RobotResolution, DerivesThePlannersAndTheFusedMapFromTheRobotAndTheLaser) {
  EpisodeOptions o;
  o.robot.radius = 0.2;
  o.robot.v_max = 0.3;
  o.robot.w_max = 1.5;
  o.robot.a_max = 1.0;
  o.robot.alpha_max = 2.0;
  o.laser.range_max = 5.0;
  const EpisodeOptions r = o.Resolve();
  EXPECT_EQ(r.costmap.inscribed_radius, 0.2);
  EXPECT_EQ(r.local.band.robot_radius, 0.2);
  EXPECT_EQ(r.local.band.v_max, 0.3);
  EXPECT_EQ(r.local.band.w_max, 1.5);
  EXPECT_EQ(r.local.band.a_max, 1.0);
  EXPECT_EQ(r.local.band.alpha_max, 2.0);
  EXPECT_EQ(r.fused.max_range, 5.0);
  EXPECT_EQ(r.GlobalCostmap().inscribed_radius, 0.2);  // above the band's 0.15
  const EpisodeOptions defaults;
  EXPECT_EQ(defaults.Resolve().GlobalCostmap().inscribed_radius, 0.15);
  // A robot wider than the inflation radius is an error, not a silent change.
  EpisodeOptions wide;
  wide.robot.radius = 0.5;
  EXPECT_THROW(wide.Validate(), ValidationError);
}

TEST(RobotResolution, TheDerivedFieldsAreNotSettableOnTheirOwn) {
  EpisodeOptions o;
  std::vector<std::string> names;
  for (const auto& f : EpisodeFields(o)) names.push_back(f.name);
  for (const char* derived : {"band.v_max", "costmap.inscribed_radius", "fused.max_range"})
    EXPECT_EQ(std::find(names.begin(), names.end(), derived), names.end()) << derived;
  for (const char* robot : {"robot.radius", "robot.v_max", "laser.range_max"})
    EXPECT_NE(std::find(names.begin(), names.end(), robot), names.end()) << robot;
}

// A 7 m x 4 m room split by a wall with a 0.5 m doorway at y = 2.
world::Map DoorRoom() {
  const world::Catalog cat = world::Catalog::Load(testing::SourcePath("maps/objects.yaml"));
  std::vector<world::Shape> walls = {
      world::Shape::Box(-1, -1, 8, 0),      world::Shape::Box(-1, 4, 8, 5),
      world::Shape::Box(-1, 0, 0, 4),       world::Shape::Box(7, 0, 8, 4),
      world::Shape::Box(3.4, 0, 3.6, 1.75), world::Shape::Box(3.4, 2.25, 3.6, 4)};
  world::MapPath path{"p1", {1.0, 2.0, 0.0}, {{6.0, 2.0}}};
  return world::Map::FromParts("door", {{0, 0}, {7, 4}}, walls, cat, {}, {path});
}

TEST(RobotResolution, TheRadiusReachesPlanningTheBandAndTheCollisionTest) {
  const world::Map m = DoorRoom();
  const auto none = imagination::MakeAgent("none", {}, "");
  EpisodeOptions o;
  o.start_jitter_xy = 0.0;  // the start exactly 1 m from the wall
  o.timeout = 90;
  o.no_path_timeout = 5;
  const EpisodeResult narrow = RunEpisode(m, m.paths()[0], *none, o);
  EXPECT_TRUE(narrow.success) << EndReasonName(narrow.reason);
  o.robot.radius = 0.3;  // wider than the doorway's half width
  Episode wide(m, m.paths()[0], *none, o);
  EXPECT_EQ(wide.options().local.band.robot_radius, 0.3);
  EXPECT_EQ(wide.costmap().global_options().inscribed_radius, 0.3);
  while (wide.Step()) {
  }
  const EpisodeResult r = wide.Finish();
  EXPECT_EQ(r.reason, EndReason::kNoPath);  // A* refuses the doorway
  EXPECT_EQ(r.path_length, 0.0);
  // The collision test measures from the disk: the start is 1 m from the wall at x = 0.
  EXPECT_NEAR(narrow.trajectory.front().clearance, 1.0 - 0.105, 1e-9);
  EXPECT_NEAR(r.min_clearance, 1.0 - 0.3, 1e-9);
}

}  // namespace
}  // namespace imaginav::sim

namespace imaginav::sim {
namespace {

// A typed enum's names in the option table are the ones its name function gives, value by value,
// and a name read in sets the value it names.
TEST(EpisodeFields, TypedEnumsNameTheirValuesAsTheirNameFunctions) {
  EpisodeOptions o;
  int typed = 0;
  for (const auto& f : EpisodeFields(o)) {
    if (!f.choice_index) continue;
    ++typed;
    for (size_t i = 0; i < f.choices.size(); ++i) {
      ASSERT_TRUE(f.SetName(f.choices[i])) << f.name;
      EXPECT_EQ(f.choice_index(), i) << f.name;
      EXPECT_EQ(f.Value(), f.choices[i]) << f.name;
    }
    EXPECT_FALSE(f.SetName("nonsense")) << f.name;
  }
  EXPECT_EQ(typed,
            5);  // precision, postprocess, recovery_behaviours, imagination_cost, line search
  for (const auto p : {imagination::PostProcessing::kCalibrated,
                       imagination::PostProcessing::kPaper, imagination::PostProcessing::kNone}) {
    o.postprocess = p;
    for (const auto& f : EpisodeFields(o))
      if (f.name == "postprocess") {
        EXPECT_EQ(f.Value(), imagination::PostProcessingName(p));
      }
  }
  for (const auto p : {imagination::Precision::kFp32, imagination::Precision::kBf16,
                       imagination::Precision::kAuto}) {
    o.precision = p;
    for (const auto& f : EpisodeFields(o))
      if (f.name == "precision") {
        EXPECT_EQ(f.Value(), imagination::PrecisionName(p));
      }
  }
}

TEST(Precision, AutoResolvesToTheMachinesChoiceAndIsHashedResolved) {
  EpisodeOptions o;
  EXPECT_EQ(o.precision, imagination::Precision::kAuto);
  const std::string chosen = imagination::CpuHasFastBf16() ? "bf16" : "fp32";
  EXPECT_EQ(imagination::PrecisionName(o.Resolve().precision), chosen);
  EXPECT_EQ(imagination::PrecisionName(o.Resolve().agent.imaginer.precision), chosen);
  EXPECT_NE(EpisodeOptionsText(o).find("precision: " + chosen + "\n"), std::string::npos);
  o.precision = imagination::Precision::kFp32;
  EXPECT_EQ(o.Resolve().agent.imaginer.precision, imagination::Precision::kFp32);
  EXPECT_THROW(ApplyEpisodeYaml(YamlReader("t.yaml", YAML::Load("{precision: fast}")), o),
               ValidationError);
  EXPECT_EQ(o.Resolve().agent.imaginer.postprocess, imagination::PostProcessing::kCalibrated);
  o.postprocess = imagination::PostProcessing::kPaper;
  EXPECT_EQ(o.Resolve().agent.imaginer.postprocess, imagination::PostProcessing::kPaper);
  EpisodeOptions named;  // the name is read at the edge; an unknown one names the file and key
  ApplyEpisodeYaml(YamlReader("t.yaml", YAML::Load("{postprocess: none}")), named);
  EXPECT_EQ(named.postprocess, imagination::PostProcessing::kNone);
  try {
    ApplyEpisodeYaml(YamlReader("t.yaml", YAML::Load("{postprocess: papr}")), named);
    ADD_FAILURE() << "accepted postprocess papr";
  } catch (const ValidationError& e) {
    EXPECT_EQ(std::string(e.what()),
              "t.yaml: postprocess (line 1) = papr: expected calibrated, paper or none (did you "
              "mean 'paper'?)");
  }
}

}  // namespace
}  // namespace imaginav::sim

namespace imaginav::sim {
namespace {

TEST(EpisodeFields, TheDocsTableIsTheOneTheDeclarationsGive) {
  const std::string doc = testing::ReadSource("docs/options.md");
  ASSERT_FALSE(doc.empty());
  const std::string marker = "<!-- generated: options imaginav-navigate --options-table -->\n";
  const size_t at = doc.find(marker);
  ASSERT_NE(at, std::string::npos);
  const size_t end = doc.find("<!-- end generated -->", at);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(doc.substr(at + marker.size(), end - at - marker.size()), EpisodeOptionsTable())
      << "docs/options.md is stale: run make docs";
  // Every field is in it, with its flag and its default.
  EpisodeOptions o;
  const std::string table = EpisodeOptionsTable();
  for (const auto& f : EpisodeFields(o)) {
    const std::string flag = FlagName(f);
    const std::string value = f.real ? FormatValue(*f.real) : FieldText(f);
    EXPECT_NE(table.find("| `" + f.name + "` | `" + flag + "` | "), std::string::npos) << f.name;
    EXPECT_NE(table.find(" | " + value + " | "), std::string::npos) << f.name;
  }
}

TEST(EpisodeFields, BooleansAndPlannersAreSettableAndChecked) {
  EpisodeOptions o;
  ApplyEpisodeYaml(YamlReader("test.yaml", YAML::Load("{astar: {heuristic: false}, "
                                                      "local_planner: dwa, global_planner: "
                                                      "dijkstra, dwa.vth_samples: 7, "
                                                      "band: {w_path: 2.5}}")),
                   o);
  EXPECT_FALSE(o.astar.heuristic);
  EXPECT_EQ(o.local_planner, "dwa");
  EXPECT_EQ(o.global_planner, "dijkstra");
  EXPECT_EQ(o.local.dwa.vth_samples, 7);
  EXPECT_DOUBLE_EQ(o.local.band.w_path, 2.5);
  EXPECT_NO_THROW(o.Validate());
  EXPECT_NE(EpisodeOptionsText(o).find("astar.heuristic: false\n"), std::string::npos);
  EXPECT_THROW(ApplyEpisodeYaml(YamlReader("t.yaml", YAML::Load("{astar: {heuristic: maybe}}")), o),
               InputError);
  o.local_planner = "teb";
  try {
    o.Validate();
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("local_planner"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("band or dwa"), std::string::npos) << e.what();
  }
  o.local_planner = "dwa";
  o.local.dwa.sim_time = 0.0;
  EXPECT_THROW(o.Validate(), ValidationError);
  // The robot reaches the DWA's limits, and the control rate its period.
  const EpisodeOptions fresh;
  o = fresh;
  o.robot.v_max = 0.3;
  o.control_rate = 20.0;
  EXPECT_DOUBLE_EQ(o.Resolve().local.dwa.v_max, 0.3);
  EXPECT_DOUBLE_EQ(o.Resolve().local.dwa.sim_period, 0.05);
}

}  // namespace
}  // namespace imaginav::sim

namespace imaginav::sim {
namespace {

// Every declared field of every part is an option (or derived from one), is settable from an
// experiment file, and is checked against its declared range or choices by Validate().
TEST(EpisodeFields, EveryDeclaredFieldIsSettableAndCheckedByItsDeclaration) {
  EpisodeOptions defaults;
  const std::vector<EpisodeField> fields = EpisodeFields(defaults);
  std::vector<EpisodeField> derived = DerivedEpisodeFields(defaults);
  ASSERT_GE(fields.size(), 80u);
  EXPECT_EQ(derived.size(), 15u);  // fused.max_range, costmap.inscribed_radius, 5 band, 8 DWA
  for (const auto& f : derived) EXPECT_FALSE(f.derived_from.empty()) << f.name;
  for (const auto& f : fields) {
    EXPECT_FALSE(f.help.empty()) << f.name;
    SCOPED_TRACE(f.name);
    // Settable: a YAML override of the field reaches it.
    EpisodeOptions o;
    std::string value;
    if (f.boolean) value = *f.boolean ? "false" : "true";
    if (f.Named()) value = f.choices.empty() ? f.Value() : f.choices.back();
    if (f.integer) value = std::to_string(static_cast<int>(f.range.hi < 1e6 ? f.range.hi : 7));
    if (f.real)
      value = FormatDouble(std::isfinite(f.range.hi) && !f.range.hi_open ? f.range.hi
                           : std::isfinite(f.range.lo)                   ? f.range.lo + 0.5
                                                                         : 1.0);
    ApplyEpisodeYaml(YamlReader("t.yaml", YAML::Load("{" + f.name + ": " + value + "}")), o);
    std::string now;
    for (const auto& g : EpisodeFields(o))
      if (g.name == f.name) now = g.Value();
    if (f.real)
      EXPECT_DOUBLE_EQ(std::stod(now), std::stod(value));
    else
      EXPECT_EQ(now, value);
    // Checked: a value outside its range or choices is refused naming the field.
    if (!f.real && !f.integer && f.choices.empty()) continue;
    EpisodeOptions bad;
    std::string outside = "nonsense";
    if (f.integer) outside = std::to_string(static_cast<long long>(f.range.lo) - 1);
    if (f.real) outside = FormatDouble(std::isfinite(f.range.lo) ? f.range.lo - 1.0 : -1e300);
    if (f.real && !std::isfinite(f.range.lo)) continue;
    try {  // a typed enum refuses an unknown name as it is read, the others when validated
      ApplyEpisodeYaml(YamlReader("t.yaml", YAML::Load("{" + f.name + ": " + outside + "}")), bad);
      bad.Validate();
      ADD_FAILURE() << f.name << " = " << outside << " passed";
    } catch (const ValidationError& e) {
      EXPECT_NE(std::string(e.what()).find(f.name), std::string::npos) << e.what();
    }
  }
}

// Validate() refuses `o` with exactly `message`.
void ExpectRefused(const EpisodeOptions& o, const std::string& message) {
  try {
    o.Validate();
    ADD_FAILURE() << "accepted; expected: " << message;
  } catch (const ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(EpisodeFields, ARobotWiderThanTheInflationIsRefusedNamingBoth) {
  EpisodeOptions o;
  o.robot.radius = 0.5;
  ExpectRefused(o,
                "episode options: costmap.inflation_radius = 0.35: must be >= robot.radius (0.5)");
  o.costmap.inflation_radius = 0.6;
  EXPECT_NO_THROW(o.Validate());
}

TEST(EpisodeFields, APlanGoalToleranceNotBelowTheGoalToleranceIsRefusedNamingBoth) {
  EpisodeOptions o;
  o.astar.goal_tolerance = 0.2;
  ExpectRefused(o, "episode options: astar.goal_tolerance = 0.2: must be < goal_tolerance (0.2)");
  o.astar.goal_tolerance = 0.15;
  EXPECT_NO_THROW(o.Validate());
}

TEST(EpisodeFields, RangesReadAsTheyAreChecked) {
  EXPECT_EQ(Range::Closed(0, 1).Text(), "[0, 1]");
  EXPECT_EQ(Range::Open(0.5, 1).Text(), "(0.5, 1)");
  EXPECT_EQ(Range::Positive().Text(), "> 0");
  EXPECT_EQ(Range::NonNegative().Text(), ">= 0");
  EXPECT_EQ(Range::Open(0, 1).OrNan().Text(), "(0, 1) or NaN");
  EXPECT_TRUE(Range::Open(0, 1).OrNan().Contains(NAN));
  EXPECT_FALSE(Range::Open(0, 1).Contains(NAN));
  EXPECT_FALSE(Range::Open(0.5, 1).Contains(0.5));
  EXPECT_TRUE(Range::AboveAtMost(0, 2).Contains(2));
  EpisodeOptions o;
  o.fused.laser_hit = 0.5;  // not above one half
  ExpectRefused(o, "episode options: fused.laser_hit = 0.5: must be in (0.5, 1)");
}

}  // namespace
}  // namespace imaginav::sim
