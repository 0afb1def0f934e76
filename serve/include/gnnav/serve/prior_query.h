#pragma once
// One question to the learned prior, without a search: which of these receptacles does the
// target most likely rest on? `gnnav prior` (one query from its options, or one per line of a
// file), serve's "prior" request and Python's gnnav.prior take it in the same JSON shape and
// answer in the same shape, through runtime::rank_receptacles (the searcher's first ranking):
//   query:  {"target": "stapler", "receptacles": ["desk", "bed", {"label": "sink", "room": "bathroom"}],
//            "room": "bedroom"}        room: the room of every receptacle that names none (optional)
//   answer: {"target": {"label", "category", "category_name", "mapping", "rule"},
//            "ranking": [{"receptacle", "room", "category_name", "share", "probability",
//                         "because": [{"receptacle", "weight"}]}, ...],     best first
//            "unmapped": ["..."]}      receptacles that map onto no category (not ranked)
// The receptacles stand together (one place, all joined in the scene graph), so `because`
// names the receptacles whose messages weighed most in each one's encoding. A target that maps
// onto nothing is an error that says so (never a silent category).
#include <string>
#include <vector>

#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/room_prior.h"
#include "gnnav/runtime/runtime_model.h"

namespace gnnav::serve {

struct PriorQuery {
  std::string target;
  struct Receptacle {
    std::string label, room;
  };
  std::vector<Receptacle> receptacles;
};

// The query's fields from a JSON object; throws gnnav::Error naming the field and what it needs.
PriorQuery parse_prior_query(const JsonValue& query);
// "a,b@kitchen,c": comma-separated receptacle labels, each optionally with its room after '@'.
std::vector<PriorQuery::Receptacle> parse_receptacle_list(const std::string& list, const std::string& room);

// Writes the answer's fields into the open object `out`. `rooms` may be null (no room weighing).
// Throws gnnav::Error when the target maps onto no category or no receptacle maps.
void answer_prior_query(const runtime::RuntimeModel& model, const runtime::LabelMapper& mapper,
                        const runtime::RoomPrior* rooms, const PriorQuery& query, JsonWriter& out);
// The same, as one JSON object (a line).
std::string prior_answer_json(const runtime::RuntimeModel& model, const runtime::LabelMapper& mapper,
                              const runtime::RoomPrior* rooms, const PriorQuery& query);

}  // namespace gnnav::serve
