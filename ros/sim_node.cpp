// imaginav-ros-sim MAP: the project's simulated semantic laser as ROS topics, so that the
// imagination node (and move_base, for whoever has it) can be tried without a robot. It
// publishes /scan (class codes in intensities), /tf (map -> odom -> base_link), /odom and /map
// (the true footprints, latched), in wall-clock time:
//   ~drive path     the project's own episode drives the robot along the map path ~path with
//                   ~agent (none: the laser alone), paced to wall time by ~speed; its global and
//                   local plans on /global_plan and /local_plan; the node exits when it ends
//   ~drive cmd_vel  the robot starts at the path's start and follows geometry_msgs/Twist on
//                   cmd_vel (zero after 0.5 s without one); it stops at a contact instead of
//                   entering a wall or a leg
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "core/error.h"
#include "imagination/agent.h"
#include "ros/ros_util.h"
#include "sensing/semantic_laser.h"
#include "sim/bag_recorder.h"
#include "sim/episode.h"
#include "sim/episode_config.h"
#include "sim/robot.h"
#include "world/map.h"
#include "world/raster.h"

using namespace imaginav;

namespace {

geometry_msgs::Quaternion Yaw(double theta) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(theta / 2.0);
  q.w = std::cos(theta / 2.0);
  return q;
}

geometry_msgs::TransformStamped Transform(const std::string& parent, const std::string& child,
                                          const ros::Time& stamp, const Pose2& p) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = p.x;
  t.transform.translation.y = p.y;
  t.transform.rotation = Yaw(p.theta);
  return t;
}

// Publishes what the robot senses and where it is; shared by both drive modes.
class Publisher : public sim::EpisodeObserver {
 public:
  Publisher(ros::NodeHandle& nh, ros::Time start) : start_(start) {
    scan_ = nh.advertise<sensor_msgs::LaserScan>("scan", 10);
    tf_ = nh.advertise<tf2_msgs::TFMessage>("tf", 50);
    odom_ = nh.advertise<nav_msgs::Odometry>("odom", 10);
    map_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    global_ = nh.advertise<nav_msgs::Path>("global_plan", 2);
    local_ = nh.advertise<nav_msgs::Path>("local_plan", 2);
  }
  ros::Time Stamp(double t) const { return start_ + ros::Duration(t); }
  void SetStart(ros::Time start) { start_ = start; }

  void OnStart(const world::Map& map, const Grid8& walls) override {
    map_.publish(rosutil::OccupancyMsg(walls, sim::TrueOccupancy(map, walls), start_, "map"));
  }
  void OnScan(double t, const sensing::Scan& scan) override {
    const sensing::LaserScanFields f = sensing::ToLaserScanFields(scan);
    sensor_msgs::LaserScan m;
    m.header.stamp = Stamp(t);
    m.header.frame_id = "base_link";
    m.angle_min = static_cast<float>(f.angle_min);
    m.angle_increment = static_cast<float>(f.angle_increment);
    m.angle_max = static_cast<float>(f.angle_min + (f.ranges.size() - 1.0) * f.angle_increment);
    m.range_min = static_cast<float>(f.range_min);
    m.range_max = static_cast<float>(f.range_max);
    m.ranges = f.ranges;
    m.intensities = f.intensities;
    // The pose of the scan's own instant first, so that a listener finds it.
    Pose(t, scan.pose, scan.pose, 0.0, 0.0);
    scan_.publish(m);
  }
  void OnGlobalPlan(double t, const std::vector<Point2>& path, bool /*fallback*/) override {
    std::vector<Pose2> poses;
    poses.reserve(path.size());
    for (const Point2& q : path) poses.push_back({q.x(), q.y(), 0.0});
    global_.publish(PathMsg(t, poses));
  }
  void OnCycle(double t, const sim::Cycle& c) override {
    Pose(t, c.pose, c.odom, c.robot_v, c.robot_w);
    local_.publish(PathMsg(t, c.local_plan));
  }
  nav_msgs::Path PathMsg(double t, const std::vector<Pose2>& poses) const {
    nav_msgs::Path p;
    p.header.stamp = Stamp(t);
    p.header.frame_id = "map";
    for (const Pose2& q : poses) {
      geometry_msgs::PoseStamped s;
      s.header = p.header;
      s.pose.position.x = q.x;
      s.pose.position.y = q.y;
      s.pose.orientation = Yaw(q.theta);
      p.poses.push_back(s);
    }
    return p;
  }
  // map -> odom -> base_link (odom the believed pose) and the odometry, unless already sent
  // for this instant.
  void Pose(double t, const Pose2& truth, const Pose2& odom, double v, double w) {
    if (t == last_pose_t_) return;
    last_pose_t_ = t;
    const ros::Time stamp = Stamp(t);
    const double dth = truth.theta - odom.theta, c = std::cos(dth), s = std::sin(dth);
    const Pose2 map_odom{truth.x - (c * odom.x - s * odom.y), truth.y - (s * odom.x + c * odom.y),
                         dth};
    tf2_msgs::TFMessage tf;
    tf.transforms = {Transform("map", "odom", stamp, map_odom),
                     Transform("odom", "base_link", stamp, odom)};
    tf_.publish(tf);
    nav_msgs::Odometry o;
    o.header.stamp = stamp;
    o.header.frame_id = "odom";
    o.child_frame_id = "base_link";
    o.pose.pose.position.x = odom.x;
    o.pose.pose.position.y = odom.y;
    o.pose.pose.orientation = Yaw(odom.theta);
    o.twist.twist.linear.x = v;
    o.twist.twist.angular.z = w;
    odom_.publish(o);
  }

