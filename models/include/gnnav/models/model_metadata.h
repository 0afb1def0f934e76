#pragma once
// What gnnav's two model files, the link model (model_file.h) and the goal parser
// (goal_model.h), check alike in their safetensors metadata when they are read, and the one
// form they write their string lists in. Every failure throws gnnav::Error "NAME: what".
#include <cstdint>
#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace gnnav::models {

class ModelMetadata {
 public:
  // `kind` names the file when a key is missing: "not a <kind>: metadata has no <key>" (e.g.
  // "gnnav model"). Keeps references: `metadata` and `name` must outlive the reader.
  ModelMetadata(const std::map<std::string, std::string>& metadata, const std::string& name, std::string kind);

  [[noreturn]] void fail(const std::string& what) const;  // "NAME: what"
  // The value of `key`; fails when the file has no such key.
  const std::string& at(const char* key) const;
  // gnnav_kind must be `kind`, else "not a <what> (gnnav_kind is "...")".
  void require_kind(std::string_view kind, const std::string& what) const;
  // gnnav_format_version must be `version`, else "<what> format version X, this gnnav reads
  // version <version><advice>".
  void require_version(const std::string& what, const std::string& version, const std::string& advice = "") const;
  // gnnav_checksum must be hex64(hash) (the FNV-1a 64 of the tensor data as read).
  void require_checksum(uint64_t hash) const;
  // `key` holds a JSON array of strings (parsed as "NAME (key)"), else "<key> must be a JSON
  // array" or "<key> must hold strings".
  std::vector<std::string> strings(const char* key) const;
  // The keys handed back as the file's extra metadata: every key but `reserved`, the keys its
  // writer sets itself. A reserved entry ending in '*' reserves every key with that prefix.
  std::map<std::string, std::string> extras(std::initializer_list<std::string_view> reserved) const;

 private:
  const std::map<std::string, std::string>& metadata_;
  const std::string& name_;
  std::string kind_;
};

// The strings as a compact JSON array, as the model files store their lists (gnnav_vocabulary,
// gnnav_tokens).
std::string string_array_json(const std::vector<std::string>& strings);

}  // namespace gnnav::models
