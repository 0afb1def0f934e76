// gnnav_ros: the object-search node (docs/ros.md). `gnnav_ros --help` lists its interface.
#include <ros/ros.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "search_node.h"

namespace {

constexpr const char* kUsage =
    R"(gnnav_ros: object search with gnnav's relationship prior, as a ROS 1 node (docs/ros.md)

Usage: rosrun-style: gnnav_ros [__name:=NAME] _model:=MODEL.safetensors [_param:=value ...]

Private parameters (~):
  model        the .safetensors link model (required)
  vectors      word vectors (.gnnv) for labels the model's vocabulary lacks
  memory       the home's memory file, read at each start, written when a search ends
  max_steps    the step budget in primitive actions (100)
  inflate_m    grow obstacles by this many metres before planning (0)
  map_frame    (map)        base_frame  (base_link)
Subscribes:  map (nav_msgs/OccupancyGrid), tf map_frame -> base_frame,
             ~known_objects and ~detections (visualization_msgs/MarkerArray, the label in text;
             ns "stationary" marks furniture)
Services:    ~start_search (gnnav_ros/StartSearch), ~arrived (std_srvs/Trigger)
Publishes:   ~goal (geometry_msgs/PoseStamped), ~areas (visualization_msgs/MarkerArray),
             ~status (std_msgs/String, JSON)
)";

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::fputs(kUsage, stdout);
      return 0;
    }
  ros::init(argc, argv, "gnnav_search");
  ros::NodeHandle nh, pnh("~");
  try {
    gnnav::ros_node::SearchNode node(nh, pnh, gnnav::ros_node::NodeOptions::from_parameters(pnh));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("gnnav_ros: %s", e.what());
    return 1;
  }
  return 0;
}
