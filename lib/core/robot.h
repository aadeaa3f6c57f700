// The robot, described once: its footprint (a disk) and its limits, the TurtleBot3 Burger's
// (REFERENCE.md). Every part that needs the robot reads this description: the simulated drive,
// the collision and under-object tests, the costmaps' inscribed radius, the local planner's
// limits and feasibility check, the dataset's pose clearance, the tools' pose checks and the
// scene figures. sim::EpisodeOptions::Resolve() derives the planners' copies from it.
#pragma once

#include <string>

namespace imaginav {

class OptionTable;

struct RobotDescription {
  double radius = 0.105;   // footprint radius [m], > 0
  double v_max = 0.22;     // [m/s], > 0
  double w_max = 2.84;     // [rad/s], > 0
  double a_max = 2.5;      // linear acceleration [m/s^2], > 0
  double alpha_max = 3.2;  // angular acceleration [rad/s^2], > 0
  bool allow_reverse = false;
  void Declare(OptionTable& t);
  void Validate() const;  // throws ValidationError naming the field
};

// Declares a local planner's copies of the robot's limits (v_max, w_max, a_max, alpha_max), each
// derived from the robot's; `planner` names it in the help ("band", "DWA").
void DeclareRobotLimits(OptionTable& t, const std::string& planner, double& v_max, double& w_max,
                        double& a_max, double& alpha_max);

}  // namespace imaginav
