// imaginav-ros-imagination: the imagination unit as a ROS 1 node. It reads the semantic laser
// (sensor_msgs/LaserScan on `scan`, the class of each beam in `intensities`: 0 no return, 1 wall,
// 2 chair, 3 table) and the pose of the scan's frame in the map frame from tf, builds the
// observation the agent declares (the current scan, or the semantic memory of the last seconds)
// with the same code as the episode, and publishes the post-processed window on `imagination`
// (nav_msgs/OccupancyGrid: 100 imagined, 0 free under the mask, -1 unknown), stamped with the
// scan's time. docs/ros.md lists the parameters.
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "core/error.h"
#include "imagination/agent.h"
#include "mapping/fused_map.h"
#include "ros/ros_util.h"
#include "sensing/egocentric.h"
#include "sensing/memory.h"
#include "sensing/semantic_laser.h"
#include "sim/episode_config.h"

using namespace imaginav;

namespace {

struct NodeOptions {
  std::string model = "unet60ext";
  std::string models_dir = std::string(IMAGINAV_SOURCE_DIR) + "/models";
  imagination::AgentOptions agent;  // its post-processing and precision: ~postprocess, ~precision
  double rate = 0.0;                // imagination steps per second of scan time; 0: every scan
  std::string map_frame = "map", base_frame = "base_link";
  double tf_timeout = 0.2;  // [s]
  bool publish_mask = false, publish_fused = false;
  double fused_size = 10.0;  // side of the fused map's window around the robot [m]

  // The node's parameters (docs/ros.md), declared once (core/options.h); the agent's come from
  // AgentOptions' declarations under the names of AgentParams().
  void Declare(OptionTable& t) {
    t.Enum("model", model, {}, "agent: a model NAME of ~models_dir, dilate, oracle or a preset")
        .Enum("models_dir", models_dir, {}, "the models' folder")
        .Enum("postprocess", agent.imaginer.postprocess, imagination::PostProcessingNames(),
              "post-processing")
        .Enum("precision", agent.imaginer.precision, imagination::PrecisionNames(),
              "network arithmetic")
        .Number("rate", rate, "Hz", Range::Closed(0.0, 100.0),
                "imagination steps per second of scan time (0: every scan)")
        .Enum("map_frame", map_frame, {}, "the fixed frame")
        .Enum("base_frame", base_frame, {}, "the scan's frame when its header names none")
        .Number("tf_timeout", tf_timeout, "s", Range::Closed(0.0, 10.0),
                "how long to wait for the scan's pose")
        .Bool("publish_mask", publish_mask, "also publish imagination_mask")
        .Bool("publish_fused", publish_fused, "also publish fused_map")
        .Number("fused_size", fused_size, "m", Range::Closed(1.0, 200.0),
                "side of the fused_map window");
  }
};

// The agent's declared options the node takes, each under its parameter's name.
const std::map<std::string, std::string>& AgentParams() {
  static const std::map<std::string, std::string> params = {{"imaginer.threshold", "threshold"},
                                                            {"imaginer.erode", "erode"},
                                                            {"imaginer.threads", "threads"},
                                                            {"dilate_radius", "dilate_radius"}};
  return params;
}

std::vector<OptionField> AgentFields(imagination::AgentOptions& agent) {
  std::vector<OptionField> fields;
  OptionTable t;
  agent.Declare(t);
  for (OptionField& f : t.fields())
    if (AgentParams().count(f.name)) fields.push_back(std::move(f));
  return fields;
}

// "~model, ..., ~threshold, ...": every parameter, for --help.
std::string ParamList() {
  NodeOptions o;
  OptionTable node;
  o.Declare(node);
  return rosutil::ParamList(node.fields()) + ", " +
         rosutil::ParamList(AgentFields(o.agent), AgentParams());
}

NodeOptions ReadOptions(const ros::NodeHandle& p) {
  NodeOptions o;
  OptionTable node;
  o.Declare(node);
  rosutil::ParamFields(p, node.fields());
  rosutil::ParamFields(p, AgentFields(o.agent), AgentParams());
  rosutil::RefuseUnknownParams(p);
  // An agent preset (agents/NAME.yaml beside ~models_dir) sets its imagination options under
  // the parameters given.
  std::map<std::string, std::string> param_of = AgentParams();
  param_of["postprocess"] = "postprocess";
  param_of["precision"] = "precision";
  sim::ApplyAgentPresetToImagination(
      o.model, o.models_dir, o.agent,
      [&](const std::string& field) {
        const auto it = param_of.find(field);
        return it != param_of.end() && p.hasParam(it->second);
      },
      "parameter", "~model");
  try {
    o.agent.Validate();
  } catch (const InputError& e) {
    throw ValidationError("parameter", "~" + e.field(), e.value(), e.reason());
  }
  if (o.map_frame.empty()) throw ValidationError("parameter", "~map_frame", "", "names no frame");
  if (o.base_frame.empty()) throw ValidationError("parameter", "~base_frame", "", "names no frame");
  return o;
}

class ImaginationNode {
 public:
  ImaginationNode(ros::NodeHandle& nh, const NodeOptions& o,
                  std::unique_ptr<imagination::Agent> agent)
      : o_(o),
        agent_(std::move(agent)),
        observation_(agent_->observation()),
        listener_(tf_),
        min_gap_(o.rate > 0.0 ? 1.0 / o.rate - 1e-3 : 0.0) {
    imagination_ = nh.advertise<nav_msgs::OccupancyGrid>("imagination", 5);
    if (o_.publish_mask) mask_ = nh.advertise<nav_msgs::OccupancyGrid>("imagination_mask", 5);
    if (o_.publish_fused) fused_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("fused_map", 1);
    scan_ = nh.subscribe("scan", 10, &ImaginationNode::OnScan, this);
    ROS_INFO("imaginav-ros-imagination: agent %s (%s), imagining %s on %s", agent_->name().c_str(),
             observation_.spec().Describe().c_str(),
             o_.rate > 0 ? (FormatValue(o_.rate) + " Hz").c_str() : "every scan",
             imagination_.getTopic().c_str());
  }

