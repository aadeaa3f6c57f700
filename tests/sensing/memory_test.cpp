#include "sensing/memory.h"

#include <gtest/gtest.h>

#include <random>

#include "sensing/egocentric.h"
#include "sensing/semantic_laser.h"
#include "test_util.h"

namespace imaginav::sensing {
namespace {

// A scan from `pose` with the given beams (angle relative to the heading, range, what it hit).
Scan HandScan(const Pose2& pose, std::vector<Beam> beams) {
  Scan s;
  s.pose = pose;
  s.beams = std::move(beams);
  return s;
}

Beam Return(double angle, double range, HitKind kind,
            world::ObjectClass cls = world::ObjectClass::kChair) {
  Beam b;
  b.angle = angle;
  b.range = range;
  b.kind = kind;
  b.cls = cls;
  return b;
}

TEST(SemanticMemory, RemembersAReturnWhereItWasSeenAfterTheRobotMoved) {
  SemanticMemory memory(4.0);
  // t = 0 at (0.025, 0.025), heading 0: a chair leg 1 m ahead, at lattice cell (20, 0).
  const Pose2 a{0.025, 0.025, 0.0};
  memory.Insert(HandScan(a, {Return(0.0, 1.0, HitKind::kObject)}), 0.0, a);
  // t = 3: the robot has driven 0.5 m and sees nothing (a beam backwards, no return).
  const Pose2 b{0.525, 0.025, 0.0};
  Beam none = Return(M_PI, HUGE_VAL, HitKind::kNone);
  Scan empty = HandScan(b, {none});
  empty.options.range_max = 0.2;
  memory.Insert(empty, 3.0, b);
  const Grid8 g = memory.Render(b, 3.0, 60);
  // Window origin: (10 - 30) x 0.05 = -1.0 in x, (0 - 30) x 0.05 = -1.5 in y.
  ASSERT_NEAR(g.origin().x(), -1.0, 1e-12);
  ASSERT_NEAR(g.origin().y(), -1.5, 1e-12);
  EXPECT_EQ(g.at(40, 30), kChair);  // x = 1.025 -> (1.025 + 1.0) / 0.05 = 40.5
  for (int ix = 20; ix < 40; ++ix) EXPECT_EQ(g.at(ix, 30), kFree) << ix;  // the ray from x = 0
  EXPECT_EQ(g.at(41, 30), kUnknown);
  EXPECT_EQ(g.at(40, 31), kUnknown);
  // The same window from the current scan alone knows nothing of the leg.
  EXPECT_EQ(ObservationGrid(empty, 60).at(40, 30), kUnknown);
}

TEST(SemanticMemory, ALaterFreeRayClearsARememberedReturnAndItForgetsAfterMemoryS) {
  SemanticMemory memory(4.0);
  const Pose2 a{0.025, 0.025, 0.0};
  memory.Insert(HandScan(a, {Return(0.0, 1.0, HitKind::kObject)}), 0.0, a);
  const Pose2 b{0.525, 0.025, 0.0};
  // t = 3.5: a wall 2 m ahead of the new pose; its ray crosses the remembered leg.
  memory.Insert(HandScan(b, {Return(0.0, 2.0, HitKind::kWall)}), 3.5, b);
  Grid8 g = memory.Render(b, 3.5, 60);
  EXPECT_EQ(g.at(40, 30), kFree);  // cleared
  EXPECT_EQ(g.at(50, 30), kFree);  // the wall at x = 2.525 lies outside the 60 x 60 window
  EXPECT_EQ(memory.Render(b, 3.5, 100).at(90, 50), kWall);  // origin -2.0: (2.525 + 2) / 0.05
  // Cells seen only at t = 0 (x in [0, 0.5)) are remembered until t = 4, then unknown.
  EXPECT_EQ(memory.Render(b, 4.0, 60).at(25, 30), kFree);
  EXPECT_EQ(memory.Render(b, 4.1, 60).at(25, 30), kUnknown);
  EXPECT_EQ(memory.Render(b, 4.1, 60).at(35, 30), kFree);  // seen again at t = 3.5
  EXPECT_EQ(memory.Render(b, 7.6, 60).at(35, 30), kUnknown);
}

TEST(SemanticMemory, WithinOneScanReturnsWinOverFreeAndTheLargerLabelWins) {
  SemanticMemory memory(1.0);
  const Pose2 p{0.025, 0.025, 0.0};
  // A beam ends on a wall in cell (10, 0); a second, longer beam at almost the same angle crosses
  // that cell as free, and a third ends there on a table.
  memory.Insert(HandScan(p, {Return(0.0, 0.5, HitKind::kWall), Return(1e-4, 1.0, HitKind::kWall),
                             Return(-1e-4, 0.51, HitKind::kObject, world::ObjectClass::kTable)}),
                0.0, p);
  const Grid8 g = memory.Render(p, 0.0, 60);
  EXPECT_EQ(g.at(40, 30), kTable);
  EXPECT_EQ(g.at(50, 30), kWall);
}

TEST(SemanticMemory, OneScanRendersAsItsObservationGrid) {
  const world::Catalog cat = world::Catalog::Load(testing::SourcePath("maps/objects.yaml"));
  const world::Map map = world::Map::FromParts(
      "room", {{-5, -5}, {5, 5}},
      {world::Shape::Box(-5.5, -5.5, -5, 5.5), world::Shape::Box(5, -5.5, 5.5, 5.5)}, cat,
      {{"table1", {1.2, 0.4, 0.3}}, {"chair1", {-0.9, -1.1, 2.0}}});
  const SemanticLaser laser(map);
  std::mt19937_64 rng(3);
  for (const Pose2& p : {Pose2{0.013, -0.31, 0.4}, Pose2{-2.2, 1.7, -2.0}}) {
    const Scan scan = laser.Cast(p, &rng);
    SemanticMemory memory(4.0);
    memory.Insert(scan, 10.0, p);
    for (int size : {60, 100}) {
      const Grid8 want = ObservationGrid(scan, size), got = memory.Render(p, 10.0, size);
      size_t differ = 0;
      for (size_t i = 0; i < want.size(); ++i) differ += want.data()[i] != got.data()[i];
      EXPECT_EQ(differ, 0u) << size;
    }
  }
}

TEST(SemanticMemory, CellsThatAliasOnTheTorusNeverReadAsEachOther) {
  SemanticMemory memory(10.0, 64);  // 3.2 m torus
  const Pose2 a{0.025, 0.025, 0.0};
  memory.Insert(HandScan(a, {Return(0.0, 1.0, HitKind::kObject)}), 0.0, a);
  // 3.2 m further on, the same slots hold other cells.
  const Pose2 b{3.225, 0.025, 0.0};
  memory.Insert(HandScan(b, {Return(0.0, 1.0, HitKind::kWall)}), 1.0, b);
  EXPECT_EQ(memory.Render(b, 1.0, 60).at(50, 30), kWall);
  EXPECT_EQ(memory.Render(a, 1.0, 60).at(50, 30), kUnknown);  // overwritten, not misread
}

// The torus index by bit mask (a power-of-two side) and by remainder (any other side) hold the
// same cells: a drive through a real room renders the same either way.
TEST(SemanticMemory, APowerOfTwoSideRendersAsAnyOtherSide) {
  const world::Map m = world::Map::Load(testing::SourcePath("maps/train/scenario4.yaml"));
  const SemanticLaser laser(m);
  std::mt19937_64 rng(7);
  SemanticMemory two(4.0, 256), other(4.0, 250);
  const Point2 a = m.bounds().min + 0.3 * (m.bounds().max - m.bounds().min);
  const Point2 b = m.bounds().min + 0.7 * (m.bounds().max - m.bounds().min);
  const double heading = std::atan2(b.y() - a.y(), b.x() - a.x());
  for (int i = 0; i < 40; ++i) {
    const Point2 p = a + (0.044 * i / (b - a).norm()) * (b - a);
    const Scan s = laser.Cast({p.x(), p.y(), heading}, &rng);
    two.Insert(s, 0.2 * i, s.pose);
    other.Insert(s, 0.2 * i, s.pose);
    for (int size : {60, 100})
      ASSERT_EQ(two.Render(s.pose, 0.2 * i, size).data(),
                other.Render(s.pose, 0.2 * i, size).data())
          << "scan " << i << ", window " << size;
  }
}

TEST(SemanticMemory, ADriftingPoseShiftsTheRememberedCells) {
  SemanticMemory memory(4.0);
  const Pose2 a{0.025, 0.025, 0.0};
  // The robot believes it is 0.1 m further in x than it is: the leg lands 0.1 m further.
  memory.Insert(HandScan(a, {Return(0.0, 1.0, HitKind::kObject)}), 0.0, {0.125, 0.025, 0.0});
  const Grid8 g = memory.Render(a, {0.125, 0.025, 0.0}, 0.0, 60);
  EXPECT_EQ(g.at(50, 30), kChair);  // the truth's window, the belief's offsets: unchanged
  const Grid8 seen_true = memory.Render(a, a, 0.0, 60);  // read as if the belief were true
  EXPECT_EQ(seen_true.at(52, 30), kChair);
}

TEST(OdometryDrift, GrowsWithTheDistanceDrivenAndIsExactWithoutNoise) {
  std::mt19937_64 rng(1);
  OdometryDrift exact(0.0, {0, 0, 0}, rng);
  EXPECT_EQ(exact.Update({1.0, 0.5, 0.2}).x, 1.0);
  OdometryDrift drift(0.03, {0, 0, 0}, rng);
  Pose2 believed;
  for (int i = 1; i <= 100; ++i) believed = drift.Update({0.01 * i, 0.0, 0.0});  // 1 m straight
  EXPECT_NEAR(std::abs(believed.theta), 0.03, 1e-9);
  // The position error is about 3 cm (the heading error bends the path a little more).
  const double err = std::hypot(believed.x - 1.0, believed.y);
  EXPECT_GT(err, 0.02);
  EXPECT_LT(err, 0.05);
}

// The builder the episode and the ROS node share: the kind scan is the current scan's window,
// the kind memory the memory of every scan added, rendered at the pose.
TEST(ObservationBuilder, BuildsTheObservationItsSpecNames) {
  const Pose2 a{0.025, 0.025, 0.0}, b{0.525, 0.025, 0.0};
  const Scan first = HandScan(a, {Return(0.0, 1.0, HitKind::kObject)});
  Scan empty = HandScan(b, {Return(M_PI, HUGE_VAL, HitKind::kNone)});
  empty.options.range_max = 0.2;
  ObservationSpec scan_spec;
  scan_spec.size = 100;
  ObservationBuilder scan(scan_spec);
  scan.Add(first, 0.0, a);
  scan.Add(empty, 3.0, b);
  EXPECT_EQ(scan.Observe(empty, 3.0).data(), ObservationGrid(empty, 100).data());
  ObservationSpec memory_spec{ObservationKind::kMemory, 60, 4.0};
  ObservationBuilder memory(memory_spec);
  SemanticMemory reference(4.0);
  for (auto [s, t] : {std::pair<const Scan*, double>{&first, 0.0}, {&empty, 3.0}}) {
    memory.Add(*s, t, s->pose);
    reference.Insert(*s, t, s->pose);
  }
  const Grid8 g = memory.Observe(empty, 3.0);
  EXPECT_EQ(g.data(), reference.Render(b, 3.0, 60).data());
  EXPECT_EQ(g.width(), 60);
  EXPECT_EQ(g.at(40, 30), kChair);  // seen 3 s ago, 1 m ahead of the first pose
  memory.Clear();
  EXPECT_EQ(memory.Observe(empty, 3.0).at(40, 30), kUnknown);
}

TEST(ObservationSpec, ValidatesItsFields) {
  ObservationSpec s;
  EXPECT_NO_THROW(s.Validate("m.yaml", "observation"));
  s.size = 80;
  EXPECT_THROW(s.Validate("m.yaml", "observation"), ValidationError);
  s = {ObservationKind::kMemory, 60, 0.0};
  try {
    s.Validate("m.yaml", "observation");
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("observation.memory_s"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseObservationKind("history", "m.yaml", "observation.kind"), ValidationError);
}

}  // namespace
}  // namespace imaginav::sensing
