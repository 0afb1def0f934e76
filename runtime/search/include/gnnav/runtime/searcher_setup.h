#pragma once
// What every robot front end (`gnnav serve`, the Python module, the ROS node) needs to run the
// searcher: its options by name, the one table they all read (a serve request's "options", a
// Python keyword, a ROS parameter ~searcher/<name>, a trace file's "options"), and the searcher
// with the learned prior over a map the robot knows.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "gnnav/runtime/room_prior.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/runtime/searcher.h"

namespace gnnav::runtime {

// One knob of SearcherOptions by name, with what it means; numbers only (a flag is 0 or 1).
struct SearcherOptionInfo {
  const char* name;  // e.g. "look_cost", "confirm_probability", "camera_height_m"
  const char* help;
  double value;  // its value in the options asked about
};

// Every option, in a fixed order, with its value in `options` (the library's defaults when
// given SearcherOptions{}).
std::vector<SearcherOptionInfo> searcher_option_table(const SearcherOptions& options = {});

// Sets one option by name. Throws gnnav::Error naming it when the name is unknown (listing the
// known ones), the value is not a whole number where one is needed, or it is out of its range
// (SearcherOptions::validate()).
void set_searcher_option(SearcherOptions& options, std::string_view name, double value);

// The objects of a scene graph as the known objects of a map, ids in order (a front end that
// collects the known furniture in a SceneGraph hands them to SearchMap so).
std::vector<KnownObject> known_objects_of(const SceneGraph& scene);

// The product's searcher: the learned prior (ModelPrior, updated with what the robot sees) over
// `map`, with its rooms weighed by `rooms` when given and the map names them (KnownObject::room;
// ModelPrior::use_rooms). `model` and `rooms` must outlive it. Throws gnnav::Error for bad options.
std::unique_ptr<Searcher> make_model_searcher(const RuntimeModel& model, std::shared_ptr<const SearchMap> map,
                                              int32_t target_category, std::string target_label,
                                              const SearcherOptions& options = {}, const RoomPrior* rooms = nullptr);

}  // namespace gnnav::runtime