 private:
  void OnScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    const std::string frame = msg->header.frame_id.empty() ? o_.base_frame : msg->header.frame_id;
    Pose2 pose;
    try {
      const geometry_msgs::TransformStamped tf =
          tf_.lookupTransform(o_.map_frame, frame, msg->header.stamp, ros::Duration(o_.tf_timeout));
      pose = Pose2{tf.transform.translation.x, tf.transform.translation.y,
                   tf2::getYaw(tf.transform.rotation)};
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "imaginav-ros-imagination: no pose for a scan: %s", e.what());
      return;
    }
    sensing::LaserScanFields f;
    f.angle_min = msg->angle_min;
    f.angle_increment = msg->angle_increment;
    f.range_min = msg->range_min;
    f.range_max = msg->range_max;
    f.ranges = msg->ranges;
    f.intensities = msg->intensities;
    sensing::Scan scan;
    try {
      scan = sensing::ScanFromLaserScan(f, pose, "scan");
    } catch (const InputError& e) {
      ROS_WARN_THROTTLE(5.0, "imaginav-ros-imagination: scan dropped: %s", e.what());
      return;
    }
    const double t = msg->header.stamp.toSec();
    if (t < last_t_) {  // time went back (a bag played again): forget what was seen
      observation_.Clear();
      last_imagined_ = -HUGE_VAL;
    }
    last_t_ = t;
    observation_.Add(scan, t, pose);
    if (o_.publish_fused) {
      std::vector<Point2> hits, clear;
      sensing::ScanPoints(scan, &hits, &clear);
      fused_.InsertScan(pose.position(), hits, clear);
    }
    if (t - last_imagined_ < min_gap_) return;
    last_imagined_ = t;
    const Grid8 obs = observation_.Observe(scan, t);
    const imagination::ImaginationWindow w = agent_->Imagine({nullptr, pose, &scan, &obs});
    imagination_.publish(rosutil::ImaginationGrid(w, msg->header.stamp, o_.map_frame));
    if (o_.publish_mask) mask_.publish(rosutil::MaskGrid(w, msg->header.stamp, o_.map_frame));
    if (o_.publish_fused) {
      fused_.InsertImagination(w.occupied, w.mask);
      const int cells = static_cast<int>(std::lround(o_.fused_size / sensing::kEgoResolution));
      const Grid8 geometry = sensing::MakeWindow(pose.position(), cells);
      fused_pub_.publish(rosutil::OccupancyMsg(geometry, fused_.Occupancy(geometry),
                                               msg->header.stamp, o_.map_frame));
    }
  }

  NodeOptions o_;
  std::unique_ptr<imagination::Agent> agent_;
  sensing::ObservationBuilder observation_;
  mapping::FusedMap fused_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  ros::Publisher imagination_, mask_, fused_pub_;
  ros::Subscriber scan_;
  double min_gap_;
  double last_t_ = -HUGE_VAL, last_imagined_ = -HUGE_VAL;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "imaginav_imagination");
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::printf(
          "imaginav-ros-imagination: the imagination unit as a ROS 1 node.\n"
          "Reads sensor_msgs/LaserScan on `scan` (class codes in intensities: 0 no return, 1 "
          "wall,\n2 chair, 3 table) and tf (~map_frame -> the scan's frame); publishes\n"
          "nav_msgs/OccupancyGrid on `imagination` (100 imagined, 0 free, -1 unknown), and on\n"
          "`imagination_mask` and `fused_map` when asked. Parameters (docs/ros.md): %s.\n"
          "~model may be an agent preset (agents/NAME.yaml beside ~models_dir): its imagination\n"
          "options apply under the parameters given.\n"
          "A bad parameter is one ROS_FATAL line and exit status 2.\n\n"
          "Example: imaginav-ros-imagination _model:=wide60ext-eroded _postprocess:=calibrated\n",
          ParamList().c_str());
      return 0;
    }
  ros::NodeHandle nh, private_nh("~");
  std::unique_ptr<ImaginationNode> node;
  try {
    const NodeOptions o = ReadOptions(private_nh);
    auto agent = imagination::MakeAgent(o.model, o.agent, o.models_dir, "parameter", "~model");
    if (!agent->imagines())
      throw ValidationError("parameter", "~model", o.model, "imagines nothing");
    if (agent->runs() == "oracle")
      throw ValidationError("parameter", "~model", o.model,
                            "needs the true map, which a robot does not have");
    const std::string model = agent->name();
    node = std::make_unique<ImaginationNode>(nh, o, std::move(agent));
    // One line when it is ready, so that a user sees it is waiting for scans.
    const std::string rate = o.rate > 0 ? "at most " + FormatValue(o.rate) + " Hz" : "every scan";
    const std::string scan = ros::names::resolve("scan"), out = ros::names::resolve("imagination");
    ROS_INFO("imaginav-ros-imagination: ready: %s imagines from %s into %s (%s)", model.c_str(),
             scan.c_str(), out.c_str(), rate.c_str());
    std::fflush(stdout);  // seen at once, also when stdout is a file or a pipe
  } catch (const InputError& e) {
    ROS_FATAL("imaginav-ros-imagination: %s", e.what());
    return 2;
  }
  ros::spin();
  return 0;
}
