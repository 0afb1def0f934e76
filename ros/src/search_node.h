#pragma once
// The ROS 1 side of gnnav_ros (docs/ros.md): messages in, SearchCore, messages out. C++17,
// as ROS 1's headers need; gnnav itself is behind search_core.h.
// The searcher the robot runs (runtime/search/searcher.h) is fed one frame per message:
//   1. ~start_search {target}: a search over the known furniture (markers on ~known_objects; a
//      CUBE marker's scale is the object's box) from the robot's pose (tf map -> base_link);
//      the first goal goes out on ~goal.
//   2. ~detections: one frame, at the robot's pose when the markers were stamped; the searcher
//      decides (drive on, look, approach a sighting, verify it) and a new goal goes out when
//      it changes. Done only once the sighting is verified to ~searcher/confirm_probability.
//   3. ~arrived: a frame with nothing detected (the robot is at the goal and saw nothing new).
// A goal is the end of the leg being driven, or while looking from there the pose one turn
// away. ~status (std_msgs/String, JSON) says the phase, the next action, the confidence and the
// steps after each of these, and ~areas shows the ranking in RViz.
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
  // ~model, ~vectors, ~memory, ~inflate_m, ~detector_profile, ~room_type, ~searcher/<name>
  // (every searcher option, e.g. ~searcher/look_cost; ~max_steps is ~searcher/max_steps)
  CoreOptions core;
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

  // One frame at the robot's pose (at `stamp`; the latest when zero): the next goal, or the end.
  void frame(const std::vector<SeenObject>& seen, const ros::Time& stamp);
  void send(const std::optional<Goal>& goal);
  void finish(const std::string& state);
  Goal robot_pose(const ros::Time& stamp = ros::Time(0)) const;  // throws std::runtime_error without the transform
  void publish_goal(const Goal& goal);
  void publish_areas();
  void publish_status(const std::string& state);
  std::string goal_json() const;

  NodeOptions options_;
  SearchCore core_;
  std::string target_, state_ = "idle";
  int detection_messages_ = 0;
  std::optional<Goal> last_goal_;

  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber map_sub_, known_sub_, detections_sub_;
  ros::ServiceServer start_srv_, arrived_srv_;
  ros::Publisher goal_pub_, areas_pub_, status_pub_;
};

}  // namespace gnnav::ros_node
