#include "gnnav/models/model_metadata.h"

#include <algorithm>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"

namespace gnnav::models {

ModelMetadata::ModelMetadata(const std::map<std::string, std::string>& metadata, const std::string& name,
                             std::string kind)
    : metadata_(metadata), name_(name), kind_(std::move(kind)) {}

void ModelMetadata::fail(const std::string& what) const { throw Error(name_ + ": " + what); }

const std::string& ModelMetadata::at(const char* key) const {
  auto it = metadata_.find(key);
  if (it == metadata_.end()) fail("not a " + kind_ + ": metadata has no " + key);
  return it->second;
}

void ModelMetadata::require_kind(std::string_view kind, const std::string& what) const {
  if (at("gnnav_kind") != kind) fail("not a " + what + " (gnnav_kind is \"" + at("gnnav_kind") + "\")");
}

void ModelMetadata::require_version(const std::string& what, const std::string& version,
                                    const std::string& advice) const {
  if (at("gnnav_format_version") != version)
    fail(what + " format version " + at("gnnav_format_version") + ", this gnnav reads version " + version + advice);
}

void ModelMetadata::require_checksum(uint64_t hash) const {
  if (hex64(hash) != at("gnnav_checksum")) fail("checksum mismatch: the tensor data is corrupted");
}

std::vector<std::string> ModelMetadata::strings(const char* key) const {
  const JsonValue list = JsonValue::parse(at(key), name_ + " (" + key + ")");
  if (!list.is(JsonValue::Type::kArray)) fail(std::string(key) + " must be a JSON array");
  std::vector<std::string> out;
  for (const JsonValue& s : list.array()) {
    if (!s.is(JsonValue::Type::kString)) fail(std::string(key) + " must hold strings");
    out.push_back(s.string());
  }
  return out;
}

std::map<std::string, std::string> ModelMetadata::extras(std::initializer_list<std::string_view> reserved) const {
  auto is_reserved = [&](std::string_view key) {
    return std::any_of(reserved.begin(), reserved.end(), [&](std::string_view r) {
      if (!r.empty() && r.back() == '*') return key.substr(0, r.size() - 1) == r.substr(0, r.size() - 1);
      return key == r;
    });
  };
  std::map<std::string, std::string> out;
  for (const auto& [k, v] : metadata_)
    if (!is_reserved(k)) out[k] = v;
  return out;
}

std::string string_array_json(const std::vector<std::string>& strings) {
  JsonWriter j(0);
  j.begin_array();
  for (const auto& s : strings) j.value(s);
  j.end_array();
  return j.str();
}

}  // namespace gnnav::models
