#include "gnnav/serve/serve_memory.h"

#include <chrono>
#include <cmath>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/runtime/home_memory_file.h"

namespace gnnav::serve {
namespace {

// The request's "day", else today on the Unix clock (days since 1970, fractional).
double day_of(const JsonValue& req) {
  if (const JsonValue* d = req.find("day")) {
    if (!d->is(JsonValue::Type::kNumber) || !std::isfinite(d->number()))
      throw Error("request: \"day\" must be a number (days)");
    return d->number();
  }
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration<double>(now).count() / 86400.0;
}

std::string path_of(const JsonValue& req) {
  const JsonValue* p = req.find("path");
  if (p == nullptr || !p->is(JsonValue::Type::kString) || p->string().empty())
    throw Error("request: missing \"path\" (a file path string)");
  return p->string();
}

}  // namespace

void ServeMemory::attach(const runtime::SceneGraph& home, runtime::SearchSession& session, const std::string& target,
                         const JsonValue& req, JsonWriter& out) {
  const uint64_t fp = runtime::home_fingerprint(home);
  if (!bound_ || (memory_.empty() && memory_.fingerprint() != fp))
    memory_ = runtime::HomeMemory(fp, memory_.options()), bound_ = true;
  day_ = day_of(req);
  if (memory_.fingerprint() != fp) {
    out.field("memory", "another home");
    return;
  }
  session.use_memory(memory_, target, day_);
  out.field("memory", "used").field("memory_records", static_cast<uint64_t>(memory_.size()));
}

void ServeMemory::remember(const JsonValue& req, const runtime::SceneGraph& scene,
                           const runtime::SearchSession* session, JsonWriter& out) {
  const size_t before = memory_.size();
  if (const JsonValue* l = req.find("label")) {
    if (!l->is(JsonValue::Type::kString) || l->string().empty()) throw Error("request: \"label\" must be a type name");
    const JsonValue* o = req.find("object");
    if (o == nullptr || !o->is(JsonValue::Type::kNumber) || o->number() < 0 || o->number() >= scene.size() ||
        o->number() != std::floor(o->number()) || !scene.object(static_cast<int>(o->number())).stationary)
      throw Error(
          "request: remember needs \"object\": the id of a stationary object where the type was (or was not) found");
    const JsonValue* missed = req.find("missed");
    if (missed != nullptr && !missed->is(JsonValue::Type::kBool))
      throw Error("request: \"missed\" must be true or false");
    if (!bound_) memory_ = runtime::HomeMemory(runtime::home_fingerprint(scene), memory_.options()), bound_ = true;
    const bool miss = missed != nullptr && missed->boolean();
    memory_.add({l->string(), runtime::place_key(scene.object(static_cast<int>(o->number()))), day_of(req),
                 miss ? runtime::MemoryKind::kMissed : runtime::MemoryKind::kFound});
  } else {
    if (session == nullptr)
      throw Error("request: remember without \"label\" commits the current search: send start first");
    if (!bound_) throw Error("request: the search runs without memory (another home): nothing to remember");
    memory_.add(session->memory_records());
  }
  out.field("added", static_cast<uint64_t>(memory_.size() - before))
      .field("memory_records", static_cast<uint64_t>(memory_.size()));
}

void ServeMemory::forget(const JsonValue& req, JsonWriter& out) {
  const JsonValue* l = req.find("label");
  if (l != nullptr && !l->is(JsonValue::Type::kString)) throw Error("request: \"label\" must be a type name");
  const size_t removed = l != nullptr ? memory_.forget(l->string()) : memory_.forget_all();
  out.field("removed", static_cast<uint64_t>(removed)).field("memory_records", static_cast<uint64_t>(memory_.size()));
}

void ServeMemory::save(const JsonValue& req, JsonWriter& out) const {
  if (!allow_save_) throw Error("request: save_memory is turned off in this server");
  if (!bound_) throw Error("request: no memory yet (add the home's objects and start a search, or load_memory)");
  runtime::save_home_memory(memory_, path_of(req));
  out.field("memory_records", static_cast<uint64_t>(memory_.size())).field("home", hex64(memory_.fingerprint()));
}

void ServeMemory::load(const JsonValue& req, const runtime::SceneGraph& home, JsonWriter& out) {
  if (home.size() == 0)
    throw Error("request: load_memory needs the home's objects first (add_objects): a memory belongs to one home");
  memory_ = runtime::load_home_memory(path_of(req), runtime::home_fingerprint(home), memory_.options());
  bound_ = true;
  out.field("memory_records", static_cast<uint64_t>(memory_.size())).field("home", hex64(memory_.fingerprint()));
}

}  // namespace gnnav::serve
