#include "sim/supervisor.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace imaginav::sim {
namespace {

using Verdict = ProgressMonitor::Verdict;

TEST(ProgressMonitor, KeepOutsAfterAStallThenStuck) {
  SupervisorOptions o;
  o.stall_timeout = 10;
  o.progress_timeout = 30;
  o.max_avoids = 2;
  ProgressMonitor m(o);
  EXPECT_EQ(m.Check(0.0, 5.0, true), Verdict::kProgress);
  EXPECT_EQ(m.Check(5.0, 4.95, true), Verdict::kWaiting);    // under 0.1 m closer: no progress
  EXPECT_EQ(m.Check(10.5, 4.95, false), Verdict::kWaiting);  // no plan: no keep-out
  EXPECT_EQ(m.Check(10.5, 4.95, true), Verdict::kKeepOut);
  EXPECT_EQ(m.Check(15.0, 4.95, true), Verdict::kWaiting);  // the stall clock restarted
  EXPECT_EQ(m.Check(21.0, 4.95, true), Verdict::kKeepOut);
  EXPECT_EQ(m.keepouts_this_goal(), 2);
  EXPECT_EQ(m.Check(40.0, 4.95, true), Verdict::kWaiting);  // budget spent, 19 s since
  EXPECT_EQ(m.Check(51.5, 4.95, true), Verdict::kStuck);
  m.NewGoal();
  EXPECT_EQ(m.keepouts_this_goal(), 0);
  EXPECT_EQ(m.keepouts(), 2);
  EXPECT_EQ(m.Check(52.0, 9.0, true), Verdict::kProgress);  // measured afresh
  EXPECT_EQ(m.Check(62.5, 9.0, true), Verdict::kKeepOut);
}

TEST(SafetyFilter, StopsOnlyMotionTowardARecentReturn) {
  SupervisorOptions o;
  const RobotDescription robot;
  SafetyFilter f(o, robot);
  const Pose2 pose{0, 0, 0};
  EXPECT_FALSE(f.Unsafe(pose, 0.22, 0.0));  // nothing seen yet
  f.AddScan(pose.position(), {{0.15, 0.0}, {3.0, 0.0}});
  ASSERT_EQ(f.recent().size(), 1u);  // only returns within 1 m are kept
  EXPECT_TRUE(f.Unsafe(pose, 0.22, 0.0));
  EXPECT_FALSE(f.Unsafe(pose, -0.22, 0.0));             // away from it
  EXPECT_FALSE(f.Unsafe({0, 0, M_PI / 2}, 0.22, 0.0));  // past it, not toward it
  SupervisorOptions off = o;
  off.safety_horizon = 0.0;
  SafetyFilter none(off, robot);
  none.AddScan(pose.position(), {{0.15, 0.0}});
  EXPECT_FALSE(none.Unsafe(pose, 0.22, 0.0));
  // Returns are forgotten after 10 scans.
  for (int i = 0; i < 10; ++i) f.AddScan(pose.position(), {});
  EXPECT_TRUE(f.recent().empty());
  EXPECT_FALSE(f.Unsafe(pose, 0.22, 0.0));
}

TEST(Recovery, TurnsInPlaceTowardTheTargetForItsCycles) {
  Recovery r(3);
  EXPECT_FALSE(r.active());
  r.Start();
  EXPECT_EQ(r.count(), 1);
  const Pose2 pose{0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(r.active());
    const planning::VelocityCommand c = r.Turn(pose, {0, 1, 0}, 2.84);  // target to the left
    EXPECT_EQ(c.v, 0.0);
    EXPECT_NEAR(c.w, 2.84, 1e-12);  // 2 * pi/2 clamped to w_max
  }
  EXPECT_FALSE(r.active());
  EXPECT_LT(r.Turn(pose, {0, -1, 0}, 1.0).w, 0.0);
}

TEST(Supervisor, PassesUsableCommandsAndRecoversFromTheRest) {
  const SupervisorOptions o;
  RobotDescription robot;
  Supervisor s(o, robot, 10.0);
  const Pose2 pose{0, 0, 0}, target{1, 0, 0};
  Supervisor::Supervision c = s.Supervise(pose, target, {0.2, 0.1, true});
  EXPECT_EQ(c.command.v, 0.2);
  EXPECT_EQ(c.command.w, 0.1);
  EXPECT_FALSE(c.replan);
  // A reversing command for a robot that cannot reverse starts a one-second recovery.
  c = s.Supervise(pose, target, {-0.1, 0.0, true});
  EXPECT_TRUE(c.replan);
  EXPECT_EQ(c.command.v, 0.0);
  EXPECT_EQ(s.recoveries(), 1);
  for (int i = 0; i < 9; ++i) {
    c = s.Supervise(pose, target, {0.2, 0.0, true});
    EXPECT_EQ(c.command.v, 0.0) << i;  // still recovering
    EXPECT_FALSE(c.replan);
  }
  EXPECT_EQ(s.Supervise(pose, target, {0.2, 0.0, true}).command.v, 0.2);
  // An infeasible command recovers too.
  EXPECT_TRUE(s.Supervise(pose, target, {0.2, 0.0, false}).replan);
  EXPECT_EQ(s.recoveries(), 2);
}

TEST(Supervisor, ASafetyStopHeldForASecondStartsARecovery) {
  const SupervisorOptions o;
  Supervisor s(o, RobotDescription{}, 10.0);
  const Pose2 pose{0, 0, 0}, target{1, 0, 0};
  s.AddScan(pose.position(), {{0.15, 0.0}});
  for (int i = 0; i < 9; ++i) {
    const Supervisor::Supervision c = s.Supervise(pose, target, {0.2, 0.0, true});
    EXPECT_EQ(c.command.v, 0.0);
    EXPECT_FALSE(c.replan) << i;
  }
  EXPECT_TRUE(s.Supervise(pose, target, {0.2, 0.0, true}).replan);
  EXPECT_EQ(s.safety_stops(), 10);
  EXPECT_EQ(s.recoveries(), 1);
}

TEST(Supervisor, OptionsAreValidated) {
  SupervisorOptions o;
  o.avoid_radius = 5;
  EXPECT_THROW(o.Validate(), ValidationError);
  o = {};
  o.max_avoids = -1;
  EXPECT_THROW(Supervisor(o, RobotDescription{}, 10.0), ValidationError);
}

}  // namespace
}  // namespace imaginav::sim
