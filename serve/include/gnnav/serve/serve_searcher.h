#pragma once
// The searcher behind `gnnav serve` (docs/serve.md): the one the robot runs
// (runtime/search/searcher.h), over the map (set_map) and the known objects (add_objects, with
// "box_min"/"box_max" where the map has their boxes) given before it starts:
//   search_start {"target", "options": {name: number}, "detector": {"true_positive",
//                "false_positive", "range_m", "hard_range"} or "detector_profile": CSV path and
//                "room_type"}: the options by runtime::searcher_option_table()'s names, each
//                defaulting to the library's; the detector's rates for the target, by default
//                runtime::DetectorProfile::kDefault
//   search_step  {"pose": [x, z, heading 0-7], "detections": [{"label", "position"}]}: one
//                frame; answers the phase, the next action, its goal pose, the area searched
//                and the confidence in the best sighting
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/occupancy_grid.h"
#include "gnnav/runtime/room_prior.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/runtime/scene_graph.h"
#include "gnnav/runtime/searcher.h"

namespace gnnav::serve {

class ServeSearcher {
 public:
  // `rooms` (may be null): the prior's P(room | target) for known objects that name their room.
  ServeSearcher(const runtime::RuntimeModel& model, const runtime::LabelMapper& mapper,
                const runtime::RoomPrior* rooms = nullptr)
      : model_(model), mapper_(mapper), rooms_(rooms) {}
  // `walls`: per grid cell, what blocks sight beyond the known boxes (a home's walls; may be empty).
  void start(const JsonValue& req, const runtime::SceneGraph& known, const std::optional<runtime::OccupancyGrid>& grid,
             const std::vector<char>& walls, JsonWriter& out);
  void step(const JsonValue& req, JsonWriter& out);
  void reset() { searcher_.reset(), labels_.clear(); }

 private:
  const runtime::RuntimeModel& model_;
  const runtime::LabelMapper& mapper_;
  const runtime::RoomPrior* rooms_;
  std::unique_ptr<runtime::Searcher> searcher_;
  std::vector<std::string> labels_;  // the known objects' labels, by area
};

}  // namespace gnnav::serve
