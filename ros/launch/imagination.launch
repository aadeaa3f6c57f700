<!-- The imagination node, and optionally the simulation bridge feeding it (docs/ros.md).
     ROS_PACKAGE_PATH=build/ros roslaunch imaginav imagination.launch model:=unet60ext
     ROS_PACKAGE_PATH=build/ros roslaunch imaginav imagination.launch sim_map:=$PWD/maps/test/scenario8.yaml -->
<launch>
  <arg name="model" default="unet60ext"/>
  <arg name="postprocess" default="calibrated"/>
  <arg name="rate" default="0.0"/>
  <arg name="map_frame" default="map"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="publish_mask" default="false"/>
  <arg name="publish_fused" default="false"/>
  <arg name="scan" default="scan"/>
  <!-- A map file: also start imaginav-ros-sim, driving sim_path of it. -->
  <arg name="sim_map" default=""/>
  <arg name="sim_path" default="p1"/>
  <arg name="sim_speed" default="1.0"/>

  <node pkg="imaginav" type="imaginav-ros-imagination" name="imaginav_imagination" output="screen"
        required="true">
    <remap from="scan" to="$(arg scan)"/>
    <param name="model" value="$(arg model)"/>
    <param name="postprocess" value="$(arg postprocess)"/>
    <param name="rate" type="double" value="$(arg rate)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="publish_mask" type="bool" value="$(arg publish_mask)"/>
    <param name="publish_fused" type="bool" value="$(arg publish_fused)"/>
  </node>

  <node if="$(eval sim_map != '')" pkg="imaginav" type="imaginav-ros-sim" name="imaginav_sim"
        args="$(arg sim_map)" output="screen">
    <remap from="scan" to="$(arg scan)"/>
    <param name="path" value="$(arg sim_path)"/>
    <param name="speed" type="double" value="$(arg sim_speed)"/>
  </node>
</launch>
