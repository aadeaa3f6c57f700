#include "sim/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <opencv2/imgproc.hpp>
#include <set>

#include "core/error.h"
#include "sim/figure.h"
#include "test_util.h"
#include "world/map.h"

namespace imaginav::sim {
namespace {

TEST(MetricTable, EpisodeColumnsDeriveFromItInOrder) {
  const auto& cols = EpisodeColumns();
  ASSERT_EQ(cols.size(), 4 + EpisodeMetrics().size());
  EXPECT_EQ(std::vector<std::string>(cols.begin(), cols.begin() + 4),
            (std::vector<std::string>{"map", "path", "agent", "seed"}));
  // The columns every earlier results file has, first and in their order.
  const std::vector<std::string> kept = {
      "success",          "reason",         "path_length_m",      "duration_s",
      "avg_velocity_mps", "under_object_s", "under_object_share", "collisions",
      "min_clearance_m",  "cycle_ms_mean",  "cycle_ms_p95"};
  for (size_t i = 0; i < kept.size(); ++i) EXPECT_EQ(cols[4 + i], kept[i]);
  EXPECT_EQ(std::set<std::string>(cols.begin(), cols.end()).size(), cols.size());
  for (const auto& m : EpisodeMetrics()) {
    EXPECT_FALSE(m.definition.empty()) << m.column;
    EXPECT_EQ(m.kind == Metric::Kind::kText, static_cast<bool>(m.text)) << m.column;
    EXPECT_EQ(m.kind != Metric::Kind::kText, static_cast<bool>(m.value)) << m.column;
  }
}

TEST(MetricTable, CellsFollowTheColumns) {
  EpisodeResult r;
  r.success = true;
  r.reason = EndReason::kGoalReached;
  r.path_length = 2.5;
  r.duration = 10.0;
  r.average_velocity = 0.25;
  r.collisions = 0;
  CsvWriter csv(EpisodeColumns());
  AddEpisodeCells(csv, "m", "p1", "none", 3, r);
  csv.EndRow();
  const CsvTable t = ParseCsv(csv.str(), "episode");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][static_cast<size_t>(t.Column("success"))], "1");
  EXPECT_EQ(t.rows[0][static_cast<size_t>(t.Column("reason"))], "goal_reached");
  EXPECT_EQ(t.rows[0][static_cast<size_t>(t.Column("path_length_m"))], "2.5");
  EXPECT_EQ(t.rows[0][static_cast<size_t>(t.Column("seed"))], "3");
}

TEST(MetricTable, EveryEndReasonHasAName) {
  std::set<std::string> names;
  for (EndReason r : {EndReason::kGoalReached, EndReason::kCollision, EndReason::kTimeout,
                      EndReason::kNoPath, EndReason::kStuck})
    names.insert(EndReasonName(r));
  EXPECT_EQ(names,
            (std::set<std::string>{"goal_reached", "collision", "timeout", "no_path", "stuck"}));
}

TEST(TrajectoryTable, RoundTripsAndReadsByName) {
  std::vector<Cycle> traj = {Cycle::Sample(0.0, {1, 2, 0.5}, 0.1, -0.2, false, 0.3),
                             Cycle::Sample(0.1, {1.01, 2, 0.5}, 0.2, 0.0, true, 0.25)};
  const std::vector<Cycle> back = ReadTrajectoryCsv(TrajectoryCsv(traj), "t.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].pose.x, 1.01);
  EXPECT_EQ(back[1].under_object, true);
  EXPECT_EQ(back[0].w, -0.2);
  EXPECT_EQ(back[1].clearance, 0.25);
  // Columns are found by name, not position.
  const std::vector<Cycle> swapped = ReadTrajectoryCsv(
      "clearance,omega,v,under_object,theta,y,x,t\n0.5,0.1,0.2,1,0.3,4,3,7\n", "s.csv");
  EXPECT_EQ(swapped[0].pose.x, 3.0);
  EXPECT_EQ(swapped[0].t, 7.0);
  EXPECT_TRUE(swapped[0].under_object);
  EXPECT_THROW(ReadTrajectoryCsv("t,x\n0,1\n", "short.csv"), ParseError);
}

}  // namespace
}  // namespace imaginav::sim

