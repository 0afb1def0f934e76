// gnnav_ros: the object-search node (docs/ros.md). `gnnav_ros --help` lists its interface.
#include <ros/ros.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "search_node.h"

namespace {

constexpr const char* kUsage =
    R"(gnnav_ros: object search with gnnav's relationship prior, as a ROS 1 node (docs/ros.md)

Usage: rosrun-style: gnnav_ros [__name:=NAME] _model:=MODEL.safetensors [_param:=value ...]

Private parameters (~):
  model        the .safetensors link model (required)
  vectors      word vectors (.gnnv) for labels the model's vocabulary lacks
  memory       the home's memory file, read at each start, written when a search ends
  max_steps    the step budget in primitive actions (the same as searcher/max_steps)
  inflate_m    grow obstacles by this many metres before planning (0)
  detector_profile  the detector's rates per class (CSV: class, TP_rate, FP_rate, dist[, scene_type])
  room_type    the profile's rows for this room type (kitchen, living_room, bedroom, bathroom)
  searcher/NAME  every searcher option, the library's default when not set:
%s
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
      std::string options;
      for (const std::string& n : gnnav::ros_node::SearchCore::option_names()) options += "    searcher/" + n + "\n";
      std::printf(kUsage, options.c_str());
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