 private:
  ros::Time start_;
  ros::Publisher scan_, tf_, odom_, map_, global_, local_;
  double last_pose_t_ = -HUGE_VAL;
};

struct SimOptions {
  std::string map, path = "p1", drive = "path", agent = "none";
  std::string models_dir = std::string(IMAGINAV_SOURCE_DIR) + "/models";
  double speed = 1.0;  // simulated seconds per wall second
  int seed = 1;

  // The node's parameters (docs/ros.md), declared once (core/options.h).
  void Declare(OptionTable& t) {
    t.Enum("path", path, {}, "the map path (its start; with ~drive path, its goals)")
        .Enum("drive", drive, {"path", "cmd_vel"},
              "how the robot moves (path: the project's episode drives it; cmd_vel: it follows "
              "geometry_msgs/Twist)")
        .Enum("agent", agent, {},
              "with ~drive path: the agent of the episode, built in, a model or a preset "
              "(agents/NAME.yaml beside ~models_dir)")
        .Enum("models_dir", models_dir, {}, "model agents' folder")
        .Number("speed", speed, "", Range::AboveAtMost(0.0, 100.0),
                "simulated seconds per wall second")
        .Integer("seed", seed, Range::Closed(0, 2147483647), "laser noise seed");
  }
};

// Sleeps until simulated time t is due on the wall clock.
void Pace(const ros::WallTime& start, double t, double speed) {
  const ros::WallTime due = start + ros::WallDuration(t / speed);
  const ros::WallTime now = ros::WallTime::now();
  if (due > now) (due - now).sleep();
}

int DrivePath(ros::NodeHandle& nh, const SimOptions& o, const world::Map& map,
              const world::MapPath& path) {
  sim::EpisodeOptions eo;
  eo.seed = static_cast<unsigned long long>(o.seed);
  sim::ApplyAgentPreset(o.agent, o.models_dir, eo, nullptr, "parameter", "~agent");
  const auto agent =
      imagination::MakeAgent(o.agent, eo.Resolve().agent, o.models_dir, "parameter", "~agent");
  sim::Episode episode(map, path, *agent, eo);
  Publisher pub(nh, ros::Time::now());
  ros::Duration(0.5).sleep();  // let subscribers connect before the first scan
  const ros::WallTime start = ros::WallTime::now();
  pub.SetStart(ros::Time::now());
  episode.AddObserver(&pub);
  const double dt = 1.0 / episode.options().control_rate;
  long cycle = 0;
  while (ros::ok() && episode.Step()) {
    ++cycle;
    Pace(start, static_cast<double>(cycle) * dt, o.speed);
    ros::spinOnce();
  }
  const sim::EpisodeResult r = episode.Finish();
  ROS_INFO("imaginav-ros-sim: %s %s %s: %s after %.1f s, %.2f m", map.name().c_str(),
           path.name.c_str(), agent->name().c_str(), sim::EndReasonName(r.reason), r.duration,
           r.path_length);
  return 0;
}

