<?xml version="1.0"?>
<package format="2">
  <name>gnnav_ros</name>
  <version>0.1.0</version>
  <description>Object search with gnnav's large-scale object relationship prior (GNN-Nav), as a ROS 1 node.</description>
  <maintainer email="gnnav@example.org">gnnav</maintainer>
  <license>unspecified</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_ros</depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
