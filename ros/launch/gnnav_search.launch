<!-- The search node beside a Stretch's (or any robot's) navigation stack (docs/ros.md):
     ROS_PACKAGE_PATH=<prefix>/share roslaunch gnnav_ros gnnav_search.launch model:=/path/link.safetensors -->
<launch>
  <arg name="model"/>
  <arg name="vectors" default=""/>
  <arg name="memory" default=""/>
  <arg name="max_steps" default="100"/>
  <arg name="inflate_m" default="0.2"/>
  <arg name="detector_profile" default=""/>
  <arg name="room_type" default=""/>
  <node pkg="gnnav_ros" type="gnnav_ros" name="gnnav_search" output="screen">
    <param name="model" value="$(arg model)"/>
    <param name="vectors" value="$(arg vectors)"/>
    <param name="memory" value="$(arg memory)"/>
    <param name="max_steps" value="$(arg max_steps)"/>
    <param name="inflate_m" value="$(arg inflate_m)"/>
    <param name="detector_profile" value="$(arg detector_profile)"/>
    <param name="room_type" value="$(arg room_type)"/>
    <!-- Every searcher option as searcher/NAME (gnnav_ros - -help lists them), e.g.
         <param name="searcher/confirm_probability" value="0.99"/> -->
    <!-- move_base takes its goals here; RViz shows ~areas as a MarkerArray display. -->
    <remap from="~goal" to="/move_base_simple/goal"/>
  </node>
</launch>