int DriveCmdVel(ros::NodeHandle& nh, const SimOptions& o, const world::Map& map,
                const world::MapPath& path) {
  const sim::EpisodeOptions defaults;
  const sim::EpisodeOptions eo = defaults.Resolve();
  sim::DiffDrive robot(path.start, eo.robot);
  const sensing::SemanticLaser laser(map, eo.laser);
  std::mt19937_64 rng(static_cast<unsigned long long>(o.seed));
  Publisher pub(nh, ros::Time::now());
  pub.OnStart(map, world::MapGrid(map, 0.05));
  ros::Duration(0.5).sleep();
  pub.SetStart(ros::Time::now());
  double v_cmd = 0.0, w_cmd = 0.0;
  ros::WallTime last_cmd;
  const ros::Subscriber sub = nh.subscribe<geometry_msgs::Twist>(
      "cmd_vel", 5, [&](const geometry_msgs::Twist::ConstPtr& m) {
        v_cmd = m->linear.x;
        w_cmd = m->angular.z;
        last_cmd = ros::WallTime::now();
      });
  const double dt = 1.0 / eo.control_rate;
  const long scan_every = std::max(1L, std::lround(eo.control_rate / eo.scan_rate));
  const ros::WallTime start = ros::WallTime::now();
  for (long cycle = 0; ros::ok(); ++cycle) {
    const double t = static_cast<double>(cycle) * dt;
    ros::spinOnce();
    if ((ros::WallTime::now() - last_cmd).toSec() > 0.5) v_cmd = w_cmd = 0.0;
    if (cycle % scan_every == 0) pub.OnScan(t, laser.Cast(robot.pose(), &rng));
    pub.Pose(t, robot.pose(), robot.pose(), robot.v(), robot.w());
    const sim::DiffDrive before = robot;
    robot.Step(v_cmd, w_cmd, dt);
    if (sim::Collides(map, robot.pose().position(), eo.robot.radius)) robot = before;
    Pace(start, t + dt, o.speed);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "imaginav_sim");
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);
  for (size_t i = 1; i < args.size(); ++i)
    if (args[i] == "--help" || args[i] == "-h") {
      std::printf(
          "imaginav-ros-sim MAP: the project's semantic laser and robot as ROS 1 topics.\n"
          "Publishes /scan (class codes in intensities), /tf (map -> odom -> base_link), /odom,\n"
          "/map (latched) and, with ~drive path, /global_plan and /local_plan. Parameters:\n"
          "%s"
          "A bad parameter is one ROS_FATAL line and exit status 2.\n\n"
          "Example: imaginav-ros-sim maps/test/scenario8.yaml _path:=p4 _speed:=2\n",
          [] {
            SimOptions defaults;
            OptionTable t;
            defaults.Declare(t);
            return rosutil::ParamHelp(t.fields());
          }()
              .c_str());
      return 0;
    }
  ros::NodeHandle nh, p("~");
  SimOptions o;
  try {
    if (args.size() != 2)
      throw ValidationError("command line", "MAP", std::to_string(args.size() - 1) + " arguments",
                            "give one map file (imaginav-ros-sim MAP [_param:=value ...])");
    o.map = args[1];
    OptionTable params;
    o.Declare(params);
    rosutil::ParamFields(p, params.fields());
    rosutil::RefuseUnknownParams(p);
    const world::Map map = world::Map::Load(o.map);
    for (const auto& w : map.warnings()) ROS_WARN("imaginav-ros-sim: %s", w.c_str());
    const world::MapPath* path = map.FindPath(o.path);
    if (!path) throw ValidationError(o.map, "~path", o.path, "no such path in the map");
    return o.drive == "path" ? DrivePath(nh, o, map, *path) : DriveCmdVel(nh, o, map, *path);
  } catch (const InputError& e) {
    ROS_FATAL("imaginav-ros-sim: %s", e.what());
    return 2;
  }
}
