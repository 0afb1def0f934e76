#pragma once
// The ROS 1 side of gnnav_ros (docs/ros.md): messages in, SearchCore, messages out. C++17,
// as ROS 1's headers need; gnnav itself is behind search_core.h.
//   1. ~start_search {target}: a search over the known furniture; the best area's nearest
//      viewpoint, planned on the map from the robot's pose (tf map -> base_link), goes out on
//      ~goal. The planned actions count against the step budget.
//   2. ~detections while searching: observed at once; the target among them ends the search.
//   3. ~arrived: the robot has looked from the goal; the next area goes out, or the search ends.
// ~status (std_msgs/String, JSON) says what the node is doing after each of these, and ~areas
// shows the ranking in RViz.
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <optional>
#include <string>

#include "gnnav_ros/StartSearch.h"
#include "search_core.h"

namespace gnnav::ros_node {

struct NodeOptions {
  CoreOptions core;                      // ~model, ~vectors, ~memory, ~max_steps, ~inflate_m
  std::string map_frame = "map";         // ~map_frame
  std::string base_frame = "base_link";  // ~base_frame
  // Throws std::runtime_error naming the parameter.
  static NodeOptions from_parameters(const ros::NodeHandle& private_nh);
};

class SearchNode {
 public:
  SearchNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const NodeOptions& options);

 private:
  void on_map(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void on_known_objects(const visualization_msgs::MarkerArray::ConstPtr& msg);
  void on_detections(const visualization_msgs::MarkerArray::ConstPtr& msg);
  bool on_start(gnnav_ros::StartSearch::Request& req, gnnav_ros::StartSearch::Response& res);
  bool on_arrived(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);

  // Sends the robot to the next area, or ends the search when there is none.
  void advance();
  void send(const std::optional<Goal>& goal);
  void finish(const std::string& state);
  Goal robot_pose() const;  // throws std::runtime_error without the transform
  void publish_goal(const Goal& goal);
  void publish_areas();
  void publish_status(const std::string& state);

  NodeOptions options_;
  SearchCore core_;
  std::string target_, state_ = "idle";
  int detection_messages_ = 0;

  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber map_sub_, known_sub_, detections_sub_;
  ros::ServiceServer start_srv_, arrived_srv_;
  ros::Publisher goal_pub_, areas_pub_, status_pub_;
};

}  // namespace gnnav::ros_node
