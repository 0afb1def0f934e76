#pragma once
// The object search behind gnnav_ros, in plain types: the searcher the robot runs
// (runtime/search/searcher.h), fed one frame per detection message. ROS 1's message headers need C++17
// (std::allocator<void>::rebind is gone in C++20) and gnnav's headers need C++20, so the node
// is two layers: this core, compiled with gnnav, and the ROS side (search_node.h), which sees
// only this header. Every position here is in ROS's map frame (REP-103: x, y on the floor, z
// up); the core converts to gnnav's THOR-style frame (x, z on the floor, y up) and back:
// ROS (x, y, z) = gnnav (x, z, y). See docs/ros.md.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gnnav::ros_node {

struct Point3 {
  double x = 0, y = 0, z = 0;
};

// A map as nav_msgs/OccupancyGrid carries it: row r of `data` is y = origin_y + r * resolution;
// -1 unknown, else occupancy 0-100.
struct GridMessage {
  double origin_x = 0, origin_y = 0, origin_yaw = 0, resolution = 0;
  int width = 0, height = 0;
  std::vector<int8_t> data;
};

// An object the robot knows of or sees: a marker's text, position and ns:id.
struct SeenObject {
  std::string label;
  Point3 position;
  bool stationary = false;                       // furniture and fixtures
  std::string key;                               // the map's name for the instance (home_memory.h), may be empty
  std::optional<std::pair<Point3, Point3>> box;  // its axis-aligned box (min, max), when known
};

struct Goal {
  double x = 0, y = 0, yaw = 0;  // map frame; yaw in radians, a multiple of 45 degrees
};

struct AreaView {
  std::string label;
  Point3 position;
  double share = 0;                                     // P(the target is at this area | it is at one of them)
  std::vector<std::pair<std::string, double>> because;  // the neighbours that weighed most
};

struct CoreOptions {
  std::string model;    // the .safetensors link model (required)
  std::string vectors;  // word vectors for labels the vocabulary lacks ("": none)
  std::string memory;   // the home's memory file ("": none)
  double inflate_m = 0.0;
  // The searcher's options by name (runtime/search/searcher_setup.h: max_steps, look_cost,
  // confirm_probability, ...); the library's default for each one not given.
  std::vector<std::pair<std::string, double>> searcher;
  std::string detector_profile;  // the detector's rates per class (CSV); "": the library's default rates
  std::string room_type;         // the profile's rows for this room type ("": rows for every room type)
};

// What the searcher decided on the latest frame.
struct Decision {
  std::string phase = "idle";  // searching, approaching, verifying, found, out_of_steps
  std::string action;          // the next primitive action ("": none)
  double confidence = 0;       // P(the target at the best sighting)
};

class SearchCore {
 public:
  // Loads the model (and vectors, and the detector profile). Throws std::runtime_error naming
  // the file (and line), or the searcher option out of its range.
  explicit SearchCore(const CoreOptions& options);
  // The searcher's option names (each a parameter ~searcher/<name>).
  static std::vector<std::string> option_names();
  ~SearchCore();

  // The map (occupied at 65 and above, free at 19 and below: map_server's default thresholds
  // 0.65 and 0.196). Throws std::runtime_error for an empty, rotated or inconsistent map.
  void set_map(const GridMessage& map);
  bool has_map() const;
  // The known furniture, the whole set each time; it applies to the next search.
  void set_known(const std::vector<SeenObject>& objects);
  int known_count() const;

  // A new search: returns the category the target maps to. Throws std::runtime_error with the
  // reason when it cannot start (unknown target, no map, no known objects). `max_steps` > 0
  // overrides the option's; `day` is the memory's clock (days).
  std::string start(const std::string& target, int max_steps, double day);
  void cancel();  // ends the search without a result (the robot could not be placed)
  // One frame: the robot's pose and what its detector reports there. Returns the pose to drive
  // to: the leg's end, or while looking from it the pose one turn away; none when the search is
  // over (found, or the budget spent). Throws std::runtime_error when the pose is off the map.
  std::optional<Goal> step(const Goal& robot, const std::vector<SeenObject>& seen);
  // Writes the search's records into the home's memory file (when there is one). Returns a
  // warning for the log, or "".
  std::string save_memory();

  bool searching() const;  // a session exists and has not ended
  bool found() const;
  bool done() const;  // found or budget spent
  int steps() const;
  std::string area_label() const;  // the area of the last goal
  Decision decision() const;       // the latest frame's
  bool memory_used() const;
  std::string memory_warning() const;   // why the memory file was refused, if it was
  std::vector<AreaView> areas() const;  // the latest ranking, best first

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gnnav::ros_node
