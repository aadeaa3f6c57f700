<?xml version="1.0"?>
<!-- Makes the build's ros/imaginav folder a ROS package, so that roslaunch finds the programs:
     `make ros` puts this file, the programs and the launch files there. -->
<package format="2">
  <name>imaginav</name>
  <version>1.0.0</version>
  <description>imaginav's imagination node and simulation bridge (docs/ros.md).</description>
  <maintainer email="imaginav@localhost">imaginav</maintainer>
  <license>see the repository</license>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>tf2_ros</depend>
</package>
