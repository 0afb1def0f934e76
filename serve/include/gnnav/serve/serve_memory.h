#pragma once
// The home's memory behind `gnnav serve` (docs/serve.md): one runtime::HomeMemory for the home
// the robot was given, used by every search, and the requests that manage it:
//   remember     the current search's observations into memory; or one record by hand:
//                {"label", "object": id, "missed": false, "day"}
//   forget       one type ({"label"}) or everything
//   save_memory  {"path"}: versioned, checksummed, replaced atomically
//   load_memory  {"path"}: refused (and memory left as it was) when corrupt or made in another home
// The memory belongs to the home whose furniture it saw (runtime::home_fingerprint): a search in
// a home with other furniture goes on with the prior alone, and says so.
#include <optional>
#include <string>

#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/runtime/home_memory.h"
#include "gnnav/runtime/search_session.h"

namespace gnnav::serve {

class ServeMemory {
 public:
  explicit ServeMemory(bool allow_save = true) : allow_save_(allow_save) {}
  // At start: binds an empty memory to `home`, and attaches memory to the session when it is
  // this home's. Writes "memory": "used" or "another home" into `out`.
  void attach(const runtime::SceneGraph& home, runtime::SearchSession& session, const std::string& target,
              const JsonValue& req, JsonWriter& out);
  void remember(const JsonValue& req, const runtime::SceneGraph& scene, const runtime::SearchSession* session,
                JsonWriter& out);
  void forget(const JsonValue& req, JsonWriter& out);
  void save(const JsonValue& req, JsonWriter& out) const;
  void load(const JsonValue& req, const runtime::SceneGraph& home, JsonWriter& out);

 private:
  runtime::HomeMemory memory_;
  bool allow_save_;
  bool bound_ = false;  // memory_ has a home (a start, or a load)
  double day_ = 0;      // the day of the current search
};

}  // namespace gnnav::serve
