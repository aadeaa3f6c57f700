#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "sensing/egocentric.h"
#include "sensing/semantic_laser.h"
#include "test_util.h"

namespace imaginav::sensing {
namespace {

using world::Map;

// A pose inside bounds whose robot disk touches no leg or wall.
Pose2 RandomFreePose(const Map& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ux(m.bounds().min.x(), m.bounds().max.x());
  std::uniform_real_distribution<double> uy(m.bounds().min.y(), m.bounds().max.y());
  std::uniform_real_distribution<double> ua(-M_PI, M_PI);
  for (;;) {
    const Pose2 p{ux(rng), uy(rng), ua(rng)};
    if (m.ObstacleDistance(p.position()) > 0.105) return p;
  }
}

// Poses near objects, where most beams return, plus uniform ones.
Pose2 RandomPoseNearObject(const Map& m, std::mt19937_64& rng) {
  std::uniform_int_distribution<size_t> uo(0, m.objects().size() - 1);
  std::uniform_real_distribution<double> u(-2.0, 2.0), ua(-M_PI, M_PI);
  for (;;) {
    const Point2 c = m.objects()[uo(rng)].pose.position();
    const Pose2 p{c.x() + u(rng), c.y() + u(rng), ua(rng)};
    if (m.bounds().Contains(p.position()) && m.ObstacleDistance(p.position()) > 0.105) return p;
  }
}

TEST(SemanticLaser, AcceleratedEqualsBruteForceOn10000Poses) {
  std::mt19937_64 rng(42);
  int poses = 0, hits = 0;
  for (const char* file : testing::kAllMaps) {
    const Map m = Map::Load(testing::SourcePath(file));
    const SemanticLaser laser(m);
    for (int i = 0; i < 1250; ++i, ++poses) {
      const Pose2 p = i % 4 ? RandomPoseNearObject(m, rng) : RandomFreePose(m, rng);
      std::mt19937_64 ra(i), rb(i);
      const Scan a = laser.Cast(p, &ra), b = laser.CastBruteForce(p, &rb);
      ASSERT_EQ(a.beams.size(), b.beams.size());
      for (size_t k = 0; k < a.beams.size(); ++k) {
        const Beam &x = a.beams[k], &y = b.beams[k];
        ASSERT_EQ(x.kind, y.kind) << file << " pose " << i << " beam " << k;
        ASSERT_EQ(x.index, y.index) << file << " pose " << i << " beam " << k;
        ASSERT_EQ(x.type_id, y.type_id);
        if (std::isfinite(x.range)) {
          ASSERT_NEAR(x.range, y.range, 1e-9);
          ++hits;
        } else {
          ASSERT_EQ(x.range, y.range);
        }
      }
    }
  }
  EXPECT_EQ(poses, 10000);
  EXPECT_GT(hits, 100000);  // the comparison exercised many returns
}

TEST(SemanticLaser, GridWalkEqualsBruteForceForSingleRaysAndPartialFov) {
  std::mt19937_64 rng(9);
  LaserOptions partial;
  partial.fov = 1.5 * M_PI;
  partial.angle_min = -0.75 * M_PI;
  partial.beams = 271;
  std::uniform_real_distribution<double> ua(-M_PI, M_PI), ur(0.5, 12.0);
  for (const char* file : testing::kAllMaps) {
    const Map m = Map::Load(testing::SourcePath(file));
    const SemanticLaser laser(m, partial);
    for (int i = 0; i < 100; ++i) {
      const Pose2 p = RandomPoseNearObject(m, rng);
      const Scan a = laser.Cast(p, nullptr), b = laser.CastBruteForce(p, nullptr);
      for (size_t k = 0; k < a.beams.size(); ++k) {
        ASSERT_EQ(a.beams[k].index, b.beams[k].index) << file << " " << i << " " << k;
        ASSERT_EQ(a.beams[k].range, b.beams[k].range);
      }
      // Long single rays, also from outside the room.
      for (int r = 0; r < 20; ++r) {
        const double ang = ua(rng), tmax = ur(rng);
        const Point2 d(std::cos(ang), std::sin(ang));
        const Point2 o = r % 5 ? p.position() : Point2(-8.0, 3.0);
        const RayHit x = laser.Ray(o, d, tmax), y = laser.RayBruteForce(o, d, tmax);
        ASSERT_EQ(x.primitive, y.primitive);
        if (x.primitive >= 0) {
          ASSERT_EQ(x.t, y.t);
        }
      }
    }
  }
}

// One table2 (legs r = 0.15 at (+-0.7, +-0.7), round top r = 1.4) in an open room.
Map OneTable(const Pose2& pose) {
  const world::Catalog cat = world::Catalog::Load(testing::SourcePath("maps/objects.yaml"));
  return Map::FromParts("one", {{-10, -10}, {10, 10}}, {}, cat, {{"table2", pose}});
}

TEST(SemanticLaser, BeamAtKnownLegHitsAtAnalyticRange) {
  const Map m = OneTable({0, 0, 0});
  LaserOptions o;
  o.noise_sigma = 0.0;
  o.beams = 1;
  const SemanticLaser laser(m, o);
  // From (3, 0.7) heading -x, the beam runs along y = 0.7 through leg centre (0.7, 0.7).
  const Scan s = laser.Cast({3.0, 0.7, M_PI}, nullptr);
  ASSERT_EQ(s.beams[0].kind, HitKind::kObject);
  EXPECT_EQ(s.beams[0].index, 0);
  EXPECT_EQ(s.beams[0].type_id, 2);
  EXPECT_EQ(s.beams[0].cls, world::ObjectClass::kTable);
  EXPECT_NEAR(s.beams[0].range, 3.0 - 0.7 - 0.15, 1e-12);
  // Off-centre by d: range = dx - sqrt(r^2 - d^2).
  const double d = 0.1;
  const Scan s2 = laser.Cast({3.0, 0.7 + d, M_PI}, nullptr);
  EXPECT_NEAR(s2.beams[0].range, 3.0 - 0.7 - std::sqrt(0.15 * 0.15 - d * d), 1e-12);
  // A box wall at a known distance.
  const Map w = Map::FromParts("w", {{-10, -10}, {10, 10}}, {world::Shape::Box(2, -1, 3, 1)},
                               m.catalog(), {});
  const SemanticLaser lw(w, o);
  const Scan s3 = lw.Cast({0.5, 0.2, 0.0}, nullptr);
  EXPECT_EQ(s3.beams[0].kind, HitKind::kWall);
  EXPECT_NEAR(s3.beams[0].range, 1.5, 1e-12);
}

TEST(SemanticLaser, TopsAreInvisibleAndNoReturnIsInfinite) {
  const Map m = OneTable({0, 0, 0});
  LaserOptions o;
  o.noise_sigma = 0.0;
  o.beams = 1;
  o.range_max = 8.0;
  const SemanticLaser laser(m, o);
  // Along y = 0 the beam crosses the round top (r = 1.4) between the legs: no return at all.
  const Scan s = laser.Cast({3.0, 0.0, M_PI}, nullptr);
  EXPECT_EQ(s.beams[0].kind, HitKind::kNone);
  EXPECT_EQ(s.beams[0].range, HUGE_VAL);
  EXPECT_EQ(s.beams[0].index, -1);
  // Under the table the robot still sees the legs around it.
  LaserOptions full;
  full.noise_sigma = 0.0;
  const SemanticLaser l360(m, full);
  int legs_hit = 0;
  for (const auto& b : l360.Cast({0, 0, 0}, nullptr).beams) legs_hit += b.kind == HitKind::kObject;
  EXPECT_GT(legs_hit, 20);
}

TEST(SemanticLaser, RangeLimitsAndNoise) {
  const Map m = OneTable({0, 0, 0});
  LaserOptions o;
  o.beams = 1;
  o.noise_sigma = 0.0;
  const SemanticLaser laser(m, o);
  // Leg beyond range_max (3.5 m): no return.
  EXPECT_EQ(laser.Cast({4.5, 0.7, M_PI}, nullptr).beams[0].range, HUGE_VAL);
  // Closer than range_min (0.12 m): -Inf, still labelled.
  const Beam near = laser.Cast({0.9, 0.7, M_PI}, nullptr).beams[0];
  EXPECT_EQ(near.range, -HUGE_VAL);
  EXPECT_EQ(near.kind, HitKind::kObject);
  // Noise: seeded, zero-mean with the configured sigma.
  o.noise_sigma = 0.01;
  const SemanticLaser noisy(m, o);
  std::mt19937_64 r1(5), r2(5);
  double sum = 0, sum2 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double a = noisy.Cast({3.0, 0.7, M_PI}, &r1).beams[0].range;
    const double b = noisy.Cast({3.0, 0.7, M_PI}, &r2).beams[0].range;
    ASSERT_EQ(a, b);
    sum += a - 2.15;
    sum2 += (a - 2.15) * (a - 2.15);
  }
  EXPECT_NEAR(sum / n, 0.0, 0.001);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.001);
}

