#include "gnnav/serve/prior_query.h"

#include <sstream>

#include "gnnav/common/error.h"
#include "gnnav/runtime/area_prior.h"

namespace gnnav::serve {
namespace {

std::string string_member(const JsonValue& o, std::string_view key, const char* what) {
  const JsonValue* v = o.find(key);
  if (v == nullptr) return {};
  if (!v->is(JsonValue::Type::kString))
    throw Error("prior query: byte " + std::to_string(v->offset()) + ": \"" + std::string(key) + "\" must be " + what);
  return v->string();
}

PriorQuery::Receptacle receptacle(const JsonValue& r, const std::string& room) {
  if (r.is(JsonValue::Type::kString)) return {r.string(), room};
  if (!r.is(JsonValue::Type::kObject))
    throw Error("prior query: byte " + std::to_string(r.offset()) +
                ": each receptacle must be a label or an object {\"label\", \"room\"}");
  PriorQuery::Receptacle out{string_member(r, "label", "a string (the receptacle's label)"),
                             string_member(r, "room", "a string (the room it stands in)")};
  if (out.label.empty())
    throw Error("prior query: byte " + std::to_string(r.offset()) + ": a receptacle needs a \"label\"");
  if (out.room.empty()) out.room = room;
  return out;
}

}  // namespace

PriorQuery parse_prior_query(const JsonValue& q) {
  if (!q.is(JsonValue::Type::kObject)) throw Error("prior query: expected a JSON object");
  PriorQuery out;
  out.target = string_member(q, "target", "a string (the object to find)");
  if (out.target.empty()) throw Error("prior query: \"target\" is missing or empty");
  const std::string room = string_member(q, "room", "a string (the room of the receptacles)");
  const JsonValue* list = q.find("receptacles");
  if (list == nullptr || !list->is(JsonValue::Type::kArray) || list->array().empty())
    throw Error("prior query: \"receptacles\" must be a non-empty array of labels");
  for (const JsonValue& r : list->array()) out.receptacles.push_back(receptacle(r, room));
  return out;
}

std::vector<PriorQuery::Receptacle> parse_receptacle_list(const std::string& list, const std::string& room) {
  std::vector<PriorQuery::Receptacle> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    const size_t at = item.find('@');
    PriorQuery::Receptacle r{item.substr(0, at), at == std::string::npos ? room : item.substr(at + 1)};
    if (r.label.empty()) throw Error("--receptacles: an empty label in \"" + list + "\" (expected \"a,b@room,c\")");
    out.push_back(std::move(r));
  }
  if (out.empty()) throw Error("--receptacles: no labels (expected \"a,b@room,c\")");
  return out;
}

namespace {

void write_target(JsonWriter& out, const runtime::LabelMapping& m) {
  out.key("target")
      .begin_object()
      .field("label", m.label)
      .field("category", m.category)
      .field("category_name", m.category_name)
      .field("mapping", runtime::mapping_name(m.how))
      .field("rule", m.rule)
      .end_object();
}

void write_ranking(JsonWriter& out, const std::vector<runtime::Ranked>& ranking,
                   const std::vector<runtime::KnownObject>& known, const runtime::RuntimeModel& model) {
  out.key("ranking").begin_array();
  for (const runtime::Ranked& r : ranking) {
    const runtime::KnownObject& k = known[static_cast<size_t>(r.object)];
    out.begin_object()
        .field("receptacle", k.label)
        .field("room", k.room)
        .field("category_name", model.vocabulary()[static_cast<size_t>(k.category)])
        .field("share", r.share)
        .field("probability", r.probability);
    out.key("because").begin_array();
    for (const runtime::Neighbour& n : r.because)
      out.begin_object()
          .field("receptacle", known[static_cast<size_t>(n.object)].label)
          .field("weight", n.weight)
          .end_object();
    out.end_array().end_object();
  }
  out.end_array();
}

}  // namespace

void answer_prior_query(const runtime::RuntimeModel& model, const runtime::LabelMapper& mapper,
                        const runtime::RoomPrior* rooms, const PriorQuery& q, JsonWriter& out) {
  const runtime::LabelMapping target = mapper.map_target(q.target);
  if (target.category < 0)
    throw Error("prior query: the target \"" + q.target +
                "\" maps onto no category of the model (not its vocabulary, its names, WordNet or the word vectors)");
  std::vector<runtime::KnownObject> known;
  std::vector<std::string> unmapped;
  for (const PriorQuery::Receptacle& r : q.receptacles) {
    const runtime::LabelMapping m = mapper.map(r.label);
    if (m.category < 0) {
      unmapped.push_back(r.label);
      continue;
    }
    runtime::KnownObject k;
    k.label = r.label, k.category = m.category, k.room = r.room;
    known.push_back(std::move(k));
  }
  if (known.empty()) throw Error("prior query: none of the receptacles maps onto a category of the model");
  const std::vector<runtime::Ranked> ranking =
      runtime::rank_receptacles(model, known, target.category, rooms, q.target);
  write_target(out, target);
  write_ranking(out, ranking, known, model);
  out.key("unmapped").begin_array();
  for (const std::string& u : unmapped) out.value(u);
  out.end_array();
}

std::string prior_answer_json(const runtime::RuntimeModel& model, const runtime::LabelMapper& mapper,
                              const runtime::RoomPrior* rooms, const PriorQuery& query) {
  JsonWriter out(0);
  out.begin_object();
  answer_prior_query(model, mapper, rooms, query, out);
  out.end_object();
  return out.str();
}

}  // namespace gnnav::serve