namespace imaginav::sim {
namespace {

// Samples at 10 Hz driving from (0, 0) along `direction` at a constant speed.
std::vector<Cycle> Line(double v, double direction, int n) {
  std::vector<Cycle> t;
  for (int i = 0; i < n; ++i) {
    const double s = v * 0.1 * i;
    t.push_back(Cycle::Sample(0.1 * i,
                              {s * std::cos(direction), s * std::sin(direction), direction}, v, 0.0,
                              false, 1.0));
  }
  return t;
}

TEST(StandardMetrics, AStraightLineHasZeroCurvatureAndJerk) {
  for (const double dir : {0.0, 0.7, -2.0}) {
    const auto t = Line(0.3, dir, 200);
    EXPECT_NEAR(CurvatureMean(t), 0.0, 1e-6) << dir;
    EXPECT_NEAR(JerkRms(t), 0.0, 1e-9) << dir;
  }
  // A circle of radius 2 m has curvature 1/2; a speed step has jerk.
  std::vector<Cycle> circle;
  for (int i = 0; i < 300; ++i) {
    const double a = 0.01 * i;
    circle.push_back(Cycle::Sample(0.1 * i, {2 * std::cos(a), 2 * std::sin(a), a + M_PI / 2}, 0.2,
                                   0.1, false, 1.0));
  }
  EXPECT_NEAR(CurvatureMean(circle), 0.5, 1e-3);
  auto step = Line(0.3, 0.0, 50);
  for (size_t i = 25; i < step.size(); ++i) step[i].v = 0.1;
  EXPECT_GT(JerkRms(step), 1.0);
}

TEST(StandardMetrics, SplIsOneOnTheShortestPathAndSafetyCountsCloseSamples) {
  EXPECT_DOUBLE_EQ(Spl(true, 12.5, 12.5), 1.0);
  EXPECT_DOUBLE_EQ(Spl(true, 10.0, 20.0), 0.5);
  EXPECT_DOUBLE_EQ(Spl(false, 10.0, 10.0), 0.0);
  EXPECT_DOUBLE_EQ(Spl(true, 0.0, 10.0), 0.0);  // no shortest path known
  auto t = Line(0.2, 0.0, 10);
  t[3].clearance = 0.05;
  t[4].clearance = 0.099;
  EXPECT_DOUBLE_EQ(SafetyShare(t, 0.1), 0.2);
  EXPECT_DOUBLE_EQ(SafetyShare({}, 0.1), 0.0);
}

}  // namespace
}  // namespace imaginav::sim

namespace imaginav::sim {
namespace {

TEST(MetricTable, EveryColumnIsDefinedInTheDocs) {
  const std::string doc = testing::ReadSource("docs/metrics.md");
  ASSERT_FALSE(doc.empty());
  for (const auto& m : EpisodeMetrics()) {
    EXPECT_NE(doc.find("| `" + m.column + "` |"), std::string::npos) << m.column;
    for (const auto& s : m.summaries)
      EXPECT_NE(doc.find("`" + s.row + "`"), std::string::npos) << s.row;
  }
  for (const auto& c : TrajectoryColumns())
    EXPECT_NE(doc.find("`" + c.name + "`"), std::string::npos) << c.name;
}

}  // namespace
}  // namespace imaginav::sim

namespace imaginav::sim {
namespace {

// An episode figure's title says how it ended and where the robot stopped: a timeout does not
// look like a success.
TEST(EpisodeFigure, TheTitleNamesTheOutcomeAndTheFinalPose) {
  EpisodeResult r;
  r.reason = EndReason::kTimeout;
  r.duration = 8.0;
  r.start = {1.0, 2.0, 0.0};
  EXPECT_EQ(EpisodeTitle("scenario8", "p1", "oracle", r),
            "scenario8 p1, oracle: timeout after 8.0 s; final pose (1.00, 2.00, 0 deg)");
  r.reason = EndReason::kGoalReached;
  r.trajectory.push_back(Cycle::Sample(51.1, {3.25, -1.5, M_PI / 2}, 0.0, 0.0, false, 0.2));
  r.duration = 51.1;
  EXPECT_EQ(EpisodeTitle("room", "p2", "", r),
            "room p2: goal reached after 51.1 s; final pose (3.25, -1.50, 90 deg)");
  r.reason = EndReason::kNoPath;
  EXPECT_NE(EpisodeTitle("room", "p2", "none", r).find("no path after"), std::string::npos);
}

// On a small room the title still fits the figure: two lines, nothing drawn in the last pixels
// of either.
TEST(EpisodeFigure, TheTitleFitsASmallRoomsFigure) {
  const world::Map map =
      world::Map::Load(imaginav::testing::SourcePath("maps/generated/train/train0000.yaml"));
  EpisodeResult r;
  r.reason = EndReason::kTimeout;
  r.duration = 123.4;
  r.start = map.paths()[0].start;
  const cv::Mat f = EpisodeFigure(map, map.paths()[0], r, "a-rather-long-agent-name-of-a-user");
  ASSERT_LT(f.cols, 800);
  const cv::Mat band = f(cv::Rect(f.cols - 6, 0, 6, 56));
  cv::Mat gray;
  cv::cvtColor(band, gray, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::countNonZero(gray < 250), 0) << "the title runs into the figure's right edge";
  // The second line holds the final pose: the band under the first line is not blank.
  cv::Mat second;
  cv::cvtColor(f(cv::Rect(0, 34, f.cols / 2, 22)), second, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(second < 128), 0);
}

}  // namespace
}  // namespace imaginav::sim