TEST(SemanticLaser, BeamAnglesFollowOptions) {
  const Map m = OneTable({0, 0, 0});
  LaserOptions o;
  const SemanticLaser full(m, o);
  const Scan s = full.Cast({5, 5, 0.3}, nullptr);
  ASSERT_EQ(s.beams.size(), 360u);
  EXPECT_DOUBLE_EQ(s.beams[0].angle, 0.0);
  EXPECT_NEAR(s.beams[359].angle, 2 * M_PI * 359 / 360, 1e-12);
  o.beams = 5;
  o.fov = M_PI;
  o.angle_min = -M_PI / 2;
  const SemanticLaser half(m, o);
  const Scan h = half.Cast({5, 5, 0}, nullptr);
  EXPECT_NEAR(h.beams[4].angle, M_PI / 2, 1e-12);
}

TEST(SemanticLaser, OptionsAreValidated) {
  const Map m = OneTable({0, 0, 0});
  LaserOptions o;
  o.range_min = 4.0;
  EXPECT_THROW(SemanticLaser laser(m, o), ValidationError);
  o = {};
  o.beams = 0;
  EXPECT_THROW(SemanticLaser laser(m, o), ValidationError);
  o = {};
  o.noise_sigma = NAN;
  EXPECT_THROW(SemanticLaser laser(m, o), ValidationError);
}

}  // namespace
}  // namespace imaginav::sensing

namespace imaginav::sensing {
namespace {

// The ROS LaserScan form of a scan (single-precision ranges, class codes) gives the same
// observation as the scan itself, on 200 poses near objects.
TEST(LaserScanFields, TheRoundTripKeepsTheObservation) {
  const world::Map m = world::Map::Load(testing::SourcePath("maps/test/scenario8.yaml"));
  const SemanticLaser laser(m);
  std::mt19937_64 rng(3);
  int returns = 0;
  for (int k = 0; k < 200; ++k) {
    const Pose2 pose = RandomPoseNearObject(m, rng);
    const Scan scan = laser.Cast(pose, &rng);
    const LaserScanFields f = ToLaserScanFields(scan);
    ASSERT_EQ(f.ranges.size(), scan.beams.size());
    for (size_t i = 0; i < f.ranges.size(); ++i) {
      const Beam& b = scan.beams[i];
      EXPECT_EQ(f.intensities[i], b.kind == HitKind::kNone              ? 0.f
                                  : b.kind == HitKind::kWall            ? 1.f
                                  : b.cls == world::ObjectClass::kChair ? 2.f
                                                                        : 3.f);
      returns += b.valid();
    }
    const Scan back = ScanFromLaserScan(f, pose, "test");
    for (size_t i = 0; i < back.beams.size(); ++i) {
      EXPECT_NEAR(back.beams[i].angle, scan.beams[i].angle, 1e-6);
      EXPECT_EQ(back.beams[i].kind, scan.beams[i].kind);
    }
    const Grid8 a = ObservationGrid(scan), b = ObservationGrid(back);
    int differ = 0;
    for (size_t i = 0; i < a.size(); ++i) differ += a.data()[i] != b.data()[i];
    EXPECT_EQ(differ, 0) << "pose " << k;
  }
  EXPECT_GT(returns, 200 * 50);  // most beams return near objects
}

TEST(LaserScanFields, BadScansAreRefusedNamingTheField) {
  LaserScanFields f;
  f.angle_increment = 0.1;
  f.range_min = 0.1;
  f.range_max = 3.5;
  f.ranges = {1.0f, INFINITY, 2.0f};
  f.intensities = {1.f, 0.f, 3.f};
  EXPECT_NO_THROW(ScanFromLaserScan(f, {}, "scan"));
  auto refused = [&](LaserScanFields g, const std::string& field) {
    try {
      ScanFromLaserScan(g, {}, "scan");
      ADD_FAILURE() << "accepted a scan with a bad " << field;
    } catch (const ValidationError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  LaserScanFields g = f;
  g.intensities.pop_back();
  refused(g, "intensities");
  g = f;
  g.intensities[2] = 7.f;
  refused(g, "intensities[2]");
  g = f;
  g.intensities[0] = 0.f;  // a return without a class
  refused(g, "intensities[0]");
  g = f;
  g.ranges.clear();
  g.intensities.clear();
  refused(g, "ranges");
  g = f;
  g.range_max = 0.0;
  refused(g, "range_max");
  // Beyond range_max is no return; below range_min and NaN are too close (no free ray).
  g = f;
  g.ranges = {9.0f, 0.05f, NAN};
  g.intensities = {1.f, 2.f, 3.f};
  const Scan s = ScanFromLaserScan(g, {}, "scan");
  EXPECT_EQ(s.beams[0].range, HUGE_VAL);
  EXPECT_EQ(s.beams[0].kind, HitKind::kNone);
  EXPECT_EQ(s.beams[1].range, -HUGE_VAL);
  EXPECT_EQ(s.beams[2].range, -HUGE_VAL);
}

}  // namespace
}  // namespace imaginav::sensing
